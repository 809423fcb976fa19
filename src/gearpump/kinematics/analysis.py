"""Kinematic analysis of a gear pair over one revolution of the driving gear.

Combines the transverse mesh-cycle sweep (:mod:`gearpump.kinematics.sweep`) over the axial
slices into per-revolution curves for every tooth space of both gears, and returns a
:class:`~gearpump.results.kinematics.KinematicsResult`.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from gearpump.geometry.gear_pair import GearPair, build_gear_pair
from gearpump.kinematics.closed_form import (
    displacement_closed_form,
    flow_irregularity_closed_form,
    kinematic_flow_closed_form,
)
from gearpump.kinematics.sweep import slice_shifts, sweep_mesh_cycle
from gearpump.results.kinematics import KinematicsResult

#: normal backlash [m] used for the kinematic sweep of a tight (zero-backlash) mesh
KINEMATIC_MIN_BACKLASH = 2e-7
#: ... at most this fraction of the normal module [-], so that a tiny gear is not thinned
#: out of shape (the verdict on a design does not depend on its absolute size)
KINEMATIC_MIN_BACKLASH_PER_MODULE = 2e-4


def with_minimum_backlash(pair: GearPair, minimum: float | None = None) -> GearPair:
    r"""Return the same pair with at least ``minimum`` normal backlash, made by thinning the teeth.

    The default minimum is :math:`\min(0.2\,\mu m,\; 2\cdot10^{-4} m_n)`. A tight mesh touches
    on both flanks; real pumps and ideal relief grooves see single-flank contact, so the
    kinematics of a zero-backlash pair is taken as its limit of vanishing backlash. For the
    Table 1 pump 0.2 um changes the full tooth space by 3e-5 and the
    displacement by 4e-7 (relative).

    Parameters
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).
    minimum : float, optional
        Smallest normal backlash [m].

    Returns
    -------
    GearPair
        ``pair`` itself when its backlash is already at least ``minimum``, else a pair rebuilt
        with that backlash.
    """
    if minimum is None:
        minimum = min(KINEMATIC_MIN_BACKLASH,
                      KINEMATIC_MIN_BACKLASH_PER_MODULE * pair.normal_module)
    if pair.normal_backlash >= minimum:
        return pair
    return build_gear_pair(
        teeth=pair.teeth, normal_module=pair.normal_module,
        normal_pressure_angle=pair.normal_pressure_angle, facewidth=pair.facewidth,
        helix_angle=pair.helix_angle, profile_shift=pair.profile_shift,
        addendum_coefficient=pair.addendum_coefficient,
        dedendum_coefficient=pair.dedendum_coefficient,
        root_fillet_coefficient=pair.root_fillet_coefficient,
        tip_diameter=(2 * pair.tip_radius[0], 2 * pair.tip_radius[1]),
        center_distance=pair.center_distance, backlash=minimum)


def _sum_slices(values: np.ndarray, shifts: np.ndarray) -> np.ndarray:
    """Mean over slices of a periodic array sampled on the grid, each slice shifted."""
    return np.mean([np.roll(values, -s) for s in shifts], axis=0)


def analyse_kinematics(pair: GearPair, speed: float, angular_step: float = math.radians(0.1),
                       axial_slices: int = 24, flank_points: int = 120,
                       progress: bool = False) -> KinematicsResult:
    r"""Compute tooth-space volumes, kinematic flow and trapped volume over a revolution.

    The outlet flow is the rate at which the tooth spaces open to the outlet shrink (the
    kinematic flow of an ideal pump: the :math:`dV_i/d\vartheta` terms of thesis Eqns 27-29,
    without leakage); it is checked
    against the closed forms of :mod:`gearpump.kinematics.closed_form` (the displacement
    replaces thesis Eqn 19).

    Parameters
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).
    speed : float
        Driving-gear speed :math:`\omega_1` [rad/s] (flows scale linearly with it).
    angular_step : float
        Requested angular step [rad]; rounded so that a mesh cycle has an integer number
        of steps.
    axial_slices : int
        Number of axial slices for helical gears [-] (ignored for spur gears).
    flank_points : int
        Points per involute flank [-].
    progress : bool
        Show a progress bar over the mesh cycle.

    Returns
    -------
    KinematicsResult
        Volumes [m^3], their rates [m^3/rad], flows [m^3/s] and the trapped volume [m^3]
        against the driving-gear angle [rad], with the closed-form checks in ``attrs``.
    """
    z1, z2 = pair.teeth
    pair = with_minimum_backlash(pair)
    cyc = sweep_mesh_cycle(pair, angular_step, flank_points=flank_points, progress=progress)
    n, step = cyc.n_steps, cyc.step
    b = pair.facewidth
    shifts = slice_shifts(pair, axial_slices, step)
    n_rev = z1 * n
    theta = np.arange(n_rev) * step

    def per_rev(cycle_values):
        return np.tile(cycle_values, z1)

    # volumes of every space: curve of space 0 sampled on the driving-angle grid
    c1 = _sum_slices(cyc.space_curve1, shifts) * b
    c2 = _sum_slices(cyc.space_curve2, shifts) * b
    m = np.arange(n_rev)
    vol1 = np.stack([c1[(m + k * n) % (z1 * n)] for k in range(z1)])
    vol2 = np.stack([c2[(m - j * n) % (z2 * n)] for j in range(z2)])
    dvol1 = (np.roll(vol1, -1, axis=1) - np.roll(vol1, 1, axis=1)) / (2 * step)
    dvol2 = (np.roll(vol2, -1, axis=1) - np.roll(vol2, 1, axis=1)) / (2 * step)

    # flows: midpoint rates -> nodes, then slices
    def to_nodes(rate_mid):
        return 0.5 * (rate_mid + np.roll(rate_mid, 1))

    q_out = per_rev(_sum_slices(to_nodes(cyc.outlet_rate), shifts)) * b * speed
    q_in = per_rev(_sum_slices(to_nodes(cyc.inlet_rate), shifts)) * b * speed
    q_cf_cycle = kinematic_flow_closed_form(pair, np.arange(n) * step, speed)
    q_cf = per_rev(_sum_slices(q_cf_cycle, shifts))
    trapped = per_rev(_sum_slices(cyc.trapped_area, shifts)) * b
    gap_cycle = np.min([np.roll(cyc.min_flank_gap, -s) for s in shifts], axis=0)
    gap = per_rev(gap_cycle)

    disp_balance = z1 * b * (cyc.space_full1 + cyc.space_full2 - sum(cyc.pocket_minima))
    disp_flow = float(np.sum(q_out) * step / speed)
    disp_cf = displacement_closed_form(pair)
    has_trap = trapped > 0
    irregularity_num = float((q_out.max() - q_out.min()) / q_out.mean())
    irregularity_cf = flow_irregularity_closed_form(pair, axial_slices=len(shifts))

    def var(dims, data, units, long_name):
        return (dims, data, {"units": units, "long_name": long_name})

    ds = xr.Dataset(
        data_vars={
            "tooth_space_volume_drive": var(("space_drive", "theta"), vol1, "m^3",
                                            "volume of each tooth space of the driving gear"),
            "tooth_space_volume_driven": var(("space_driven", "theta"), vol2, "m^3",
                                             "volume of each tooth space of the driven gear"),
            "tooth_space_dvolume_drive": var(("space_drive", "theta"), dvol1, "m^3/rad",
                                             "dV/dtheta_1, driving gear"),
            "tooth_space_dvolume_driven": var(("space_driven", "theta"), dvol2, "m^3/rad",
                                              "dV/dtheta_1, driven gear"),
            "kinematic_flow": var("theta", q_out, "m^3/s",
                                  "kinematic delivery flow (numerical, outlet side)"),
            "kinematic_flow_inlet": var("theta", q_in, "m^3/s",
                                        "kinematic suction flow (numerical, inlet side)"),
            "kinematic_flow_closed_form": var("theta", q_cf, "m^3/s",
                                              "kinematic delivery flow (closed form)"),
            "trapped_volume": var("theta", trapped, "m^3", "trapped volume between two contacts"),
            "min_flank_distance": var("theta", gap, "m",
                                      "minimum distance between non-contacting meshing flanks"),
            "point_K": var(("theta_cycle", "xy"), cyc.point_k, "m",
                           "contact point K (front section, one mesh cycle)"),
            "point_H": var(("theta_cycle", "gear", "xy"), cyc.point_h, "m",
                           "minimum-distance points H on gear 1 and gear 2"),
        },
        coords={
            "theta": ("theta", theta, {"units": "rad", "long_name": "driving-gear angle"}),
            "theta_cycle": ("theta_cycle", np.arange(n) * step, {"units": "rad"}),
            "space_drive": np.arange(z1), "space_driven": np.arange(z2),
            "xy": ["x", "y"], "gear": [1, 2],
        },
        attrs={
            "speed_rad_per_s": float(speed),
            "angular_step_rad": float(step),
            "axial_slices": int(len(shifts)),
            "facewidth_m": float(b),
            "teeth": [int(z1), int(z2)],
            "displacement_m3_per_rev": float(disp_balance),
            "displacement_flow_integral_m3_per_rev": disp_flow,
            "displacement_closed_form_m3_per_rev": float(disp_cf),
            "flow_irregularity": irregularity_cf,
            "flow_irregularity_closed_form": irregularity_cf,
            "flow_irregularity_numerical": irregularity_num,
            "trapped_volume_min_m3": float(trapped[has_trap].min()) if has_trap.any() else 0.0,
            "trapped_volume_max_m3": float(trapped[has_trap].max()) if has_trap.any() else 0.0,
            "tooth_space_volume_max_drive_m3": float(cyc.space_full1 * b),
            "tooth_space_volume_max_driven_m3": float(cyc.space_full2 * b),
            "min_flank_distance_m": float(np.nanmin(gap)) if np.isfinite(gap).any() else float("nan"),
            "mean_flow_m3_s": float(q_out.mean()),
            "conventions": "pump frame: O1 at origin, O2 at (a,0); gear 1 counter-clockwise; outlet y<0",
        },
    )
    return KinematicsResult(ds)
