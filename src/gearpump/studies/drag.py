"""Drag-torque regression of thesis Eqns 16-18 from a CSV of performance tests."""

from __future__ import annotations

import math

import numpy as np

from gearpump.config.schema import PumpInput
from gearpump.errors import InputError

COLUMNS = {"speed": "rad/s", "delta_p": "Pa", "torque": "N*m"}
OPTIONAL = {"flow": "m^3/s", "volumetric_efficiency": "1"}


def fit_drag(pump: PumpInput, tests_path):
    r"""Fit :math:`c = a_1\omega^{-a_2} + a_3` (thesis Eqn 18) to the tests' drag coefficients.

    The coefficients come from thesis Eqn 17. The theoretical flow is the measured flow over
    the measured volumetric efficiency when the CSV has both columns, else the closed-form
    displacement times the speed.

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).
    tests_path : str or Path
        CSV of performance tests: ``speed``, ``delta_p``, ``torque``, optional ``flow`` and
        ``volumetric_efficiency`` (units in the headers).

    Returns
    -------
    DragFitResult
        The drag coefficients [N s/m] per test and the fit.

    Raises
    ------
    InputError
        Non-positive speeds, an efficiency column without flow or outside (0, 1], a torque
        below the hydraulic torque, or a failed fit.
    """
    from gearpump.config.tables import read_table
    from gearpump.kinematics.closed_form import displacement_closed_form
    from gearpump.loads.drag import drag_coefficient_from_tests, fit_drag_law
    from gearpump.results.drag import DragFitResult
    from gearpump.studies.geometry import gear_pair_from_input

    pair = gear_pair_from_input(pump.gears)
    data = read_table(tests_path, COLUMNS, OPTIONAL)
    w = data["speed"]
    if np.any(w <= 0):
        raise InputError(f"{tests_path}: speed", float(w.min()), "speeds must be > 0")
    if "volumetric_efficiency" in data:
        if "flow" not in data:
            raise InputError(f"{tests_path}: columns", "volumetric_efficiency",
                             "needs the measured 'flow [L/min]' column too (Q_th = Q_out / eta_v)")
        eta = data["volumetric_efficiency"]
        if np.any((eta <= 0) | (eta > 1)):
            raise InputError(f"{tests_path}: volumetric_efficiency", float(eta.min()),
                             "must lie in (0, 1]")
        q_th = data["flow"] / eta
        source = "measured volumetric efficiency"
    else:
        q_th = displacement_closed_form(pair) * w / (2 * math.pi)
        source = "displacement from the geometry"
    c = drag_coefficient_from_tests(data["torque"], w, data["delta_p"], q_th, pair.base_radius,
                                    pair.teeth)
    if np.any(c <= 0):
        bad = int(np.sum(c <= 0))
        raise InputError(f"{tests_path}: torque", f"{bad} of {len(c)} points",
                         "the driving torque is below the hydraulic torque dP Q_th / omega there, "
                         "so Eqn 17 gives no drag; check the units and the flow/efficiency columns")
    try:
        fit = fit_drag_law(w, c)
    except (ValueError, RuntimeError) as exc:
        raise InputError(str(tests_path), f"{len(w)} points", f"the drag fit failed: {exc}") from None
    return DragFitResult(pump_name=pump.pump.name, speed=np.asarray(w), coefficient=np.asarray(c),
                         fit=fit, source=source)
