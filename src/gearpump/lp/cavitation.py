r"""Cavitation outputs of a periodic LP solution (docs/cavitation.md).

- :func:`gas_fractions`: the free-gas volume fraction of every tooth-space CV at every frame,
  from the recorded pressures and free-air fractions and the mixture law of
  :mod:`gearpump.fluid.mixture` (with ``cavitation_model = "none"``: the void fraction
  :math:`(P_f - P)/K_c` of the liquid law's floor, :mod:`gearpump.fluid.density_kernel`);
- :func:`gas_at_outlet_opening`: the fraction a tooth space carries into the delivery, taken
  on the last frame before it first opens to the outlet (port or groove);
- :func:`cavitation_number`: :math:`\sigma = (p_{in} - p_v)/(\tfrac12\rho u_{tip}^2)`,
  :math:`u_{tip} = \omega r_a`.

Pure numpy over the recorded cycle; SI.
"""

from __future__ import annotations

import math

import numpy as np

from gearpump.fluid.mixture import gas_fraction_array
from gearpump.lp.integrator import _BAND_POINTS, _BAND_WEIGHTS
from gearpump.lp.network import ORIFICE_KINDS

#: a tooth space that carries more free gas than this volume fraction into the delivery is
#: ``cavitating`` (the collapse at the outlet opening is what Chapter 4's sensors hear;
#: 0.1 % is the incipient stage, well before eta_v drops) [-]
CAVITATION_GAS_FRACTION = 1e-3

_OUTLET = tuple(ORIFICE_KINDS.index(k) for k in ("port_outlet", "groove_outlet"))


def _space_angles(sol) -> np.ndarray:
    """Return the angle of each state label's space in slice 0 at every frame.

    From the line of centres, in [0, 2 pi) [rad], (n, Zc) (the state -> table mapping of
    :func:`gearpump.lp.network.build_network`).
    """
    tables = sol.tables
    n = tables.n_steps
    z1, z2 = tables.teeth
    shift = sol.slice_shifts[0] if sol.slice_shifts else 0
    frames = np.arange(n)
    frame_t = (frames + shift) % n
    cyc = (frames + shift) // n
    gear_of = np.array([0] * z1 + [1] * z2)
    local_of = np.concatenate([np.arange(z1), np.arange(z2)])
    col = np.where(gear_of[None, :] == 0, (local_of[None, :] + cyc[:, None]) % z1,
                   z1 + (local_of[None, :] - cyc[:, None]) % z2)
    return np.mod(tables.space_angle[frame_t[:, None], col], 2 * math.pi)


def gas_fractions(sol) -> np.ndarray:
    """Return the free-gas volume fraction (n, n_cv) of every tooth-space CV [-].

    Parameters
    ----------
    sol : LPSolution
        The periodic solution (:mod:`gearpump.lp.solver`).

    Returns
    -------
    ndarray
        Volume fractions at every frame of the cycle, in [0, 1) [-].
    """
    net = sol.network
    n_cv = net.n_slices * net.cvs_per_slice
    p = sol.pressures[:, :n_cv]
    gas = sol.gas
    if gas[0] == 0.0:
        law = sol.oil.law
        return np.clip((law[5] - p) / law[6], 0.0, 1.0)
    y_air = np.broadcast_to(sol.air[:n_cv], p.shape)
    y_free = sol.free_air[:, :n_cv]
    head = net.centrifugal_head
    if head is None:
        return gas_fraction_array(p, sol.oil.law, gas, y_free, y_air)
    # the volume mean over the centrifugal band of each space (node_storage_density)
    out = np.zeros_like(p)
    for point, weight in zip(_BAND_POINTS, _BAND_WEIGHTS):
        out += weight * gas_fraction_array(p - point * head[None, :n_cv], sol.oil.law, gas,
                                           y_free, y_air)
    return out


def outlet_openings(sol) -> list[tuple[int, int]]:
    r"""Return the (frame, node) of each tooth space's first opening to the outlet in the cycle.

    An opening is a frame where the space is joined to the outlet chamber (port or groove,
    coefficient > 0) and was not on the frame before (frames 1..n of the cycle tables,
    frame n being the next cycle's frame 0 in this cycle's numbering). Of the openings
    on the outlet side (angle in :math:`(\pi, 2\pi)`), each gear keeps those within one
    pitch of its first, the sealed arc's end: the later ones are the mesh's groove
    connections of the trapped volume.

    Parameters
    ----------
    sol : LPSolution
        The periodic solution.

    Returns
    -------
    list of tuple of int
        ``(i, q)``: the space ``q`` opens between frames ``i - 1`` and ``i``.
    """
    net = sol.network
    n = sol.tables.n_steps
    z1, z2 = sol.tables.teeth
    zc = net.cvs_per_slice
    n_cv = net.n_slices * zc
    oa, ok, kinds = net.orifice_a, sol.orifice_k, net.orifice_kind[0]
    joined = np.zeros((n + 1, n_cv), dtype=bool)
    for c in range(oa.shape[1]):
        if kinds[c] not in _OUTLET:
            continue
        a = oa[:, c]
        sel = (a >= 0) & (a < n_cv) & (ok[:, c] > 0.0)
        joined[np.nonzero(sel)[0], a[sel]] = True
    phi = np.tile(_space_angles(sol), (1, net.n_slices))
    events = []
    for i in range(1, n + 1):
        new = np.nonzero(joined[i] & ~joined[i - 1])[0]
        for q in new:
            angle = phi[i - 1, q]
            if angle > math.pi:
                events.append((i, int(q), angle, 0 if q % zc < z1 else 1))
    kept = []
    for g, z in ((0, z1), (1, z2)):
        angles = [e[2] for e in events if e[3] == g]
        if not angles:
            continue
        first = min(angles)
        kept += [(e[0], e[1]) for e in events if e[3] == g and e[2] < first + 2 * math.pi / z]
    return kept


def gas_at_outlet_opening(sol, fractions: np.ndarray | None = None) -> float:
    """Return the largest free-gas fraction a tooth space carries into the delivery [-].

    Parameters
    ----------
    sol : LPSolution
        The periodic solution.
    fractions : ndarray, optional
        :func:`gas_fractions` of ``sol`` [-] (computed when not given).

    Returns
    -------
    float
        The fraction on the frame before each opening of :func:`outlet_openings`, largest
        over the openings (0 with none) [-].
    """
    if fractions is None:
        fractions = gas_fractions(sol)
    values = [fractions[i - 1, q] for i, q in outlet_openings(sol)]
    return float(max(values)) if values else 0.0


def cavitation_number(inlet_pressure: float, vapour_pressure: float, density: float,
                      speed: float, tip_radius: float) -> float:
    r"""Return :math:`\sigma = (p_{in} - p_v)/(\tfrac12\rho u_{tip}^2)`, :math:`u_{tip} = \omega r_a`.

    The inlet's margin above the vapour pressure over the dynamic pressure of the tooth
    tips (docs/cavitation.md; the form of the hydraulic-machine cavitation number, e.g.
    Brennen, *Cavitation and Bubble Dynamics*, 1995, §1.4, on the tip speed as in
    Battarra & Mucchi's cavitation studies of gear pumps).

    Parameters
    ----------
    inlet_pressure, vapour_pressure : float
        Absolute pressures [Pa].
    density : float
        Oil density at the inlet [kg/m^3].
    speed : float
        Driving-gear speed [rad/s].
    tip_radius : float
        Driving-gear tip radius [m].

    Returns
    -------
    float
        :math:`\sigma` [-].
    """
    u_tip = speed * tip_radius
    return (inlet_pressure - vapour_pressure) / (0.5 * density * u_tip * u_tip)


def onset_and_drop(speeds_rpm, cavitating, volumetric_efficiency,
                   drop_fraction: float = 0.01) -> tuple[np.ndarray, np.ndarray]:
    r"""Return the cavitation-onset and efficiency-drop speeds of sweeps along their last axis.

    Onset: the first speed at which ``cavitating`` is true. Drop: the first speed above the
    speed of the chain's maximum :math:`\eta_v` at which
    :math:`\eta_v < (1 - f)\max\eta_v` (``f = drop_fraction``). NaN entries (points that did
    not converge) are skipped; NaN in the output means none.

    Parameters
    ----------
    speeds_rpm : array_like
        Increasing speeds (ns,) [rpm].
    cavitating : array_like
        Whether each point cavitates (..., ns) [-]: bool, or float 1/0 with NaN for none.
    volumetric_efficiency : array_like
        Volumetric efficiency of each point (..., ns) [-]; NaN for none.
    drop_fraction : float
        Relative fall below the maximum that marks the drop [-].

    Returns
    -------
    onset : ndarray
        Onset speed (...) [rpm]; NaN where no point cavitates.
    drop : ndarray
        Efficiency-drop speed (...) [rpm]; NaN where eta_v never falls that far after its
        maximum.
    """
    speeds = np.asarray(speeds_rpm, dtype=float)
    cav = np.asarray(cavitating, dtype=float)
    eta = np.asarray(volumetric_efficiency, dtype=float)
    if cav.shape != eta.shape or cav.shape[-1:] != speeds.shape:
        raise ValueError(f"shapes differ: speeds {speeds.shape}, cavitating {cav.shape}, "
                         f"volumetric efficiency {eta.shape}")
    hit = np.nan_to_num(cav, nan=0.0) > 0.5
    onset = np.where(hit.any(axis=-1), speeds[np.argmax(hit, axis=-1)], np.nan)
    filled = np.where(np.isnan(eta), -np.inf, eta)
    at_max = np.argmax(filled, axis=-1)
    peak = np.take_along_axis(filled, at_max[..., None], axis=-1)
    after = np.arange(speeds.size) > at_max[..., None]
    below = after & (eta < (1.0 - drop_fraction) * peak)           # NaN compares false
    drop = np.where(below.any(axis=-1), speeds[np.argmax(below, axis=-1)], np.nan)
    return onset, drop


__all__ = ["CAVITATION_GAS_FRACTION", "cavitation_number", "gas_at_outlet_opening",
           "gas_fractions", "onset_and_drop", "outlet_openings"]
