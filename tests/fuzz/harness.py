"""Run one ``gearpump`` command line in-process and classify how it ended.

Classes (the promise of issue 9, item 1):

``ok``          exit 0, the JSON result parses, every promised number is finite and the
                result's own checks hold (see :func:`result_problems`);
``refusal``     exit 2 with exactly one stderr line ``error: KEY = VALUE: RULE`` (or the
                argparse form ``error: gearpump X: ...``) shorter than 600 characters;
``internal``    exit 1 "internal error", a traceback, or an exception out of ``main``;
``wrong``       exit 0 with a result that breaks its own checks (NaN or null where a number
                is promised, mass balance, convergence, non-physical values), or any result
                for a malformed value that must be refused (``Case.must_refuse``);
``messy``       exit 2 (or 0) with stderr that is not the one-line form: several lines, a
                usage block, an over-long line, a Python warning that leaked out;
``misleading``  a one-line refusal that blames a command-line flag the run was not given
                (e.g. ``--speeds`` in ``modal``), or a flag when the hostile value was in a
                pump-file key (``dynamics.mesh_stiffness`` blamed on ``--speeds``);
``hang``        the run went past its ``--max-time`` by more than the grace below, or had to
                be stopped by the harness.

Everything but ``ok`` and ``refusal`` is a failure, reported with its reproduction command.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import re
import shlex
import signal
import time
import warnings
from dataclasses import dataclass

from gearpump.cli.main import main

CLASSES = ("ok", "refusal", "internal", "wrong", "messy", "misleading", "hang")
FAILURES = frozenset(CLASSES) - {"ok", "refusal"}

#: longest refusal line accepted [characters]
MAX_LINE = 600
#: a run may overshoot its --max-time by this much before it counts as a hang [s]
GRACE = 10.0
#: stderr lines allowed next to a result (exit 0): one-line warnings of the package
_WARNING_LINE = re.compile(r"^(warning|note): .+")
_REFUSAL = re.compile(r"^error: \S.* = .*: .+|^error: gearpump( \S+)?: .+")
_BLAMED_FLAG = re.compile(r"^error: (--[a-z-]+) = ")


class HarnessTimeout(BaseException):
    """Raised by the alarm when a run overstays its hard limit (not an Exception, so that the
    CLI's own catch-all cannot swallow it)."""


@dataclass(frozen=True)
class Outcome:
    """How one run ended: its class, a one-line reason, the exit code and wall time [s]."""

    kind: str
    reason: str
    code: int | None
    wall: float
    command: str
    stderr: str

    @property
    def failed(self) -> bool:
        return self.kind in FAILURES

    def report(self) -> str:
        shown = self.stderr.strip().replace("\n", " | ")
        if len(shown) > 300:
            shown = shown[:150] + " ... " + shown[-140:]
        return (f"[{self.kind}] {self.reason} (exit {self.code}, {self.wall:.1f} s)\n"
                f"    repro: {self.command}\n    stderr: {shown}")


def reproduction(argv) -> str:
    """The shell command that reproduces a run (from the repository root)."""
    shown = [a if len(a) < 400 else a[:60] + f"...<{len(a)} chars>" for a in argv]
    return "PYTHONPATH=src python -m gearpump.cli.main " + shlex.join(shown)


def _on_alarm(signum, frame):
    raise HarnessTimeout()


def run_argv(argv, hard_limit: float):
    """(exit code or None, stdout, stderr, leaked warnings, exception, wall time)."""
    out, err = io.StringIO(), io.StringIO()
    code, exc = None, None
    previous = signal.signal(signal.SIGALRM, _on_alarm)
    signal.setitimer(signal.ITIMER_REAL, hard_limit)
    start = time.monotonic()
    try:
        with warnings.catch_warnings(record=True) as leaked, \
                contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            warnings.simplefilter("always")
            try:
                code = main(list(argv))
            except SystemExit as stop:
                code = stop.code if isinstance(stop.code, int) else 2
    except HarnessTimeout as timeout:
        exc, leaked = timeout, []
    except Exception as error:  # noqa: BLE001 - anything out of main is a finding
        exc, leaked = error, []
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    return code, out.getvalue(), err.getvalue(), list(leaked), exc, time.monotonic() - start


def run_case(case) -> Outcome:
    """Run ``case`` (a :class:`strategies.Case`) in-process and classify the outcome."""
    code, out, err, leaked, exc, wall = run_argv(case.argv, max_time_of(case) + 2 * GRACE)
    return classify(case, code, out, err, leaked, exc, wall)


def max_time_of(case) -> float:
    """The ``--max-time`` of ``case`` [s]."""
    return float(case.argv[case.argv.index("--max-time") + 1])


def classify(case, code, out: str, err: str, leaked=(), exc=None, wall: float = 0.0) -> Outcome:
    """The class of a run of ``case`` that ended with exit ``code``, ``out`` and ``err``,
    Python warnings ``leaked`` out of ``main``, exception ``exc`` (or None) after ``wall`` s."""
    max_time = max_time_of(case)
    command = reproduction(case.argv)

    def outcome(kind, reason):
        return Outcome(kind, reason, code, wall, command, err)

    if isinstance(exc, HarnessTimeout):
        return outcome("hang", f"stopped by the harness after {wall:.0f} s "
                               f"(--max-time {max_time:g})")
    if exc is not None:
        return outcome("internal", f"{type(exc).__name__} escaped main: {exc}"[:300])
    if wall > max_time + GRACE:
        return outcome("hang", f"ran {wall:.0f} s against --max-time {max_time:g}")
    lines = [line for line in err.splitlines() if line.strip()]
    if code == 1 or "internal error" in err or "Traceback" in err:
        return outcome("internal", (lines[-1] if lines else "exit 1")[:300])
    if code == 2:
        if len(lines) != 1:
            return outcome("messy", f"refusal with {len(lines)} stderr lines")
        if not _REFUSAL.match(lines[0]):
            return outcome("messy", "refusal not in the form 'error: KEY = VALUE: RULE'")
        if len(lines[0]) >= MAX_LINE:
            return outcome("messy", f"refusal line of {len(lines[0])} characters")
        if leaked:
            return outcome("messy", f"leaked Python warning: {_warning_text(leaked[0])}")
        blamed = _BLAMED_FLAG.match(lines[0])
        if blamed and blamed.group(1) not in case.argv:
            return outcome("misleading", f"blames {blamed.group(1)}, which the run was not given"
                                         + (f" (the fault is {case.fault})" if case.fault else ""))
        if (blamed and blamed.group(1) != "--set" and case.fault
                and not case.fault.startswith("-") and case.fault != "FILE"):
            return outcome("misleading", f"blames {blamed.group(1)} for a hostile {case.fault}")
        return outcome("refusal", lines[0][:200])
    if code != 0:
        return outcome("internal", f"exit status {code}")
    stray = [line for line in lines if not _WARNING_LINE.match(line)]
    if stray:
        return outcome("messy", f"result with stray stderr: {stray[0][:200]}")
    if leaked:
        return outcome("messy", f"leaked Python warning: {_warning_text(leaked[0])}")
    if case.must_refuse:
        return outcome("wrong", f"a result for a malformed {case.fault or 'input'} "
                                f"({case.family}); it must be refused")
    problems = result_problems(case, out)
    if problems:
        return outcome("wrong", "; ".join(problems)[:400])
    return outcome("ok", "result holds its checks")


def blames(outcome) -> str | None:
    """The key or flag a refusal names (``gears.teeth[0]`` -> ``gears.teeth``), or None."""
    found = re.match(r"^error: (\S+?)(\[\d+\])* = ", outcome.stderr.strip())
    return found.group(1) if found else None


def _warning_text(record) -> str:
    return f"{record.category.__name__}: {record.message}"[:200]


# ----------------------------------------------------------------------------- result checks

#: JSON keys that may be null in a valid result (a quantity that does not exist)
NULLABLE = frozenset()


def _numbers(node, path=""):
    """(path, value) of every leaf of a JSON tree."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _numbers(value, f"{path}.{key}" if path else key)
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from _numbers(value, f"{path}[{i}]")
    else:
        yield path, node


def result_problems(case, stdout: str) -> list[str]:
    """What is wrong with the JSON result of ``case`` (empty when it holds its checks)."""
    try:
        data = json.loads(stdout, parse_constant=lambda name: float("nan"))
    except json.JSONDecodeError as error:
        return [f"stdout is not JSON: {error}"]
    problems = []
    for path, value in _numbers(data):
        if value is None and path.split("[")[0] not in NULLABLE:
            problems.append(f"{path} is null")
        elif isinstance(value, float) and not math.isfinite(value):
            problems.append(f"{path} = {value}")
    if problems:
        return problems[:3]
    check = _CHECKS.get(case.command)
    try:
        return check(case, data) if check else []
    except (KeyError, TypeError, IndexError) as error:
        return [f"result lacks a promised entry: {type(error).__name__}: {error}"]


def _close(a: float, b: float, rel: float) -> bool:
    return abs(a - b) <= rel * max(abs(a), abs(b))


def _check_geometry(case, d) -> list[str]:
    p = []
    for key in ("pitch_radius_m", "base_radius_m", "tip_radius_m", "root_radius_m"):
        if any(v <= 0 for v in d[key]):
            p.append(f"{key} = {d[key]} not > 0")
    if not all(rb < ra for rb, ra in zip(d["root_radius_m"], d["tip_radius_m"])):
        p.append("root radius not below tip radius")
    if not d["transverse_contact_ratio"] >= 1.0:
        p.append(f"transverse contact ratio {d['transverse_contact_ratio']:.4g} < 1 delivered "
                 "as a result (the pair cannot transmit motion continuously)")
    if any(t <= 0 for t in d["tip_tooth_thickness_m"]):
        p.append(f"pointed tooth: tip thickness {d['tip_tooth_thickness_m']}")
    if not d["displacement_closed_form_m3_per_rev"] > 0:
        p.append("closed-form displacement not > 0")
    if "displacement_m3_per_rev" in d:
        numeric, closed = d["displacement_m3_per_rev"], d["displacement_closed_form_m3_per_rev"]
        if not _close(numeric, closed, 0.02):
            p.append(f"numerical displacement {numeric:.5g} and closed form {closed:.5g} "
                     "disagree by more than 2 %")
    return p


def _check_lp(case, d) -> list[str]:
    p = []
    if d.get("converged") is not True:
        p.append(f"converged = {d.get('converged')} delivered as a result")
    if not d["mass_balance_error"] <= 1e-6:
        p.append(f"mass balance error {d['mass_balance_error']:.3g} > 1e-6")
    eta = d["volumetric_efficiency"]
    if not 0.0 < eta <= 1.05:
        p.append(f"volumetric efficiency {eta:.6g} outside (0, 1.05]")
    if not d["min_pressure_pa"] > 0:
        p.append(f"negative absolute pressure: min {d['min_pressure_pa']:.4g} Pa")
    asked_out, asked_in = case.asked.get("outlet_pressure"), case.asked.get("inlet_pressure")
    if asked_out and asked_in and asked_out - asked_in > 0:
        delivered = d["mean_outlet_pressure_pa"]
        if abs(delivered - asked_out) > 0.05 * (asked_out - asked_in):
            p.append(f"delivers {delivered / 1e5:.4g} bar mean outlet pressure, "
                     f"{asked_out / 1e5:.4g} bar asked")
    # issue 11: eta_v = Q_e/(V_i n) (ISO 4409, <= 1); Q_e/(V_g n) is flow_ratio_geometric
    ratio = d.get("flow_ratio_geometric", eta)
    if not _close(d["mean_outlet_flow_m3_s"], ratio * d["theoretical_flow_m3_s"], 1e-9):
        p.append("mean outlet flow != flow ratio x theoretical flow")
    if "derived_displacement_m3_per_rev" in d:
        if not eta <= 1.0 + 1e-9:
            p.append(f"volumetric efficiency {eta:.12g} > 1 (derived displacement)")
        v_ratio = d["derived_displacement_m3_per_rev"] / d["geometric_displacement_m3_per_rev"]
        if not _close(ratio, eta * v_ratio, 1e-9):
            p.append("flow ratio != volumetric efficiency x V_i / V_g")
    speed = case.asked.get("speed")
    if speed:
        q_th = d["displacement_m3_per_rev"] * speed / (2 * math.pi)
        if not _close(d["theoretical_flow_m3_s"], q_th, 1e-3):
            p.append(f"theoretical flow {d['theoretical_flow_m3_s']:.6g} m^3/s != displacement x "
                     f"speed = {q_th:.6g} m^3/s")
    return p


def _check_dynamics(case, d) -> list[str]:
    p = []
    if "converged_points" not in d or "points" not in d:
        p.append("no convergence flags in the result")
    elif not 0 <= d["converged_points"] <= d["points"]:
        p.append(f"converged_points {d['converged_points']} of {d['points']}")
    if any(v < 0 for row in d["mesh_force_rms_n"] for v in row):
        p.append("negative RMS mesh force")
    asked = case.asked.get("outlet_pressure")
    if asked and not any(_close(v, asked, 1e-9) for v in d["outlet_pressures_pa"]):
        p.append(f"outlet pressures {d['outlet_pressures_pa']} do not hold the {asked:.6g} Pa asked")
    return p


def _check_modal(case, d) -> list[str]:
    f = d["natural_frequencies_hz"]
    p = []
    if len(f) != 6:
        p.append(f"{len(f)} natural frequencies for 6 degrees of freedom")
    if any(v <= 0 for v in f):
        p.append(f"non-positive natural frequency in {f}")
    if f != sorted(f):
        p.append("natural frequencies not in ascending order")
    if d.get("non_positive_eigenvalues"):
        p.append("non-positive eigenvalues delivered as a result")
    return p


def _check_bearing(case, d) -> list[str]:
    a = case.asked
    p = []
    eps = d["eccentricity_ratio"]
    if not 0.0 <= eps < 1.0:
        p.append(f"eccentricity ratio {eps} outside [0, 1): no equilibrium")
    if a:
        h_min = a["radial_clearance"] * (1 - eps)
        if not _close(d["min_film_thickness_m"], h_min, 1e-6):
            p.append(f"min film {d['min_film_thickness_m']:.6g} m != C (1 - eps) = {h_min:.6g} m")
        n = a["speed"] / (2 * math.pi)
        sommerfeld = (a["viscosity"] * n * a["length"] * a["diameter"] / a["load"]
                      * (a["diameter"] / 2 / a["radial_clearance"]) ** 2)
        if not _close(d["sommerfeld_number"], sommerfeld, 1e-6):
            p.append(f"Sommerfeld number {d['sommerfeld_number']:.6g} != mu N L D / W (R/C)^2 "
                     f"= {sommerfeld:.6g}")
        if not _close(d["load_n"], a["load"], 1e-9):
            p.append(f"load {d['load_n']} N, {a['load']} N asked")
    k, c = d["stiffness_n_per_m"], d["damping_ns_per_m"]
    if not (k[0][0] > 0 and c[0][0] > 0 and c[1][1] > 0):
        p.append(f"direct stiffness/damping not > 0: K {k}, C {c}")
    return p


_CHECKS = {"check": _check_geometry, "geometry": _check_geometry, "lp": _check_lp,
           "dynamics": _check_dynamics, "modal": _check_modal, "bearing": _check_bearing}
