"""Chapter 2 analyses of one pump: modal analysis, one forced response, speed x pressure sweeps."""

from __future__ import annotations

import math
import time

import numpy as np
import xarray as xr

from gearpump.budget import check_time
from gearpump.config.schema import PumpInput
from gearpump.dynamics.linear import modal_analysis
from gearpump.dynamics.model import N_HARMONICS, DynamicModel
from gearpump.dynamics.response import simulate_setups
from gearpump.results.dynamics import ModalResult, SweepResult
from gearpump.studies.inputs import PUMP_KEYS, dynamic_model, edge_keys, trapped_law

RPM = 2 * math.pi / 60


def build_model(pump: PumpInput) -> DynamicModel:
    """Return the dynamic model of ``pump`` (:func:`gearpump.studies.inputs.dynamic_model`).

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    Returns
    -------
    DynamicModel
        The 6-DOF model (thesis Eqns 1-8).
    """
    return dynamic_model(pump)


@edge_keys(PUMP_KEYS)
def run_modal(pump: PumpInput, speeds_rpm=None) -> ModalResult:
    """Run the modal analysis of the linearised model (thesis §2.4.1).

    Natural frequencies and modes at the pump's operating point, plus the frequencies over a
    speed range for the Campbell diagram (bearing damping and load direction vary).

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    speeds_rpm : array_like or None
        Speeds [rpm] of the Campbell diagram; None: 500 to 6000 rpm in 56 points.

    Returns
    -------
    ModalResult
        Frequencies [Hz], modes, participation and the Campbell diagram.
    """
    model = build_model(pump)
    speed = pump.operating.speed
    setup = model.setup(speed, pump.operating.outlet_pressure, trapped_law(pump), check_steps=False)
    freq, shapes, part, flags = modal_analysis(model.params, speed, setup.load_angles,
                                               return_flags=True)
    if speeds_rpm is None:
        speeds_rpm = np.linspace(500, 6000, 56)
    campbell = []
    for n in speeds_rpm:
        s = model.setup(n * RPM, pump.operating.outlet_pressure, trapped_law(pump),
                        check_steps=False)
        campbell.append(s.natural_frequencies)
    return ModalResult(pump_name=pump.pump.name, frequencies=freq, shapes=shapes,
                       participation=part, load_angles=setup.load_angles, speed=speed,
                       teeth=model.pair.teeth, campbell_speeds_rpm=np.asarray(speeds_rpm),
                       campbell_frequencies=np.array(campbell),
                       base_radii=model.params.base_radii, flags=flags)


def run_sweep(pump: PumpInput, speeds_rpm, outlet_pressures, trap: str | None = None,
              progress: bool = False, speed_key: str = "operating.speed",
              trap_key: str = "trap") -> SweepResult:
    """Run the forced response over speeds x outlet pressures (thesis §2.4.2).

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    speeds_rpm : array_like
        Driving-gear speeds [rpm].
    outlet_pressures : array_like
        Absolute outlet pressures [Pa].
    trap : str or None
        Trapped-pressure case (:func:`gearpump.studies.inputs.trapped_law`); None: the pump
        file's.
    progress : bool
        Show a progress bar.
    speed_key : str
        Where the speeds came from (``"--speeds"`` from the CLI), for the refusal of a point too
        slow for the explicit integrator.
    trap_key : str
        Where ``trap`` came from (``"--trap"`` from the CLI), for the refusal of an unknown
        trap case.

    Returns
    -------
    SweepResult
        Mesh-force, DTE and bearing-force metrics on the (outlet_pressure, speed) grid.
    """
    t0 = time.perf_counter()
    model = build_model(pump)
    law = trapped_law(pump, trap, trap_key)
    speeds_rpm = np.asarray(speeds_rpm, dtype=float)
    pressures = np.asarray(outlet_pressures, dtype=float)
    setups = []
    with edge_keys({**PUMP_KEYS, "speed": speed_key}):
        for p in pressures:
            check_time("the set-up of the sweep's operating points")
            setups.extend(model.setup(n * RPM, p, law) for n in speeds_rpm)
        res = simulate_setups(model, setups, progress=progress)
    npr, ns = len(pressures), len(speeds_rpm)

    def grid(key, shape=()):
        return np.array([r[key] for r in res]).reshape((npr, ns) + shape)

    ds = xr.Dataset(
        data_vars={
            "mesh_force_rms": (("outlet_pressure", "speed"), grid("mesh_force_rms"),
                               {"units": "N", "long_name": "true RMS of mesh-force harmonics 1-5"}),
            "mesh_force_mean": (("outlet_pressure", "speed"), grid("mesh_force_mean"), {"units": "N"}),
            "mesh_force_harmonics": (("outlet_pressure", "speed", "harmonic"),
                                     grid("mesh_force_harmonics", (N_HARMONICS,)), {"units": "N"}),
            "dte_rms": (("outlet_pressure", "speed"), grid("dte_rms"),
                        {"units": "m", "long_name": "true RMS of dynamic transmission error harmonics 1-5"}),
            "bearing_force_rms": (("outlet_pressure", "speed", "gear", "direction"),
                                  grid("bearing_force_rms", (2, 2)),
                                  {"units": "N", "long_name": "true RMS of bearing-force harmonics 1-5"}),
            "bearing_force_mean": (("outlet_pressure", "speed", "gear", "direction"),
                                   grid("bearing_force_mean", (2, 2)), {"units": "N"}),
            "contact_loss_fraction": (("outlet_pressure", "speed"), grid("contact_loss_fraction"),
                                      {"units": "1"}),
            "back_contact_fraction": (("outlet_pressure", "speed"), grid("back_contact_fraction"),
                                      {"units": "1"}),
            "impacts_per_period": (("outlet_pressure", "speed"), grid("impacts_per_period"),
                                   {"units": "1"}),
            "simulated_mesh_periods": (("outlet_pressure", "speed"), grid("periods"), {"units": "1"}),
            "converged": (("outlet_pressure", "speed"), grid("converged").astype(np.int8),
                          {"units": "1", "long_name": "periodic steady state reached (1) or not (0)"}),
            "natural_frequencies": (("outlet_pressure", "speed", "mode"),
                                    np.array([s.natural_frequencies for s in setups]).reshape(npr, ns, 6),
                                    {"units": "Hz"}),
        },
        coords={
            "outlet_pressure": ("outlet_pressure", pressures, {"units": "Pa"}),
            "speed": ("speed", speeds_rpm, {"units": "rpm"}),
            "harmonic": np.arange(1, N_HARMONICS + 1),
            "gear": [1, 2], "direction": ["LOA", "OLOA"], "mode": np.arange(1, 7),
        },
        attrs={"pump": pump.pump.name, "trapped_pressure": trap or pump.dynamics.trapped_pressure,
               "teeth": list(model.pair.teeth), "inlet_pressure_pa": pump.operating.inlet_pressure,
               "wall_time_s": time.perf_counter() - t0},
    )
    return SweepResult(ds)
