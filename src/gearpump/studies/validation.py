r"""Measured-data validation of the LP model (thesis §3.7-3.8).

A batch of nominally identical pumps, each with its measured clearances, tested at several
speeds and pressures.

Each row of the test table is simulated with its own clearances and operating point; the
predicted volumetric efficiency is compared with the measured one on the same definition
(docs/efficiency.md §4): with ``efficiency_basis`` = ``geometric`` (the default) both are
:math:`Q_e/(V_g n)`, the flow ratio to the ISO 5598 geometric displacement of the pump file's
gears; with ``derived`` both are :math:`\eta_v = Q_e/(V_i n)` (ISO 4409), the measured one on
the test's own ISO 8426 derived displacement (column ``derived_displacement``) or as given
(column ``volumetric_efficiency``), the predicted one on the model's. The rows run on the
processes the caller gives (the CLI: every core), and a sensitivity study gives
:math:`\partial\eta_v/\partial c` for each clearance by central differences at the pump
file's nominal clearances, on the table's basis.

Table columns (units in the headers, :mod:`gearpump.config.tables`): ``sample``,
``radial_clearance_1``, ``radial_clearance_2``, ``lateral_clearance``, ``speed``,
``delta_p``, ``temperature``, ``flow``, optional ``torque``, ``volumetric_efficiency``
(measured, on the row's basis), ``derived_displacement`` (measured, ISO 8426) and the text
column ``efficiency_basis`` (``geometric`` | ``derived``, per row).
"""

from __future__ import annotations

import math

import numpy as np

from gearpump.config.loader import replace_si
from gearpump.config.schema import PumpInput
from gearpump.config.tables import read_table
from gearpump.errors import InputError
from gearpump.kinematics.closed_form import displacement_closed_form
from gearpump.studies.geometry import gear_pair_from_input

COLUMNS = {"sample": "1", "radial_clearance_1": "m", "radial_clearance_2": "m",
           "lateral_clearance": "m", "speed": "rad/s", "delta_p": "Pa", "temperature": "K",
           "flow": "m^3/s"}
OPTIONAL = {"torque": "N*m", "volumetric_efficiency": "1", "derived_displacement": "m^3/rev"}

#: definitions the measured efficiency may use (text column ``efficiency_basis``); the first
#: is the default of a table without the column (the tables before issue 11: Q / (V_g n))
EFFICIENCY_BASES = ("geometric", "derived")

#: clearance step of the sensitivity study [m]
SENSITIVITY_STEP = 2e-6


def read_tests(path) -> dict:
    """Read a test table: its numeric columns in SI, plus ``efficiency_basis``, one basis per row.

    Parameters
    ----------
    path : str or Path
        The CSV table (units in the headers, :mod:`gearpump.config.tables`).

    Returns
    -------
    dict
        Column -> array in SI units (speed [rad/s], delta_p [Pa], temperature [K], flow
        [m^3/s], clearances [m], ...), and ``efficiency_basis`` (``geometric`` | ``derived``).
    """
    from gearpump.config.tables import read_text_column

    table = read_table(path, COLUMNS, OPTIONAL)
    basis = read_text_column(path, "efficiency_basis", EFFICIENCY_BASES)
    table["efficiency_basis"] = np.array(basis or [EFFICIENCY_BASES[0]] * len(table["flow"]))
    return table


def measured_efficiency(table, displacement: float, path="tests") -> np.ndarray:
    """Return the measured volumetric efficiency of each row on its own basis (ISO 4409).

    The ``volumetric_efficiency`` column when given, else :math:`Q/(V n)` with :math:`V` the
    geometric ``displacement`` (basis ``geometric``) or the row's ``derived_displacement``
    (``derived``).

    Parameters
    ----------
    table : dict
        The test table (:func:`read_tests`).
    displacement : float
        Geometric displacement [m^3/rev] of the pump file's gears (ISO 5598).
    path : str or Path
        The table's path, named in a refusal.

    Returns
    -------
    ndarray
        Measured efficiency [-] per row.

    Raises
    ------
    InputError
        A ``derived`` row without a ``volumetric_efficiency`` or ``derived_displacement`` column.
    """
    from pathlib import Path

    n_rev = table["speed"] / (2 * math.pi)
    derived = table["efficiency_basis"] == "derived"
    if "volumetric_efficiency" in table:
        return np.asarray(table["volumetric_efficiency"], dtype=float)
    if derived.any() and "derived_displacement" not in table:
        row = int(np.argmax(derived)) + 1
        raise InputError(f"{Path(path).name}: data row {row}, efficiency_basis", "derived",
                         "needs a volumetric_efficiency or a derived_displacement column "
                         "(the test's ISO 8426 derived displacement)")
    v = np.where(derived, table.get("derived_displacement", displacement), displacement)
    return table["flow"] / (v * n_rev)


def pump_for(pump: PumpInput, radial, lateral, speed, delta_p, temperature) -> PumpInput:
    """Return the pump file's pump with one sample's clearances and one operating point.

    Checked by the pump file's own rules (a negative clearance or speed in a table is
    refused).

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    radial : tuple of float
        Radial tip clearances [m] of the two gears.
    lateral : float
        Lateral clearance [m].
    speed : float
        Driving-gear speed [rad/s].
    delta_p : float
        Outlet minus inlet pressure [Pa].
    temperature : float
        Oil temperature [K].

    Returns
    -------
    PumpInput
        The validated pump.
    """
    return replace_si(pump, {
        "casing.radial_clearance": (float(radial[0]), float(radial[1])),
        "casing.lateral_clearance": float(lateral),
        "operating.speed": float(speed), "operating.temperature": float(temperature),
        "operating.outlet_pressure": pump.operating.inlet_pressure + float(delta_p)})


#: pump-file keys set from each table column, for naming a broken rule by its column
_COLUMN_OF_KEY = {"casing.radial_clearance[0]": "radial_clearance_1",
                  "casing.radial_clearance[1]": "radial_clearance_2",
                  "casing.lateral_clearance": "lateral_clearance", "operating.speed": "speed",
                  "operating.temperature": "temperature", "operating.outlet_pressure": "delta_p"}


def pumps_for_rows(pump: PumpInput, table: dict, path) -> list[PumpInput]:
    """Return one validated pump per table row.

    A value that breaks a pump-file rule is refused naming the table, the row and the column.

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    table : dict
        The test table (:func:`read_tests`).
    path : str or Path
        The table's path, named in a refusal.

    Returns
    -------
    list of PumpInput
        One pump per row.

    Raises
    ------
    InputError
        Field ``NAME: data row I, COLUMN``: a value that breaks a pump-file rule.
    """
    from pathlib import Path

    pumps = []
    for i in range(len(table["flow"])):
        try:
            pumps.append(pump_for(pump, (table["radial_clearance_1"][i], table["radial_clearance_2"][i]),
                                  table["lateral_clearance"][i], table["speed"][i],
                                  table["delta_p"][i], table["temperature"][i]))
        except InputError as error:
            column = _COLUMN_OF_KEY.get(error.key, error.key)
            raise InputError(f"{Path(path).name}: data row {i + 1}, {column}", error.value,
                             f"{error.rule} (the pump file's rule for {error.key}, in SI)") from None
    return pumps


def _eta(job):
    pump, micromotion, workers = job
    if micromotion:
        from gearpump.studies.micromotion import run_micromotion

        d = run_micromotion(pump, workers=workers).result.to_dict()
    else:
        from gearpump.studies.lp import run_lp

        d = run_lp(pump, workers=workers).to_dict()
    return d["volumetric_efficiency"], d["flow_ratio_geometric"]


def predict(pumps, micromotion: bool = False, workers: int = 1, progress: bool = False,
            basis: str | None = "derived"):
    r"""Return the predicted volumetric efficiency of each pump on ``basis``.

    The rows are spread over ``workers`` processes (1: in turn, in this process; a single row
    gets the workers for its table build instead); the workers die with this process
    (:mod:`gearpump.parallel`).

    Parameters
    ----------
    pumps : list of PumpInput
        The pumps, one per row.
    micromotion : bool
        Use the coupled micromotion model instead of the LP model with centred gears.
    workers : int
        Worker processes.
    progress : bool
        Show a progress bar.
    basis : str or None
        ``derived``: :math:`\eta_v = Q_e/(V_i n)` (ISO 4409); ``geometric``:
        :math:`Q_e/(V_g n)`; None: both.

    Returns
    -------
    ndarray
        Efficiency [-] per pump, or (N, 2) [-] (derived, geometric) when ``basis`` is None.
    """
    both = _predict_both(pumps, micromotion, workers, progress)
    if basis is None:
        return both
    return both[:, EFFICIENCY_BASES[::-1].index(basis)]


def _predict_both(pumps, micromotion, workers, progress):
    from gearpump.lp.cache import check_cache_usable
    from gearpump.parallel import map_in_processes

    if int(workers) <= 1 or len(pumps) <= 1:
        # in turn; a single row builds its tables on the processes it was given
        return np.array([_eta((p, micromotion, max(1, int(workers)))) for p in pumps])
    workers = min(int(workers), len(pumps))
    jobs = [(p, micromotion, 1) for p in pumps]
    check_cache_usable()     # one warning here, not one per worker, if the cache is unusable
    return np.array(map_in_processes(_eta, jobs, workers, progress=progress, desc="validation",
                                     unit="point"))


def run_validation(pump: PumpInput, path, micromotion: bool = False, progress: bool = False,
                   workers: int = 1):
    r"""Validate the LP model against a table of measured pumps (thesis §3.7-3.8).

    Predicted against measured :math:`\eta_v` for every row, error statistics and the
    sensitivity of :math:`\eta_v` to each clearance (central differences of
    :data:`SENSITIVITY_STEP` at the nominal clearances).

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    path : str or Path
        The test table (:func:`read_tests`).
    micromotion : bool
        Use the coupled micromotion model.
    progress : bool
        Show a progress bar.
    workers : int
        Worker processes.

    Returns
    -------
    ValidationResult
        Per-row measured and predicted efficiency [-], statistics and sensitivities [1/m].
    """
    from gearpump.results.validation import ValidationResult

    t = read_tests(path)
    disp = displacement_closed_form(gear_pair_from_input(pump.gears))
    measured = measured_efficiency(t, disp, path)
    pumps = pumps_for_rows(pump, t, path)
    # sensitivity at the nominal clearances, mean speed of the table, largest pressure
    nominal = pump_for(pump, pump.casing.radial_clearance, pump.casing.lateral_clearance,
                       float(np.median(t["speed"])), float(np.max(t["delta_p"])),
                       float(np.median(t["temperature"])))
    h = SENSITIVITY_STEP
    r0, l0 = nominal.casing.radial_clearance, nominal.casing.lateral_clearance
    variants = []
    for dr1, dr2, dl in ((h, 0, 0), (-h, 0, 0), (0, h, 0), (0, -h, 0), (0, 0, h), (0, 0, -h)):
        variants.append(replace_si(nominal, {"casing.radial_clearance": (r0[0] + dr1, r0[1] + dr2),
                                             "casing.lateral_clearance": l0 + dl}))
    both = predict(pumps + variants, micromotion, workers, progress, basis=None)
    derived = t["efficiency_basis"] == "derived"
    predicted = np.where(derived, both[:len(pumps), 0], both[:len(pumps), 1])
    # the sensitivity on the table's basis (the ISO eta_v for a table that mixes them)
    basis = t["efficiency_basis"][0] if len(set(t["efficiency_basis"])) == 1 else "mixed"
    sens = both[len(pumps):, 1 if basis == "geometric" else 0]
    sensitivity = {"radial_clearance_1": (sens[0] - sens[1]) / (2 * h),
                   "radial_clearance_2": (sens[2] - sens[3]) / (2 * h),
                   "lateral_clearance": (sens[4] - sens[5]) / (2 * h)}
    result = ValidationResult.build(t, measured, predicted, sensitivity, pump, micromotion)
    result.dataset.attrs["efficiency_basis"] = basis
    result.dataset["efficiency_basis"] = ("test", t["efficiency_basis"].astype(str),
                                          {"long_name": "definition of both efficiencies"})
    return result
