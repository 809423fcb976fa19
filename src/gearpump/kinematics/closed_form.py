r"""Closed-form kinematics of an external gear pair with ideal relief grooves.

Flow theorem (Ivantysyn & Ivantysynova, *Hydrostatic Pumps and Motors*, 2001, §4.2; Manring &
Kasaragadda, ASME J. Dyn. Sys., Meas., Control 125 (2003) 396-404): a rigid body turning
at :math:`\omega` about its centre sweeps, with the part of its boundary between radii :math:`\rho_a` and
:math:`\rho_b`, the area :math:`\tfrac12\omega(\rho_b^2 - \rho_a^2)` per unit time,
whatever the shape. The delivery chamber is closed by the tooth tips at the bore
(:math:`r_{a1}, r_{a2}`) and by the sealing contact point at radii :math:`\rho_1, \rho_2`:

.. math::
    Q = \frac{b}{2}\left[\omega_1 (r_{a1}^2 - \rho_1^2) + \omega_2 (r_{a2}^2 - \rho_2^2)\right]

With the contact at a signed distance :math:`u` from the pitch point along the line of action,
:math:`\rho_1^2 = r_{w1}^2 + 2 u r_{w1}\sin\alpha_{wt} + u^2` and
:math:`\rho_2^2 = r_{w2}^2 - 2 u r_{w2}\sin\alpha_{wt} + u^2`; since
:math:`\omega_1 r_{w1} = \omega_2 r_{w2}` the linear terms cancel:

.. math::
    Q(u) = \frac{b}{2}\left[\omega_1 (r_{a1}^2 - r_{w1}^2) + \omega_2 (r_{a2}^2 - r_{w2}^2)
           - (\omega_1 + \omega_2) u^2\right]

With ideal relief grooves the trapped volume is connected to the outlet while it shrinks and to
the inlet while it grows, so the sealing contact runs over :math:`[u_s, u_s + p_{bt})` per mesh
cycle, where the trapped volume is smallest at :math:`u_s`. Its rate
:math:`\propto u_{old}^2 - u_{new}^2` vanishes at :math:`u_{new} = -p_{bt}/2`, clipped to
the double-contact interval :math:`[u_A, u_B]`. Averaging :math:`u^2` over the cycle gives the
displacement per revolution of the driving gear (:math:`\tau = z_1/z_2`):

.. math::
    V_d = \pi b\left[(r_{a1}^2 - r_{w1}^2) + \tau(r_{a2}^2 - r_{w2}^2)
          - (1+\tau)\left(u_s^2 + u_s p_{bt} + \tfrac{p_{bt}^2}{3}\right)\right]

which for :math:`u_s = -p_{bt}/2` is :math:`(1+\tau)p_{bt}^2/12`. This replaces thesis Eqn 19,
whose printed form does not reproduce Table 1 (see docs/kinematics.md).
"""

from __future__ import annotations

import math

import numpy as np

from gearpump.geometry.gear_pair import GearPair


def trapped_switch_position(pair: GearPair) -> float:
    r"""Signed distance :math:`u_s` from the pitch point of the new contact at the smallest trapped volume.

    Ideal relief grooves switch there: :math:`u_s = -p_{bt}/2` clipped to the double-contact
    interval :math:`[u_A, u_B]` (module docstring; replaces thesis Eqn 19).

    Parameters
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).

    Returns
    -------
    float
        :math:`u_s` [m], positive towards the outlet end of the path of contact.
    """
    poc = pair.path_of_contact
    u_a = poc["s_A"] - poc["s_P"]
    u_b = poc["s_B"] - poc["s_P"]
    return float(np.clip(-pair.base_pitch / 2.0, u_a, u_b))


def sealing_contact_position(pair: GearPair, theta1):
    r"""Signed distance :math:`u(\theta_1)` of the sealing contact from the pitch point.

    The contact of tooth 0 is at :math:`u_0 = r_{b1}(\theta_1 + \psi_{w1})`; the sealing one is
    the contact in :math:`[u_s, u_s + p_{bt})`, i.e. :math:`u = u_s + (u_0 - u_s) \bmod p_{bt}`.

    Parameters
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).
    theta1 : float or array_like
        Driving-gear angles of the transverse section [rad] (tooth 0 centred at ``theta1``).

    Returns
    -------
    float or ndarray
        :math:`u` [m].
    """
    p = pair.base_pitch
    u_s = trapped_switch_position(pair)
    psi_w = float(pair.half_thickness_angle(0, pair.operating_pitch_radius[0]))
    u0 = pair.base_radius[0] * (np.asarray(theta1, dtype=float) + psi_w)  # one contact's u
    return u_s + np.mod(u0 - u_s, p)


def kinematic_flow_closed_form(pair: GearPair, theta1, speed: float = 1.0):
    r"""Instantaneous kinematic delivery flow of one transverse section of facewidth b.

    .. math::
        Q(u) = \frac{b}{2}\left[\omega_1 (r_{a1}^2 - r_{w1}^2) + \omega_2 (r_{a2}^2 - r_{w2}^2)
               - (\omega_1 + \omega_2) u^2\right]

    (flow theorem, Ivantysyn & Ivantysynova 2001 §4.2; Manring & Kasaragadda 2003).

    Parameters
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).
    theta1 : float or array_like
        Driving-gear angles [rad].
    speed : float
        Driving-gear speed :math:`\omega_1` [rad/s].

    Returns
    -------
    float or ndarray
        Delivery flow :math:`Q` [m^3/s].
    """
    w1 = speed
    w2 = speed * pair.teeth[0] / pair.teeth[1]
    ra1, ra2 = pair.tip_radius
    rw1, rw2 = pair.operating_pitch_radius
    u = sealing_contact_position(pair, theta1)
    return 0.5 * pair.facewidth * (w1 * (ra1 ** 2 - rw1 ** 2) + w2 * (ra2 ** 2 - rw2 ** 2)
                                   - (w1 + w2) * u * u)


def displacement_closed_form(pair: GearPair) -> float:
    r"""Displacement per revolution of the driving gear, ideal relief grooves.

    .. math::
        V_d = \pi b\left[(r_{a1}^2 - r_{w1}^2) + \tau(r_{a2}^2 - r_{w2}^2)
              - (1+\tau)\left(u_s^2 + u_s p_{bt} + \tfrac{p_{bt}^2}{3}\right)\right]

    the cycle mean of :func:`kinematic_flow_closed_form` (replaces thesis Eqn 19, whose
    printed form does not reproduce Table 1).

    Parameters
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).

    Returns
    -------
    float
        :math:`V_d` [m^3/rev].
    """
    tau = pair.teeth[0] / pair.teeth[1]
    ra1, ra2 = pair.tip_radius
    rw1, rw2 = pair.operating_pitch_radius
    p = pair.base_pitch
    u_s = trapped_switch_position(pair)
    mean_u2 = u_s * u_s + u_s * p + p * p / 3.0
    return math.pi * pair.facewidth * ((ra1 ** 2 - rw1 ** 2) + tau * (ra2 ** 2 - rw2 ** 2)
                                       - (1.0 + tau) * mean_u2)


def flow_irregularity_closed_form(pair: GearPair, axial_slices: int = 1,
                                  samples: int = 20000) -> float:
    r"""Flow irregularity :math:`(Q_{max} - Q_{min})/Q_{mean}` from the closed form.

    :func:`kinematic_flow_closed_form` on ``samples`` points per mesh cycle; helical pairs sum
    ``axial_slices`` transverse sections at their exact phases :math:`\zeta\tan\beta/r_1`.

    Parameters
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).
    axial_slices : int
        Transverse sections summed for a helical pair [-].
    samples : int
        Points per mesh cycle [-].

    Returns
    -------
    float
        Flow irregularity [-].
    """
    theta = np.arange(samples) * (pair.mesh_angular_pitch / samples)
    if pair.helix_angle == 0.0 or axial_slices <= 1:
        phases = np.zeros(1)
    else:
        zeta = (np.arange(axial_slices) + 0.5) / axial_slices * pair.facewidth
        phases = zeta * math.tan(pair.helix_angle) / pair.pitch_radius[0]
    q = np.mean([kinematic_flow_closed_form(pair, theta + ph) for ph in phases], axis=0)
    return float((q.max() - q.min()) / q.mean())
