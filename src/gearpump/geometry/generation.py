r"""Generation of the tooth root by a rack cutter: the root land and the trochoidal fillet.

The basic rack (ISO 53 style) is described in its normal section: datum-line tooth thickness
:math:`\pi m_n/2`, flank angle :math:`\alpha_n`, addendum (cutter) :math:`h_{fP}^* m_n`, tip
radius :math:`\rho_{fP}^* m_n`. Its transverse section is obtained by stretching every length
along the pitch line by :math:`1/\cos\beta`; the tip circle becomes an ellipse. Each transverse
section of a helical gear is exactly the envelope of that planar section rolling on the
reference circle, so one routine serves spur and helical gears.

Envelope (Litvin & Fuentes, *Gear Geometry and Applied Theory*, §10.4): a rack point with unit
normal :math:`n` generates the gear when its normal passes through the pitch point
:math:`I = (0, r)`. With the rack translated by :math:`t` and the gear turned by
:math:`\varphi = -t/r` (rolling without slip),

.. math::
    (\xi + t)\, n_y - (y - r)\, n_\xi = 0 \;\Rightarrow\;
    t = (y - r)\frac{n_\xi}{n_y} - \xi, \qquad
    \mathbf{p}_{gear} = R(t/r)\,(\xi + t,\; y)

Frame: gear centre at the origin, rack rolling line :math:`y = r`, rack datum line
:math:`y = r + x m_n`; the cutter tooth at :math:`\xi = 0` cuts the tooth space centred on
the +y axis. Lengths [m], angles [rad].
"""

from __future__ import annotations

import numpy as np

from gearpump.errors import GeometryError


def rack_fillet_centre(normal_module, normal_pressure_angle, dedendum_coefficient,
                       root_fillet_coefficient):
    r"""Return the centre of the cutter tip rounding in the rack's normal section.

    The rounding of radius :math:`\rho = \rho^* m_n` is tangent to the tip line
    :math:`\eta = -h^* m_n` and to the flank :math:`\xi = \pi m_n/4 + \eta\tan\alpha_n`:

    .. math:: \eta_c = -h^* m_n + \rho, \qquad
              \xi_c = \frac{\pi m_n}{4} + \eta_c \tan\alpha_n - \frac{\rho}{\cos\alpha_n}

    Parameters
    ----------
    normal_module : float
        Normal module :math:`m_n` [m].
    normal_pressure_angle : float
        Normal pressure angle :math:`\alpha_n` [rad].

    dedendum_coefficient : float
        Basic-rack dedendum :math:`h^*` [-] (the cutter's addendum, of :math:`m_n`).
    root_fillet_coefficient : float
        Cutter tip radius :math:`\rho^*` [-] (of :math:`m_n`).

    Returns
    -------
    (xi_c, eta_c) : tuple of float
        [m]. ``xi_c < 0`` means the two roundings overlap: the fillet radius is too large.
    """
    rho = root_fillet_coefficient * normal_module
    eta_c = -dedendum_coefficient * normal_module + rho
    xi_c = (np.pi * normal_module / 4.0 + eta_c * np.tan(normal_pressure_angle)
            - rho / np.cos(normal_pressure_angle))
    return float(xi_c), float(eta_c)


def max_root_fillet_coefficient(normal_pressure_angle, dedendum_coefficient):
    r"""Return the largest :math:`\rho^*` for which the two tip roundings of the cutter do not overlap.

    Setting :math:`\xi_c = 0` in :func:`rack_fillet_centre`:

    .. math:: \rho^*_{max} = \frac{\pi/4 - h^*\tan\alpha_n}{1/\cos\alpha_n - \tan\alpha_n}

    Parameters
    ----------
    normal_pressure_angle : float
        Normal pressure angle :math:`\alpha_n` [rad].
    dedendum_coefficient : float
        Basic-rack dedendum :math:`h^*` [-].

    Returns
    -------
    float
        :math:`\rho^*_{max}` [-] (of :math:`m_n`).
    """
    t = np.tan(normal_pressure_angle)
    return float((np.pi / 4.0 - dedendum_coefficient * t) / (1.0 / np.cos(normal_pressure_angle) - t))


def rack_fillet_points(normal_module, normal_pressure_angle, helix_angle, dedendum_coefficient,
                       root_fillet_coefficient, normal_angle):
    r"""Return points of the cutter tip rounding in the transverse section, with their normals.

    A point of the rounding whose outward normal makes the angle :math:`\varphi` with the
    pitch line (normal section, :math:`\varphi \in [-\pi/2, -\alpha_n]` from the tip line to
    the straight flank) lies at

    .. math:: \xi = \frac{\xi_c + \rho\cos\varphi}{\cos\beta}, \qquad
              \eta = \eta_c + \rho\sin\varphi, \qquad
              \mathbf n = (\cos\varphi,\; \sin\varphi/\cos\beta)

    A sharp tip (:math:`\rho = 0`) is its corner point over the same range of normals.

    Parameters
    ----------
    normal_module : float
        Normal module :math:`m_n` [m].
    normal_pressure_angle : float
        Normal pressure angle :math:`\alpha_n` [rad].

    helix_angle : float
        Helix angle :math:`\beta` [rad].

    dedendum_coefficient : float
        Basic-rack dedendum :math:`h^*` [-] (the cutter's addendum, of :math:`m_n`).
    root_fillet_coefficient : float
        Cutter tip radius :math:`\rho^*` [-] (of :math:`m_n`).

    normal_angle : float or ndarray
        :math:`\varphi` [rad].

    Returns
    -------
    xi, eta : ndarray
        Positions [m] relative to the datum line.
    n_xi, n_eta : ndarray
        Unnormalised normals [-].
    """
    c = np.cos(helix_angle)
    rho = root_fillet_coefficient * normal_module
    xi_c, eta_c = rack_fillet_centre(normal_module, normal_pressure_angle, dedendum_coefficient,
                                     root_fillet_coefficient)
    xi_c = max(xi_c, 0.0)
    phi = np.atleast_1d(np.asarray(normal_angle, dtype=float))
    return ((xi_c + rho * np.cos(phi)) / c, eta_c + rho * np.sin(phi),
            np.cos(phi), np.sin(phi) / c)


def rack_half_outline(normal_module, normal_pressure_angle, helix_angle, dedendum_coefficient,
                      root_fillet_coefficient, n_fillet=40, n_tip=6, flank_height=None,
                      n_flank=0, fillet_end=None):
    r"""Return the right half of the cutter tooth in the transverse section, with outward normals.

    Points go from the tip centre along the tip land, round the tip (ellipse in the transverse
    section) up to the normal angle ``fillet_end`` (default :math:`-\alpha_n`, the tangent
    point with the straight flank; an undercut gear stops earlier, where its fillet cuts the
    involute, :mod:`gearpump.geometry.undercut`), and optionally up the straight flank (used
    only to verify the generated involute against the analytic one).

    Parameters
    ----------
    normal_module : float
        Normal module :math:`m_n` [m].
    normal_pressure_angle : float
        Normal pressure angle :math:`\alpha_n` [rad].

    helix_angle : float
        Helix angle :math:`\beta` [rad].

    dedendum_coefficient : float
        Basic-rack dedendum :math:`h^*` [-] (the cutter's addendum, of :math:`m_n`).
    root_fillet_coefficient : float
        Cutter tip radius :math:`\rho^*` [-] (of :math:`m_n`).

    n_fillet : int
        Points on the tip rounding.
    n_tip : int
        Points on the tip land (when there is one).
    flank_height : float or None
        Height [m] of straight flank above the tangent point; None: none.
    n_flank : int
        Points on the straight flank (0: none).
    fillet_end : float or None
        Normal angle [rad] where the rounding ends; None: :math:`-\alpha_n`.

    Returns
    -------
    xi, eta : ndarray
        Positions [m] relative to the datum line.
    n_xi, n_eta : ndarray
        Unnormalised normals [-].

    Raises
    ------
    GeometryError
        Field ``root_fillet_coefficient``: the cutter tip roundings overlap.
    """
    m = normal_module
    alpha = normal_pressure_angle
    c = np.cos(helix_angle)
    rho = root_fillet_coefficient * m
    xi_c, eta_c = rack_fillet_centre(m, alpha, dedendum_coefficient, root_fillet_coefficient)
    if xi_c < -1e-12 * m:
        raise GeometryError(
            "root_fillet_coefficient", root_fillet_coefficient,
            f"the cutter tip roundings overlap; must be <= "
            f"{max_root_fillet_coefficient(alpha, dedendum_coefficient):.4f} for this "
            f"pressure angle and dedendum")
    xi_c = max(xi_c, 0.0)
    parts_xi, parts_eta, parts_nx, parts_ny = [], [], [], []
    if xi_c > 0:
        s = np.linspace(0.0, xi_c, n_tip, endpoint=False)
        parts_xi.append(s / c)
        parts_eta.append(np.full_like(s, eta_c - rho))
        parts_nx.append(np.zeros_like(s))
        parts_ny.append(-np.ones_like(s))
    phi = np.linspace(-np.pi / 2.0, -alpha if fillet_end is None else fillet_end, n_fillet)
    for part, values in zip((parts_xi, parts_eta, parts_nx, parts_ny),
                            rack_fillet_points(m, alpha, helix_angle, dedendum_coefficient,
                                               root_fillet_coefficient, phi)):
        part.append(values)
    if n_flank > 0 and flank_height:
        xt = xi_c + rho * np.cos(alpha)
        et = eta_c - rho * np.sin(alpha)
        h = np.linspace(0.0, flank_height, n_flank)[1:]
        parts_xi.append((xt + h * np.tan(alpha)) / c)
        parts_eta.append(et + h)
        parts_nx.append(np.full_like(h, np.cos(alpha)))
        parts_ny.append(np.full_like(h, -np.sin(alpha) / c))
    return (np.concatenate(parts_xi), np.concatenate(parts_eta),
            np.concatenate(parts_nx), np.concatenate(parts_ny))


def generate_from_rack(reference_radius, generating_shift, normal_module, xi, eta, n_xi, n_eta):
    r"""Envelope of rack points: the gear-frame points they cut.

    Parameters
    ----------
    reference_radius : float
        Transverse reference radius :math:`r` [m] (the rolling circle).
    generating_shift : float
        Generating profile shift coefficient :math:`x_E` [-] (nominal shift minus the
        thinning for backlash).
    normal_module : float
        :math:`m_n` [m].
    xi, eta, n_xi, n_eta : ndarray
        Rack points [m] (transverse section, datum-line coordinates) and normals.

    Returns
    -------
    ndarray, shape (n, 2)
        Generated points [m] in the frame where the cut space is centred on the +y axis.
    """
    r = reference_radius
    y = r + generating_shift * normal_module + eta
    t = (y - r) * n_xi / n_eta - xi
    angle = t / r
    px = xi + t
    ca, sa = np.cos(angle), np.sin(angle)
    gx = ca * px - sa * y
    gy = sa * px + ca * y
    return np.column_stack([gx, gy])


def to_tooth_frame(points, teeth):
    r"""Turn points from the generation frame to the gear frame of :mod:`gearpump.geometry.outline`.

    The generation frame has the cut space centred on +y; the gear frame has tooth 0 centred
    on +x and that space at :math:`+\pi/z`.

    Parameters
    ----------
    points : array_like
        Points (n, 2) [m] in the generation frame.
    teeth : int
        Tooth number :math:`z`.

    Returns
    -------
    ndarray
        Points (n, 2) [m] in the gear frame.
    """
    rot = np.pi / teeth - np.pi / 2.0
    c, s = np.cos(rot), np.sin(rot)
    return np.asarray(points) @ np.array([[c, s], [-s, c]])
