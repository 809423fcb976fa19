"""The journals of the gear bushings under a load.

The static position of a journal, and its periodic orbit over the mesh cycle with the
squeeze film (the gear micromotion, thesis §3.3 Eqns 33-34 and the missing §3.6).

Each gear runs in two bushings, each carrying half its load; the film force comes from the
fast corrected short/long-bearing model (:mod:`gearpump.bearings.analytic`) with its squeeze
terms (:mod:`gearpump.bearings.mobility`). Offsets [m] in the pump frame (x along the line of
centres, y towards the inlet); gear 1 turns counter-clockwise, gear 2 clockwise.
"""

from __future__ import annotations

import numpy as np

from gearpump.bearings.analytic import corrected_force
from gearpump.bearings.mobility import journal_velocity
from gearpump.errors import ModelError
from gearpump.numerics.periodic_orbit import periodic_orbit


def bushing_positions(load, speed, sense, diameter, length, clearance, viscosity):
    r"""Return the static journal-centre offsets of one bushing under its load.

    The eccentricity ratio solves :math:`|F(\varepsilon)| = W c^2/(\mu \omega r^3 L)` by
    bisection on the corrected short/long-bearing force
    (:func:`gearpump.bearings.analytic.corrected_force`, thesis §3.3); the offset turns from the
    load by the attitude angle in the sense of rotation.

    Parameters
    ----------
    load : ndarray
        Loads (n, 2) [N] on the bushing, in the pump frame.
    speed : float
        Journal speed [rad/s] (its magnitude is used).
    sense : float
        Sense of rotation [-]: +1 counter-clockwise, -1 clockwise.
    diameter : float
        Bushing diameter [m].
    length : float
        Bushing length [m].
    clearance : float
        Radial clearance [m].
    viscosity : float
        Dynamic viscosity of the film [Pa s].

    Returns
    -------
    offsets : ndarray
        Journal-centre offsets (n, 2) [m] in the pump frame.
    eps : ndarray
        Eccentricity ratios (n,) [-].
    """
    w = np.hypot(load[:, 0], load[:, 1])
    r = 0.5 * diameter
    target = w / (viscosity * abs(speed) * r ** 3 * length / clearance ** 2)
    lo = np.full_like(w, 1e-6)
    hi = np.full_like(w, 0.98)
    ld = length / diameter
    for _ in range(60):        # vectorised bisection on |F(eps)| = target (monotone)
        mid = 0.5 * (lo + hi)
        fr, ft = corrected_force(mid, ld)
        big = np.hypot(fr, ft) > target
        hi = np.where(big, mid, hi)
        lo = np.where(big, lo, mid)
    eps = 0.5 * (lo + hi)
    fr, ft = corrected_force(eps, ld)
    attitude = np.arctan2(ft, -fr)
    beta = np.arctan2(load[:, 1], load[:, 0])
    ang = beta + sense * attitude
    e = eps * clearance
    return np.stack([e * np.cos(ang), e * np.sin(ang)], axis=1), eps


def journal_orbits(applied, frame_time, speeds, bearings, viscosity, tol_fraction=1e-4):
    """Return the periodic gear-centre offsets over the mesh cycle (thesis Eqns 33-34).

    Every journal moves so that its film, squeeze terms included, balances the load at every
    instant (:func:`gearpump.bearings.mobility.journal_velocity`; the gear inertia is
    neglected). The load is linear between frames; the orbit is the periodic solution
    (Newton shooting from the static equilibrium under the mean load), to ``tol_fraction``
    of the clearance.

    Parameters
    ----------
    applied : ndarray
        Per-bushing loads (n, 2 gears, 2) [N] at the frames, in the pump frame.
    frame_time : float
        Time [s] between frames.
    speeds : array_like
        Gear speeds [rad/s] (gear 1 counter-clockwise, gear 2 clockwise).
    bearings : BearingsInput
        The bushings: ``diameter``, ``length`` and ``radial_clearance`` [m].
    viscosity : float
        Dynamic viscosity of the film [Pa s].
    tol_fraction : float
        Tolerance of the periodic orbit [-], a fraction of the radial clearance.

    Returns
    -------
    states : ndarray
        Gear-centre offsets (n, 2, 2) [m] at the frames.
    ratio : ndarray
        Eccentricity ratios (n, 2) [-] at the frames.

    Raises
    ------
    ModelError
        Field ``bearing_radial_clearance``: the orbit did not converge, or the journal would
        touch (eccentricity ratio 0.979 or more).
    """
    n = applied.shape[0]
    c = bearings.radial_clearance
    sense = np.array([1.0, -1.0])
    speed = np.abs(np.asarray(speeds, dtype=float))
    ext = np.concatenate([applied, applied[:1]], axis=0)

    def rhs(s, x):                       # x (b, 2 gears, 2) -> dx per frame
        k = int(s) % n
        frac = s - int(s)
        load = (1.0 - frac) * ext[k] + frac * ext[k + 1]
        b = x.shape[0]
        vel = journal_velocity(x.reshape(-1, 2), np.broadcast_to(load, x.shape).reshape(-1, 2),
                               np.tile(speed, b), np.tile(sense, b), bearings.diameter,
                               bearings.length, c, viscosity)
        return frame_time * vel.reshape(x.shape)

    start = np.stack([bushing_positions(applied.mean(axis=0)[g][None], speed[g], sense[g],
                                        bearings.diameter, bearings.length, c, viscosity)[0][0]
                      for g in (0, 1)])
    orbit = periodic_orbit(rhs, start, n, perturbation=1e-3 * c, tol=tol_fraction * c)
    ratio = np.hypot(orbit.states[..., 0], orbit.states[..., 1]) / c
    if not orbit.converged or np.any(ratio >= 0.979):
        raise ModelError("bearing_radial_clearance", f"{c * 1e6:.4g} um",
                         "the bushings cannot carry the load: the journal would touch "
                         "(eccentricity ratio above 0.98 over the mesh cycle); enlarge them or "
                         "lower the pressure")
    return orbit.states, ratio
