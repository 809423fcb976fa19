// gearpump explorer: one page, plain JavaScript, no network beyond its own server.
"use strict";

const timings = { ready: null, lastPreviewMs: null, lastEditMs: null };
window.gearpumpTimings = timings;
let state = null;
const polls = {};

async function api(path, body) {
  const options = body === undefined ? {} : {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) };
  const response = await fetch(path, options);
  if (!response.ok) throw new Error(`${path}: ${response.status} ${response.statusText}`);
  return response.json();
}

function el(tag, props = {}, children = []) {
  const node = document.createElement(tag);
  Object.assign(node, props);
  for (const child of children) node.append(child);
  return node;
}

function figure(design, group, fig) {
  const img = el("img", { src: `data:image/png;base64,${fig.png}`, alt: fig.title,
                          id: `fig-${design}-${group}-${fig.id}` });
  img.className = "figure";
  return el("figure", {}, [img, el("figcaption", { textContent: fig.title })]);
}

function table(rows) {
  const body = el("tbody");
  for (const row of rows) {
    const tr = el("tr", {}, [el("td", { textContent: row.name }),
                             el("td", { textContent: row.value, className: "value" }),
                             el("td", { textContent: row.unit })]);
    tr.dataset.name = row.name;
    body.append(tr);
  }
  return el("table", {}, [body]);
}

function renderFields(design, section, rows) {
  const list = section.querySelector(".field-list");
  list.replaceChildren();
  let current = null;
  for (const row of rows) {
    if (row.section !== current) {
      current = row.section;
      list.append(el("div", { className: "section-title", textContent: `[${current}]` }));
    }
    const input = el("input", { value: row.text, id: `field-${design}-${row.key}` });
    input.dataset.key = row.key;
    input.dataset.design = design;
    if (row.invalid) input.classList.add("invalid");
    const error = el("span", { className: "error", id: `error-${design}-${row.key}` });
    input.addEventListener("change", () => edit(design, row.key, input.value, input, error));
    list.append(el("div", { className: "field" },
                   [el("label", { textContent: row.key, htmlFor: input.id }), input, error]));
  }
}

async function edit(design, key, value, input, error) {
  const start = performance.now();
  const answer = await api("/api/edit", { design, key, value });
  if (!answer.ok) {
    if (input) input.classList.add("invalid");
    if (error) error.textContent = answer.error;
    return answer;
  }
  if (input) input.classList.remove("invalid");
  if (error) error.textContent = "";
  await preview(design);
  timings.lastEditMs = performance.now() - start;
  return answer;
}

async function preview(design) {
  const section = document.getElementById(`design-${design}`);
  const start = performance.now();
  const answer = await api("/api/preview", { design });
  if (!answer.ok) { section.querySelector(".job-error").textContent = answer.error; return; }
  section.querySelector(".displacement").textContent = answer.displacement_cm3_per_rev.toFixed(5);
  section.querySelector(".preview-time").textContent =
    `preview at ${answer.step_deg.toFixed(2)} deg in ${answer.wall_time_s.toFixed(2)} s`;
  const warnings = section.querySelector(".warnings");
  warnings.replaceChildren(...answer.warnings.map(w => el("li", { textContent: w })));
  section.querySelector(".preview-figures")
    .replaceChildren(...answer.figures.map(f => figure(design, "preview", f)));
  section.querySelector(".derived").replaceWith(
    Object.assign(table(answer.summary), { className: "derived" }));
  timings.lastPreviewMs = performance.now() - start;
  section.dataset.previewed = String(Number(section.dataset.previewed || 0) + 1);
}

async function run(design, analysis) {
  const section = document.getElementById(`design-${design}`);
  const box = section.querySelector(".job");
  const failure = section.querySelector(".job-error");
  failure.hidden = true;
  box.hidden = false;
  section.querySelector(".download-result").hidden = true;
  const job = await api("/api/run", { design, analysis });
  section.dataset.job = job.id;
  section.querySelector(".cancel").onclick = () => api(`/api/job/${job.id}/cancel`, {});
  clearInterval(polls[design]);
  const show = (view) => {
    box.querySelector("progress").value = view.progress;
    box.querySelector(".job-message").textContent =
      `${view.analysis}: ${view.message} (${view.elapsed_s.toFixed(1)} s)`;
    section.dataset.jobState = view.state;
    if (view.state === "running") return false;
    clearInterval(polls[design]);
    if (view.state === "done") {
      const link = section.querySelector(".download-result");
      link.href = `/download/result/${view.id}`;
      link.hidden = false;
      const results = section.querySelector(".results");
      const block = el("div", { id: `result-${design}-${view.analysis}` },
                       [el("h3", { textContent: view.analysis + (view.cached ? " (cached)" : "") }),
                        el("div", { className: "figures" },
                           view.result.figures.map(f => figure(design, view.analysis, f))),
                        table(view.result.summary)]);
      const old = document.getElementById(block.id);
      if (old) old.replaceWith(block); else results.prepend(block);
    } else {
      failure.hidden = false;
      failure.textContent = `${view.analysis}: ${view.message}`;
    }
    return true;
  };
  if (show(job)) return;
  polls[design] = setInterval(async () => show(await api(`/api/job/${job.id}`)), 300);
}

function renderDesign(name, data) {
  const section = document.getElementById("design-template").content.firstElementChild
    .cloneNode(true);
  section.id = `design-${name}`;
  section.querySelector(".design-title").textContent = `design ${name}: ${data.name}`;
  section.querySelector(".download-pump").href = `/download/pump/${name}`;
  section.querySelector(".download-report").href = `/download/report/${name}`;
  for (const button of section.querySelectorAll("button[data-analysis]")) {
    button.addEventListener("click", () => run(name, button.dataset.analysis));
  }
  const add = section.querySelector(".add");
  add.addEventListener("click", async () => {
    const key = section.querySelector(".new-key").value;
    const value = section.querySelector(".new-value").value;
    const answer = await edit(name, key, value, null, section.querySelector(".add-error"));
    if (answer.ok) renderFields(name, section, answer.rows);
  });
  renderFields(name, section, data.rows);
  return section;
}

async function load() {
  state = await api("/api/state");
  document.getElementById("pump-name").textContent = state.designs.A.source;
  document.getElementById("compare").checked = state.compare;
  const main = document.getElementById("designs");
  main.classList.toggle("compare", state.compare);
  main.replaceChildren(...Object.entries(state.designs).map(([n, d]) => renderDesign(n, d)));
  if (timings.interactive === undefined) timings.interactive = performance.now();
  document.body.dataset.interactive = "true";
  await Promise.all(Object.keys(state.designs).map(preview));
  if (timings.ready === null) timings.ready = performance.now();
  document.body.dataset.ready = "true";
}

document.getElementById("compare").addEventListener("change", async (event) => {
  document.body.dataset.ready = "false";
  await api("/api/compare", { on: event.target.checked });
  await load();
});

load();
