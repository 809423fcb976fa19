"""Measured-data validation of the LP model (thesis §3.7-3.8): a batch of nominally identical
pumps, each with its measured clearances, tested at several speeds and pressures.

Each row of the test table is simulated with its own clearances and operating point; the
predicted volumetric efficiency is compared with the measured one,
:math:`\\eta_v = Q/(D\\,n)`. The rows run on the processes the caller gives (the CLI: every
core), and a sensitivity study gives :math:`\\partial\\eta_v/\\partial c` for each clearance
by central differences at the pump file's nominal clearances.

Table columns (units in the headers, :mod:`gearpump.config.tables`): ``sample``,
``radial_clearance_1``, ``radial_clearance_2``, ``lateral_clearance``, ``speed``,
``delta_p``, ``temperature``, ``flow``, optional ``torque``.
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
OPTIONAL = {"torque": "N*m"}

#: clearance step of the sensitivity study [m]
SENSITIVITY_STEP = 2e-6


def read_tests(path) -> dict:
    return read_table(path, COLUMNS, OPTIONAL)


def pump_for(pump: PumpInput, radial, lateral, speed, delta_p, temperature) -> PumpInput:
    """The pump file's pump with one sample's clearances and one operating point, checked by
    the pump file's own rules (a negative clearance or speed in a table is refused)."""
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
    """One validated pump per table row; a value that breaks a pump-file rule is refused
    naming the table, the row and the column."""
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
    return d["volumetric_efficiency"]


def predict(pumps, micromotion: bool = False, workers: int = 1, progress: bool = False):
    """Predicted eta_v of each pump, the rows spread over ``workers`` processes (1: in turn, in
    this process; a single row gets the workers for its table build instead); the workers
    die with this process (:mod:`gearpump.parallel`)."""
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
    """Predicted against measured eta_v for every row, error statistics and the sensitivity
    of eta_v to each clearance; returns a :class:`~gearpump.results.validation.ValidationResult`."""
    from gearpump.results.validation import ValidationResult

    t = read_tests(path)
    disp = displacement_closed_form(gear_pair_from_input(pump.gears))
    measured = t["flow"] / (disp * t["speed"] / (2 * math.pi))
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
    eta = predict(pumps + variants, micromotion, workers, progress)
    predicted, sens = eta[:len(pumps)], eta[len(pumps):]
    sensitivity = {"radial_clearance_1": (sens[0] - sens[1]) / (2 * h),
                   "radial_clearance_2": (sens[2] - sens[3]) / (2 * h),
                   "lateral_clearance": (sens[4] - sens[5]) / (2 * h)}
    return ValidationResult.build(t, measured, predicted, sensitivity, pump, micromotion)
