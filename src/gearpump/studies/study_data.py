"""A study's records as one xarray Dataset, and the analyses of a study.

:func:`build_dataset` lays the records on the study's dimensions: ``sample`` (with a
``[sample]`` table; each sampled key a coordinate along it, SI) and one dimension per grid key
(its SI values the coordinate). Each output of the records is a variable (a list output gets a
trailing ``NAME_index`` dimension); ``status`` (done / failed / missing), ``error`` and ``key``
say what each point holds. A failed or missing point holds NaN in the numeric outputs, and its
``status`` says why; no other NaN is produced.

:func:`analyse` adds, over the ``sample`` dimension and for each numeric output of
``[study] outputs``:

- Monte Carlo designs (``random``, ``lhs``, ``sobol_sequence``): the quantiles
  ``NAME_quantiles`` (dimension ``quantile``), the mean and the standard deviation;
- ``sobol``: ``sobol_first``, ``sobol_total`` and their 95 % half-widths on
  (``output``, ``parameter``), from SALib's estimator (Saltelli 2010, Jansen);
- ``morris``: ``morris_mu_star``, its half-width, ``morris_sigma`` on (``output``,
  ``parameter``).

With a grid as well, the indices are computed for each grid point.
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from gearpump._version import __version__
from gearpump.config.study import StudyInput
from gearpump.studies.study_points import StudyPoint

__all__ = ["QUANTILES", "analyse", "build_dataset", "output_unit"]

#: probabilities of the Monte Carlo quantiles
QUANTILES = (0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99)

#: name suffix -> unit (the SI key names of the summaries)
_SUFFIX_UNITS = (("_m3_per_rev", "m^3/rev"), ("_m3_s", "m^3/s"), ("_pa", "Pa"), ("_hz", "Hz"),
                 ("_nm", "N m"), ("_n", "N"), ("_m", "m"), ("_rpm", "rpm"), ("_s", "s"),
                 ("_k", "K"), ("_w", "W"), ("_rad", "rad"), ("_kg", "kg"), ("_deg", "deg"))


def output_unit(name: str) -> str:
    """Return the unit of a summary key from its suffix ("1" for efficiencies and ratios).

    Parameters
    ----------
    name : str
        A summary key, e.g. ``"peak_pressure_pa"``, ``"leakage_m3_s.tip_drive"``.

    Returns
    -------
    str
        The unit, "1" when the name carries none.
    """
    head = name.split(".")[0]
    for suffix, unit in _SUFFIX_UNITS:
        if head.endswith(suffix):
            return unit
    return "1"


def _dims(study: StudyInput) -> tuple[list[str], list[int]]:
    from gearpump.config.study import sample_rows

    dims, sizes = [], []
    if study.sample is not None:
        dims.append("sample")
        sizes.append(sample_rows(study.sample))
    for axis in study.grid:
        dims.append(axis.key)
        sizes.append(len(axis.values))
    return dims, sizes


def _output_names(records: dict) -> dict[str, str]:
    """Output name -> kind ("number", "text", "list") over the done records, in first-seen order."""
    kinds: dict[str, str] = {}
    for record in records.values():
        if record.get("status") != "done":
            continue
        for name, value in record.get("outputs", {}).items():
            if isinstance(value, str):
                kind = "text"
            elif isinstance(value, list):
                kind = "list"
            else:
                kind = "number"
            kinds.setdefault(name, kind)
    return kinds


def build_dataset(study: StudyInput, points: list[StudyPoint], records: dict) -> xr.Dataset:
    """Lay the records of a study's points on its dimensions.

    Parameters
    ----------
    study : StudyInput
        The study.
    points : list of StudyPoint
        Its expanded points (row-major over the dimensions).
    records : dict of str to dict
        Key -> record, as held by the store.

    Returns
    -------
    xarray.Dataset
        Outputs, ``status``, ``error``, ``key`` and ``wall_time_s`` on the study's dimensions.
    """
    dims, sizes = _dims(study)
    shape = tuple(sizes)
    status = np.full(shape, "missing", dtype=object)
    error = np.full(shape, "", dtype=object)
    keys = np.full(shape, "", dtype=object)
    wall = np.full(shape, np.nan)
    kinds = _output_names(records)
    values = {name: [None] * len(points) for name in kinds}
    for flat, point in enumerate(points):
        index = np.unravel_index(flat, shape) if shape else ()
        keys[index] = point.key
        record = records.get(point.key)
        if record is None:
            continue
        status[index] = record.get("status", "failed")
        error[index] = record.get("error") or ""
        wall[index] = record.get("wall_time_s", np.nan)
        for name, value in record.get("outputs", {}).items():
            if name in values and record.get("status") == "done":
                values[name][flat] = value
    data = xr.Dataset(
        {"status": (dims, status, {"long_name": "done, failed or missing"}),
         "error": (dims, error, {"long_name": "the error of a failed point"}),
         "key": (dims, keys, {"long_name": "content hash of the point (the store's key)"}),
         "wall_time_s": (dims, wall, {"units": "s", "long_name": "wall time of the point"})})
    for name, kind in kinds.items():
        column = values[name]
        if kind == "text":
            array = np.array(["" if v is None else str(v) for v in column], dtype=object)
            data[name] = (dims, array.reshape(shape))
            continue
        if kind == "list":
            width = max(len(np.atleast_1d(v)) for v in column if v is not None)
            array = np.full((len(points), width), np.nan)
            for i, v in enumerate(column):
                if v is not None:
                    flat_v = np.asarray(v, dtype=float).ravel()
                    array[i, :flat_v.size] = flat_v
            data[name] = ([*dims, f"{name}_index"], array.reshape(shape + (width,)),
                          {"units": output_unit(name)})
            continue
        array = np.array([np.nan if v is None else float(v) for v in column])
        data[name] = (dims, array.reshape(shape), {"units": output_unit(name)})
    for axis in study.grid:
        data = data.assign_coords({axis.key: (axis.key, np.asarray(axis.si_values, dtype=float),
                                              {"units": axis.unit or "1"})})
    if study.sample is not None:
        from gearpump.studies.study_points import design_rows

        rows = design_rows(study)
        for j, parameter in enumerate(study.sample.parameters):
            data = data.assign_coords({parameter.key: ("sample", rows[:, j],
                                                       {"units": parameter.unit or "1"})})
        data = data.assign_coords(sample=np.arange(rows.shape[0]))
    data.attrs.update(
        study=study.name, analysis=study.analysis, pump=str(study.pump_path),
        gearpump_version=__version__, outputs=json.dumps(list(study.outputs)),
        sample_method=study.sample.method if study.sample is not None else "",
        points=len(points), done=int(np.sum(status == "done")),
        failed=int(np.sum(status == "failed")), missing=int(np.sum(status == "missing")))
    return data


def _numeric_outputs(study: StudyInput, data: xr.Dataset) -> list[str]:
    from gearpump.errors import InputError

    names = []
    for name in study.outputs:
        if name not in data:
            if not int(data.attrs.get("done", 0)):
                raise InputError("study.outputs", name, "no point of the study is done yet; "
                                 "run it first (gearpump study run)")
            available = [v for v in data.data_vars
                         if v not in ("status", "error", "key", "wall_time_s")]
            raise InputError("study.outputs", name, "is not an output of the analysis; it gives "
                             + (", ".join(available[:40]) if available else "none"))
        if data[name].dtype.kind == "f" and data[name].dims == data["status"].dims:
            names.append(name)
    return names


def _cells(data: xr.Dataset):
    grid = [d for d in data["status"].dims if d != "sample"]
    sizes = [data.sizes[d] for d in grid]
    for cell in (np.ndindex(*sizes) if sizes else [()]):
        yield grid, dict(zip(grid, cell))


def _sensitivity(study: StudyInput, data: xr.Dataset, names: list[str]) -> xr.Dataset:
    from gearpump.numerics import sensitivity

    spec = study.sample
    parameters = [p.key for p in spec.parameters]
    laws = [p.distribution for p in spec.parameters]
    grid = [d for d in data["status"].dims if d != "sample"]
    shape = (len(names), len(parameters), *[data.sizes[d] for d in grid])
    fields = (("sobol_first", "sobol_first_conf", "sobol_total", "sobol_total_conf")
              if spec.method == "sobol" else
              ("morris_mu_star", "morris_mu_star_conf", "morris_sigma", "morris_mu"))
    arrays = {f: np.full(shape, np.nan) for f in fields}
    notes = []
    for _, cell in _cells(data):
        where = tuple(cell[d] for d in grid)
        for i, name in enumerate(names):
            y = data[name].isel(cell).values
            if not np.all(np.isfinite(y)):
                notes.append(f"{name}: {int(np.sum(~np.isfinite(y)))} points not done "
                             f"at {cell or 'the study'}: no indices")
                continue
            if spec.method == "sobol":
                found = sensitivity.sobol_indices(parameters, y, spec.n,
                                                  second_order=spec.second_order, seed=spec.seed)
                got = (found.first, found.first_conf, found.total, found.total_conf)
            else:
                x = np.column_stack([data[k].values for k in parameters])
                found = sensitivity.morris_indices(parameters, x, y, laws, levels=spec.levels,
                                                   seed=spec.seed)
                got = (found.mu_star, found.mu_star_conf, found.sigma, found.mu)
            for field, value in zip(fields, got):
                arrays[field][(i, slice(None), *where)] = value
    dims = ["output", "parameter", *grid]
    for field in fields:
        data[field] = (dims, arrays[field], {"units": "1" if field.startswith("sobol")
                                             else "output units"})
    data = data.assign_coords(output=np.array(names, dtype=object),
                              parameter=np.array(parameters, dtype=object))
    data.attrs["sensitivity_notes"] = json.dumps(notes)
    return data


def analyse(study: StudyInput, data: xr.Dataset) -> xr.Dataset:
    """Add the Monte Carlo quantiles or the sensitivity indices of the study's outputs.

    Parameters
    ----------
    study : StudyInput
        The study.
    data : xarray.Dataset
        From :func:`build_dataset`.

    Returns
    -------
    xarray.Dataset
        ``data`` with the analysis variables (see the module docstring).
    """
    if not study.outputs:
        return data
    names = _numeric_outputs(study, data)
    if study.sample is None or not names:
        return data
    if study.sample.method in ("sobol", "morris"):
        from gearpump.studies.inputs import edge_keys
        from gearpump.studies.study_points import STUDY_KEYS

        with edge_keys(STUDY_KEYS):
            return _sensitivity(study, data, names)
    for name in names:
        done = data[name].where(data["status"] == "done")
        q = done.quantile(list(QUANTILES), dim="sample", skipna=True)
        data[f"{name}_quantiles"] = q.rename({"quantile": "quantile"}).assign_attrs(
            units=data[name].attrs.get("units", "1"))
        data[f"{name}_mean"] = done.mean("sample", skipna=True).assign_attrs(
            units=data[name].attrs.get("units", "1"))
        data[f"{name}_std"] = done.std("sample", ddof=1, skipna=True).assign_attrs(
            units=data[name].attrs.get("units", "1"))
    return data
