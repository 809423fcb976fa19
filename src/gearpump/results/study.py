"""The collected results of a study (``gearpump study collect``) and of an optimisation.

:class:`StudyResult` is its Dataset (:mod:`gearpump.studies.study_data`): the outputs on the
study's dimensions with ``status`` and ``error``, plus quantiles or sensitivity indices.
:class:`OptimisationResult` holds the trials of ``gearpump study optimise``: the design
variables and the aggregated objectives per trial, the Pareto front and the best trial.
"""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

from gearpump.results.protocol import DatasetResult

__all__ = ["OptimisationResult", "StudyResult"]


def _finite(value):
    value = float(value)
    return value if math.isfinite(value) else None


class StudyResult(DatasetResult):
    """A study's records on its dimensions, with the analysis of its sample.

    Parameters
    ----------
    dataset : xarray.Dataset
        See :func:`gearpump.studies.study_data.build_dataset`.
    """

    @property
    def outputs(self) -> list[str]:
        """The outputs named in the study file."""
        return json.loads(self.dataset.attrs.get("outputs", "[]"))

    def _summary(self) -> dict:
        ds = self.dataset
        out = {"study": ds.attrs.get("study", ""), "analysis": ds.attrs.get("analysis", ""),
               "points": int(ds.attrs.get("points", 0)), "done": int(ds.attrs.get("done", 0)),
               "failed": int(ds.attrs.get("failed", 0)),
               "missing": int(ds.attrs.get("missing", 0)),
               "dimensions": {d: int(ds.sizes[d]) for d in ds["status"].dims}}
        stats = {}
        for name in self.outputs:
            if name not in ds or ds[name].dtype.kind != "f":
                continue
            done = ds[name].where(ds["status"] == "done").values
            finite = done[np.isfinite(done)]
            entry = {"units": ds[name].attrs.get("units", "1"), "n": int(finite.size)}
            if finite.size:
                entry.update(min=float(finite.min()), max=float(finite.max()),
                             mean=float(finite.mean()))
            if f"{name}_quantiles" in ds and ds[f"{name}_quantiles"].ndim == 1:
                q = ds[f"{name}_quantiles"]
                entry["quantiles"] = {f"q{round(p * 100):02d}": _finite(v)
                                      for p, v in zip(q["quantile"].values, q.values)}
                entry["std"] = _finite(ds[f"{name}_std"].values)
            stats[name] = entry
        out["outputs"] = stats
        for field in ("sobol_first", "sobol_total", "morris_mu_star", "morris_sigma"):
            if field in ds and ds[field].ndim == 2:
                out[field] = {str(o): {str(p): _finite(ds[field].sel(output=o, parameter=p))
                                       for p in ds["parameter"].values}
                              for o in ds["output"].values}
        notes = json.loads(ds.attrs.get("sensitivity_notes", "[]"))
        if notes:
            out["notes"] = notes
        return out

    # ------------------------------------------------------------------ figures
    def _draw(self, ax, output: str | None = None, **kw) -> None:
        """Draw one output against the first grid key, a line per value of the second key.

        With a sample as well: its median and its 5-95 % band.
        """
        from matplotlib import colormaps

        ds = self.dataset
        names = [n for n in self.outputs if n in ds and ds[n].dtype.kind == "f"]
        if not names:
            ax.text(0.5, 0.5, "no numeric output", ha="center", transform=ax.transAxes)
            return
        name = output or names[0]
        var = ds[name].where(ds["status"] == "done")
        grid = [d for d in var.dims if d != "sample" and not d.endswith("_index")]
        band = None
        if "sample" in var.dims:
            band = (var.quantile(0.05, "sample", skipna=True).drop_vars("quantile"),
                    var.quantile(0.95, "sample", skipna=True).drop_vars("quantile"))
            var = var.median("sample", skipna=True)
        yscale, ylabel = _axis_scale(ds[name])
        if not grid:
            ax.plot(np.arange(var.size), np.ravel(var.values) * yscale, "o")
            ax.set_xlabel("point")
        else:
            x = grid[0]
            scale, xlabel = _axis_scale(ds[x])
            rest = {d: 0 for d in grid[2:]}
            other = grid[1] if len(grid) > 1 else None
            values = ds[other].values if other else [None]
            colours = colormaps["viridis"](np.linspace(0.0, 0.9, len(values)))
            oscale, olabel = _axis_scale(ds[other]) if other else (1.0, "")
            ounit = olabel.rsplit("[", 1)[-1].rstrip("]")
            for value, colour in zip(values, colours):
                where = {**rest, **({other: ds[other].values.tolist().index(value)}
                                    if other else {})}
                label = f"{other} = {value * oscale:.4g} {ounit}" if other else None
                ax.plot(ds[x].values * scale, var.isel(where).values * yscale, "o-",
                        color=colour, label=label)
                if band is not None:
                    ax.fill_between(ds[x].values * scale, band[0].isel(where).values * yscale,
                                    band[1].isel(where).values * yscale, color=colour,
                                    alpha=0.15, linewidth=0)
            if other:
                ax.legend(fontsize=7)
            ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel + (" (sample median, 5-95 % band)" if band is not None else ""))
        ax.set_title(ds.attrs.get("study", ""))
        ax.grid(alpha=0.3)

    def figures(self) -> dict:
        """Return the study's figures by file stem.

        Returns
        -------
        dict of str to Figure
            The outputs on the grid (with a sample: its median and 5-95 % band), the
            histograms of a Monte Carlo sample without a grid, the sensitivity bars of a
            Sobol' or Morris design.
        """
        from gearpump.plotting import new_figure
        from gearpump.plotting import study as plots

        ds = self.dataset
        names = [n for n in self.outputs if n in ds and ds[n].dtype.kind == "f"]
        figures = {}
        grid = [d for d in ds["status"].dims if d != "sample"]
        if grid:
            for name in names:
                fig, ax = new_figure()
                self._draw(ax, output=name)
                fig.tight_layout()
                figures[f"grid_{_stem(name)}"] = fig
        method = ds.attrs.get("sample_method", "")
        if method in ("random", "lhs", "sobol_sequence") and names and not grid:
            samples = {n: ds[n].where(ds["status"] == "done").values.ravel() for n in names}
            quantiles = {n: self.summary()["outputs"].get(n, {}).get("quantiles") for n in names}
            units = {n: ds[n].attrs.get("units", "1") for n in names}
            figures["histograms"] = plots.histogram_figure(
                {n: v[np.isfinite(v)] for n, v in samples.items()}, units=units,
                quantiles={n: q for n, q in quantiles.items() if q})
        if method in ("sobol", "morris") and "output" in ds.coords and not grid:
            from gearpump.numerics.sensitivity import MorrisIndices, SobolIndices

            params = tuple(str(p) for p in ds["parameter"].values)
            for output in ds["output"].values:
                sel = {"output": output}
                if method == "sobol":
                    found = SobolIndices(params, ds["sobol_first"].sel(sel).values,
                                         ds["sobol_first_conf"].sel(sel).values,
                                         ds["sobol_total"].sel(sel).values,
                                         ds["sobol_total_conf"].sel(sel).values, None)
                else:
                    found = MorrisIndices(params, ds["morris_mu_star"].sel(sel).values,
                                          ds["morris_mu_star_conf"].sel(sel).values,
                                          ds["morris_sigma"].sel(sel).values,
                                          ds["morris_mu"].sel(sel).values)
                if np.all(np.isfinite(found.mu_star if method == "morris" else found.first)):
                    figures[f"{method}_{_stem(str(output))}"] = plots.sensitivity_figure(
                        found, str(output))
        return figures

    def plot_files(self, folder) -> list:
        """Write every figure of :meth:`figures` as a PNG into ``folder`` (atomically).

        Parameters
        ----------
        folder : str or Path
            The folder (created when missing).

        Returns
        -------
        list of Path
            The files written.
        """
        from pathlib import Path

        from gearpump.plotting import save_figure

        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        return [save_figure(fig, folder / f"{stem}.png") for stem, fig in self.figures().items()]


def _stem(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_" else "_" for c in name)


def _axis_scale(coord: xr.DataArray) -> tuple[float, str]:
    """Display scale and label of a variable (SI inside: rad/s shown in rpm, m in mm, Pa in bar)."""
    unit = coord.attrs.get("units", "1")
    shown = {"rad/s": (30 / math.pi, "rpm"), "m": (1e3, "mm"), "Pa": (1e-5, "bar"),
             "Pa*s": (1e3, "mPa s"), "rad": (180 / math.pi, "deg"),
             "m^3/s": (6e4, "L/min")}.get(unit, (1.0, unit))
    return shown[0], f"{coord.name} [{shown[1]}]"


class OptimisationResult(DatasetResult):
    """The trials of an optimisation: design variables and objectives, the front, the best.

    Variables on ``trial``: each design variable (SI, its key as name), ``objective_NAME``
    (the aggregated output), ``on_front`` and ``failed``; attributes: the objectives' senses
    and aggregates (JSON), the best trial and the study's name.

    Parameters
    ----------
    dataset : xarray.Dataset
        The trials.
    """

    @property
    def objectives(self) -> list[dict]:
        """The objectives: ``{"output", "sense", "aggregate"}``."""
        return json.loads(self.dataset.attrs.get("objectives", "[]"))

    @property
    def parameters(self) -> list[str]:
        """The design variables' keys."""
        return json.loads(self.dataset.attrs.get("parameters", "[]"))

    @property
    def best(self) -> int:
        """The best trial's index."""
        return int(self.dataset.attrs.get("best_trial", -1))

    def _summary(self) -> dict:
        ds = self.dataset
        best = self.best
        front = np.flatnonzero(ds["on_front"].values.astype(bool))

        def trial(i):
            entry = {"trial": int(i)}
            entry["parameters"] = {p: _finite(ds[p].values[i]) for p in self.parameters}
            entry["objectives"] = {o["output"]: _finite(ds[f"objective_{o['output']}"].values[i])
                                   for o in self.objectives}
            return entry

        return {"study": ds.attrs.get("study", ""), "trials": int(ds.sizes["trial"]),
                "failed_trials": int(ds["failed"].values.sum()),
                "objectives": self.objectives, "parameters": self.parameters,
                "best": trial(best) if best >= 0 else None,
                "front": [trial(i) for i in front],
                "points_run": int(ds.attrs.get("points_run", 0)),
                "points_reused": int(ds.attrs.get("points_reused", 0))}

    def _figure(self, **kw):
        from gearpump.plotting.study import pareto_figure

        ds = self.dataset
        names = [o["output"] for o in self.objectives]
        values = np.column_stack([ds[f"objective_{n}"].values for n in names])
        shown = [f"{o['aggregate']} of {o['output']}" for o in self.objectives]
        units = {s: ds[f"objective_{n}"].attrs.get("units", "1") for s, n in zip(shown, names)}
        return pareto_figure(values, [o["sense"] for o in self.objectives], shown,
                             ds["on_front"].values.astype(bool),
                             best=self.best if self.best >= 0 else None, units=units)

    def _draw(self, ax, **kw) -> None:
        ds = self.dataset
        name = self.objectives[0]["output"]
        ax.plot(ds[f"objective_{name}"].values, "o")
        ax.set_xlabel("trial")
        ax.set_ylabel(name)

    def plot_files(self, path) -> list:
        """Write the Pareto figure to ``path`` (atomically).

        Parameters
        ----------
        path : str or Path
            The image file.

        Returns
        -------
        list of Path
            ``[path]``.
        """
        from gearpump.plotting import save_figure

        return [save_figure(self.plot(), path)]
