"""Shaft torque and hydro-mechanical efficiency of an LP operating point (issue 11 item 5).

The torque needed at the driving shaft is the sum of every torque that resists the rotation
of the two gears, the driven gear's share brought to the shaft through the mesh:

.. math:: T_{shaft} = T_1 + \\frac{\\omega_2}{\\omega_1}\\,T_2\\,(1 + \\mu_m H_v),
          \\qquad T_g = T_{p,g} + T_{tip,g} + T_{face,g} + T_{brg,g} + T_{d,g}

with the pressure torque :math:`T_p` of the CM loads (thesis §3.4, :mod:`gearpump.loads.pressure_methods`),
the viscous torques of the tip lands and of the gear faces (Couette plus the Poiseuille share
of the Couette-Poiseuille films of thesis Eqn 30), the friction of the two journal bearings
of each gear, the optional Chapter 2 empirical drag (thesis Eqn 15) and an optional mesh
friction coefficient :math:`\\mu_m` with Ohlendorf's gear-loss factor :math:`H_v` (ISO/TR
14179-2). ISO 4409 defines :math:`\\eta_{hm} = V_i\\,\\Delta p / (2\\pi\\,T_{shaft})` and the
overall efficiency :math:`\\eta_t = \\eta_v\\,\\eta_{hm}`.

Every function below the evaluation :func:`torque_budget` is a closed form of SI floats or
arrays; docs/torque.md derives them and lists their tests.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

#: bearing eccentricity ratio above which the film is taken at this limit (the Reynolds
#: solver's range; beyond it the bushing runs in mixed lubrication) [-]
MAX_BEARING_ECCENTRICITY = 0.985

BUDGET_KEYS = ("pressure", "tip_shear", "face_shear", "bearings", "mesh_friction", "drag")


# ----------------------------------------------------------------------------- closed forms

def couette_poiseuille_wall_force(viscosity, wall_speed, clearance, length, width, pressure_rise):
    """Shear force [N] of a plane Couette-Poiseuille film on its moving wall, resisting the
    motion: (Couette part, Poiseuille share).

    .. math:: F = \\underbrace{\\frac{\\mu U L w}{h}}_{Couette}
              + \\underbrace{\\frac{h\\,\\Delta p\\,w}{2}}_{Poiseuille}

    (the wall shear of :math:`u(y) = U(1 - y/h) + \\frac{1}{2\\mu}\\frac{dp}{dx}(y^2 - hy)`,
    the film of thesis Eqn 30), ``pressure_rise`` [Pa] = the pressure ahead of the wall minus
    the pressure behind it over the length ``length`` [m]; ``viscosity`` [Pa s], ``wall_speed``
    [m/s], ``clearance`` h [m], ``width`` w [m]. The Poiseuille share's power
    :math:`U h \\Delta p w / 2` is the work of the wall on the drag flow :math:`U h w/2`.
    """
    couette = viscosity * wall_speed * length * width / clearance
    return couette, 0.5 * clearance * pressure_rise * width


def polygon_polar_moment(points) -> float:
    """:math:`\\int r^2\\,dA` [m^4] about the origin over a simple polygon (vertices (n, 2)
    [m], either sense, open ring), by Green's theorem:
    :math:`\\frac{1}{12}\\sum (x_i y_{i+1} - x_{i+1} y_i)(x_i^2 + x_i x_{i+1} + x_{i+1}^2
    + y_i^2 + y_i y_{i+1} + y_{i+1}^2)`."""
    p = np.asarray(points, dtype=float)
    x, y = p[:, 0], p[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    return abs(float(np.sum(cross * (x * x + x * xn + xn * xn + y * y + y * yn + yn * yn)) / 12.0))


def face_couette_torque(viscosity, speed, clearance, polar_moment):
    """Couette torque [N m] of one gear face turning at ``speed`` [rad/s] against a plate at
    the gap ``clearance`` [m]: :math:`T = \\int \\mu\\,\\omega r^2/h\\,dA = \\mu\\omega J/h`,
    with ``polar_moment`` :math:`J = \\int r^2 dA` [m^4] over the wetted solid face."""
    return viscosity * speed * polar_moment / clearance


def journal_friction_torque(viscosity, speed, radius, length, clearance, eccentricity_ratio,
                            tangential_force):
    """Friction torque [N m] of a plain journal bearing on its journal (Hamrock, *Fundamentals
    of Fluid Film Lubrication*, 2004, §10.4; Raimondi & Boyd 1958):

    .. math:: T = \\frac{2\\pi\\mu\\omega R^3 L}{C\\sqrt{1-\\varepsilon^2}}
              + \\frac{\\varepsilon C}{2} F_t

    the Couette shear of the full film :math:`h = C(1 + \\varepsilon\\cos\\theta)` plus the
    Poiseuille share, :math:`\\frac12\\int h\\,\\partial p/\\partial\\theta\\,d\\theta\\,L =
    \\frac{e}{2}F_t` by parts (``tangential_force`` :math:`F_t = W\\sin\\varphi` [N]). At
    :math:`\\varepsilon \\to 0`: Petroff's law."""
    couette = (2 * math.pi * viscosity * speed * radius ** 3 * length
               / (clearance * math.sqrt(1.0 - eccentricity_ratio ** 2)))
    return couette + 0.5 * eccentricity_ratio * clearance * abs(tangential_force)


def bearing_operating_point(diameter, length, clearance, viscosity, speed, load):
    """(eccentricity ratio, tangential film force [N], at the film limit) of a plain bearing
    carrying ``load`` [N] at ``speed`` [rad/s]: the finite-difference Reynolds film of
    :mod:`gearpump.bearings.reynolds` solved for :math:`|F| = W`. A load beyond the film at
    :data:`MAX_BEARING_ECCENTRICITY` is taken at that eccentricity (flagged)."""
    from scipy.optimize import brentq

    from gearpump.bearings.reynolds import film_force

    radius = 0.5 * diameter
    scale = viscosity * speed * radius ** 3 * length / clearance ** 2
    ld = length / diameter
    target = max(load, 0.0) / scale

    def excess(eps):
        fr, ft = film_force(eps, ld)
        return math.hypot(fr, ft) - target

    lo, hi = 1e-4, MAX_BEARING_ECCENTRICITY
    at_limit = excess(hi) < 0
    if at_limit:
        eps = hi
    elif excess(lo) > 0:
        eps = lo
    else:
        eps = brentq(excess, lo, hi, xtol=1e-8)
    fr, ft = film_force(eps, ld)
    if not at_limit and target > 0:
        ft *= target / math.hypot(fr, ft)
    elif at_limit:
        ft = ft / math.hypot(fr, ft) * target         # the load's own tangential share
    return float(eps), float(ft * scale), bool(at_limit)


def mesh_loss_factor(teeth, recess_ratio, approach_ratio):
    """Ohlendorf's gear-loss factor :math:`H_v` [-] (ISO/TR 14179-2, Eqn 5): the mesh power
    loss is :math:`\\mu_m H_v P`, with

    .. math:: H_v = \\frac{\\pi (u + 1)}{z_1 u}\\,(1 - \\varepsilon_\\alpha + \\varepsilon_1^2
              + \\varepsilon_2^2), \\qquad u = z_2/z_1,\\ \\varepsilon_\\alpha = \\varepsilon_1
              + \\varepsilon_2

    (the sliding speed, proportional to the distance from the pitch point, averaged over the
    path of contact with the load shared between the pairs in contact)."""
    z1, z2 = teeth
    u = z2 / z1
    eps_a = recess_ratio + approach_ratio
    return math.pi * (u + 1) / (z1 * u) * (1 - eps_a + recess_ratio ** 2 + approach_ratio ** 2)


def shaft_torque(drive_torque, driven_torque, teeth, mesh_loss=0.0):
    """Torque [N m] at the driving shaft: the driving gear's resisting torque plus the driven
    gear's, brought through the mesh by the power balance
    :math:`T\\omega_1 = T_1\\omega_1 + T_2\\omega_2 (1 + \\mu_m H_v)`,
    :math:`\\omega_2/\\omega_1 = z_1/z_2` (``mesh_loss`` = :math:`\\mu_m H_v`)."""
    z1, z2 = teeth
    return drive_torque + driven_torque * (z1 / z2) * (1.0 + mesh_loss)


def drag_torque(a1, a2, a3, driving_speed, gear_speed, base_radius):
    """Chapter 2 empirical drag torque [N m] of one gear (thesis Eqns 15-16):
    :math:`T_d = c\\,r_b^2\\,\\omega_g`, :math:`c = a_1 \\omega_1^{-a_2} + a_3` [N s/m], the
    coefficient at the driving-gear speed ``driving_speed`` [rad/s] (the fit's convention),
    applied at the gear's own speed ``gear_speed`` [rad/s]; ``base_radius`` [m]."""
    from gearpump.loads.drag import drag_law

    c = float(drag_law(driving_speed, a1, a2, a3))
    return c * base_radius ** 2 * gear_speed


def hydromechanical_efficiency(displacement, pressure_difference, torque):
    """ISO 4409: :math:`\\eta_{hm} = V_i\\,\\Delta p / (2\\pi T)` [-] for the displacement
    ``displacement`` [m^3/rev], ``pressure_difference`` [Pa] and shaft torque [N m]."""
    return displacement * pressure_difference / (2 * math.pi * torque)


# ----------------------------------------------------------------------------- evaluation

@dataclass(frozen=True)
class TorqueInputs:
    """What the viscous and friction torques need besides the LP solution (SI)."""

    viscosity: float                              # [Pa s]
    radial_clearance: tuple[float, float]         # [m]
    lateral_clearance: float                      # [m], one face
    face_inner_radius: tuple[float, float]        # [m], where the wetted face ends inside
    bearing: tuple[float, float, float] | None = None   # (D, L, C) of each bushing [m]
    mesh_friction_coefficient: float = 0.0        # [-]
    drag: tuple[float, float, float] | None = None  # (a1 [N s/m], a2, a3 [N s/m])


def face_polar_moment(pair, gear: int, inner_radius: float) -> float:
    """:math:`J` [m^4] of one face of ``gear``: its outline (tooth spaces left open) less the
    disc inside ``inner_radius`` [m] (the shaft bore, or the root circle)."""
    from gearpump.geometry.outline import gear_outline

    return (polygon_polar_moment(gear_outline(pair, gear))
            - math.pi * inner_radius ** 4 / 2)


def torque_budget(sol, pair, inputs: TorqueInputs, loads: dict | None = None) -> dict:
    """Shaft torque and its budget [N m] (referred to the driving shaft) of an LP solution.

    ``loads``: :func:`gearpump.loads.pressure_methods.gear_loads` of ``sol`` (CM), computed when not given.
    Returns ``shaft_torque`` [N m], ``budget`` (:data:`BUDGET_KEYS` [N m], summing to it),
    ``per_gear`` (each key: (gear 1, gear 2) resisting torques at their own shafts [N m]),
    ``mesh_loss_factor`` [-], ``bearing_eccentricity`` (2,) [-] and ``bearing_at_limit``.
    """
    from gearpump.loads.pressure_methods import gear_loads
    from gearpump.lp.network import LINEAR_KINDS

    if loads is None:
        loads = gear_loads(sol, pair, "CM")
    net, tables = sol.network, sol.tables
    n = tables.n_steps
    z1, z2 = pair.teeth
    omega = (sol.speed, sol.speed * z1 / z2)
    mu = inputs.viscosity
    ra = pair.tip_radius
    b = pair.facewidth
    per = {k: [0.0, 0.0] for k in BUDGET_KEYS}
    # pressure (CM): gear 1 turns counter-clockwise, gear 2 clockwise
    torque = loads["torque"]
    per["pressure"] = [-float(torque[:, 0].mean()), float(torque[:, 1].mean())]
    # Poiseuille shares of the tip and lateral films: the wall's work on the network's own
    # drag flows, q0 (p_a - p_b) / omega_g (= r_a h b_l dp / 2 per sealed tip land,
    # h dp (r_a^2 - r_f^2) / 4 per face across a tooth)
    p_all = np.concatenate([sol.pressures, np.tile([sol.inlet_pressure, sol.inlet_pressure
                                                    if net.line_node >= 0 else sol.outlet_pressure],
                                                   (n, 1))], axis=1)
    rows = np.arange(n)[:, None]
    la, lb = net.linear_a[:n], net.linear_b[:n]
    valid = la >= 0
    dp = np.where(valid, p_all[rows, np.where(valid, la, 0)] - p_all[rows, np.where(valid, lb, 0)],
                  0.0)
    work = np.where(valid, net.linear_q0[:n], 0.0) * dp                # (n, L) [W]
    gear_of_b = (np.max(lb, axis=0) % net.cvs_per_slice) >= z1          # per column
    kinds = net.linear_kind[0]
    for name, code in (("tip_shear", LINEAR_KINDS.index("tip")),
                       ("face_shear", LINEAR_KINDS.index("lateral"))):
        for g in (0, 1):
            cols = (kinds == code) & (gear_of_b == bool(g))
            per[name][g] += float(work[:, cols].sum(axis=1).mean()) / omega[g]
    # Couette shear of the tip lands under the bore (their sealed length) and of both faces
    sealed = tables.tip_sealed[:n]
    for g, cols in ((0, slice(0, z1)), (1, slice(z1, z1 + z2))):
        land_under_bore = float(sealed[:, cols].sum(axis=1).mean())      # [m]
        force, _ = couette_poiseuille_wall_force(mu, omega[g] * ra[g], inputs.radial_clearance[g],
                                                 land_under_bore, b, 0.0)
        per["tip_shear"][g] += force * ra[g]
        j_face = face_polar_moment(pair, g, inputs.face_inner_radius[g])
        per["face_shear"][g] += 2 * face_couette_torque(mu, omega[g], inputs.lateral_clearance,
                                                        j_face)
    # journal bearings: two bushings per gear share the mean load (pressure + mesh)
    ecc, at_limit = [0.0, 0.0], False
    if inputs.bearing is not None:
        d, length, c = inputs.bearing
        mean_force = loads["force"].mean(axis=0) + loads["mesh_force"].mean(axis=0)   # (2, 2)
        for g in (0, 1):
            load = 0.5 * float(np.hypot(*mean_force[g]))
            eps, ft, limit = bearing_operating_point(d, length, c, mu, omega[g], load)
            ecc[g] = eps
            at_limit = at_limit or limit
            per["bearings"][g] = 2 * journal_friction_torque(mu, omega[g], 0.5 * d, length, c, eps, ft)
    if inputs.drag is not None:
        for g in (0, 1):
            per["drag"][g] = drag_torque(*inputs.drag, omega[0], omega[g], pair.base_radius[g])
    poc = pair.path_of_contact
    h_v = mesh_loss_factor(pair.teeth, (poc["s_D"] - poc["s_P"]) / pair.base_pitch,
                           (poc["s_P"] - poc["s_A"]) / pair.base_pitch)
    loss = inputs.mesh_friction_coefficient * h_v
    ratio = z1 / z2
    budget = {k: per[k][0] + per[k][1] * ratio for k in BUDGET_KEYS}
    driven_total = sum(per[k][1] for k in BUDGET_KEYS)
    budget["mesh_friction"] = driven_total * ratio * loss
    total = shaft_torque(sum(per[k][0] for k in BUDGET_KEYS), driven_total, pair.teeth, loss)
    return {"shaft_torque": float(total), "budget": {k: float(v) for k, v in budget.items()},
            "per_gear": {k: tuple(float(v) for v in per[k]) for k in BUDGET_KEYS},
            "mesh_loss_factor": float(h_v), "bearing_eccentricity": tuple(ecc),
            "bearing_at_limit": bool(at_limit)}
