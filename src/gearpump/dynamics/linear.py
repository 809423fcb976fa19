r"""Linear analyses of the 6-DOF model: modal analysis and the periodic linear response.

The linear model keeps the mesh in drive-side contact (:math:`F_m = k_m(\delta - b)` with
the half backlash :math:`b`), which is exact as long as contact is not lost.
"""

from __future__ import annotations

import numpy as np

from gearpump.dynamics.parameters import DynamicParameters


def modal_analysis(params: DynamicParameters, speed: float, load_angles, return_flags=False):
    r"""Undamped modes of the 6-DOF model linearised about drive-side contact (thesis §2.4.1).

    Eigenvalues of :math:`M^{-1}K` (thesis Eqns 4-6, bearings by Eqns 20-21). Mode shapes are
    scaled so that the largest of abs(x), abs(y), abs(r theta) is 1, rotations counted as arc
    lengths on the base circles; the mesh participation of a mode is its share of mesh strain
    energy :math:`k_m\delta^2 / \varphi^T K_s\varphi` (:math:`K_s` the symmetric part of K).

    Bearing cross-coupling makes K non-symmetric. When the eigenvalues of :math:`M^{-1}K`
    come in complex pairs (circulatory coupling: the undamped system would flutter; damping
    may still stabilise it), frequencies are taken from :math:`\sqrt{|\lambda|}` and the real
    parts of the vectors; a non-positive eigenvalue gives 0 Hz.

    Parameters
    ----------
    params : DynamicParameters
        SI parameters of the 6-DOF model.
    speed : float
        Driving-gear speed [rad/s] (the bearing damping scales with 1/speed).
    load_angles : tuple of float
        Static bearing-load angles :math:`\gamma_i` [rad]
        (:func:`gearpump.dynamics.excitation.static_load_angles`).
    return_flags : bool
        Also return ``{"complex": bool, "non_positive": bool}`` about the eigenvalues.

    Returns
    -------
    frequencies : ndarray, shape (6,)
        Natural frequencies [Hz], ascending.
    shapes : ndarray, shape (6, 6)
        Mode shapes as columns [m, m, rad, m, m, rad] (normalised, see above).
    mesh_participation : ndarray, shape (6,)
        Share of mesh strain energy per mode [-].
    flags : dict
        Only with ``return_flags``.
    """
    m, _, k = params.linear_matrices(speed, load_angles, in_contact=True)
    lam, vec = np.linalg.eig(np.linalg.solve(m, k))
    scale = np.max(np.abs(lam))
    flags = {"complex": bool(np.max(np.abs(lam.imag)) > 1e-8 * scale),
             "non_positive": bool(np.any(lam.real <= 1e-12 * scale))}
    mag = np.where(lam.real > 0, np.abs(lam), 0.0)
    order = np.argsort(mag)
    mag, vec = mag[order], vec[:, order].real
    freq = np.sqrt(mag) / (2 * np.pi)
    arc = np.array([1.0, 1.0, params.base_radii[0], 1.0, 1.0, params.base_radii[1]])
    for i in range(vec.shape[1]):
        j = np.argmax(np.abs(vec[:, i] * arc))
        if vec[j, i] != 0:
            vec[:, i] /= vec[j, i] * arc[j]
    ks = 0.5 * (k + k.T)
    w = params.mesh_vector
    part = []
    for i in range(6):
        energy = vec[:, i] @ ks @ vec[:, i]
        part.append(params.mesh_stiffness * (w @ vec[:, i]) ** 2 / energy if energy > 0 else 0.0)
    part = np.clip(np.array(part), 0.0, None)
    if return_flags:
        return freq, vec, part, flags
    return freq, vec, part


def linear_periodic_response(m, c, k, force_table, period, half_backlash, mesh_stiffness,
                             mesh_vector, n_harmonics=None):
    r"""Periodic response of the linear model by harmonic balance.

    Solves :math:`M\ddot q + C\dot q + K q = f(t) + k_m b\,w` (thesis Eqn 4 with the mesh
    force of Eqn 2 in drive-side contact) harmonic by harmonic on the Fourier series of the
    force table: :math:`(K - h^2\Omega^2 M + i h\Omega C) Q_h = F_h`.

    Parameters
    ----------
    m, c, k : ndarray, shape (6, 6)
        Mass [kg, kg m^2], damping [N s/m ...] and stiffness [N/m ...] matrices, mesh included.
    force_table : ndarray, shape (n_table, 6)
        Generalized force over one period [N, N m] (:func:`gearpump.dynamics.excitation.force_table`).
    period : float
        Mesh period [s].
    half_backlash : float
        Half backlash :math:`b` along the line of action [m].
    mesh_stiffness : float
        :math:`k_m` [N/m].
    mesh_vector : ndarray, shape (6,)
        :math:`\mathbf w` of :math:`\delta = \mathbf w^T q` [-, -, m, -, -, m].
    n_harmonics : int, optional
        Harmonics kept; all that the table resolves by default.

    Returns
    -------
    q_mean : ndarray, shape (6,)
        Static part [m, rad].
    coefficients : ndarray, shape (H, 6)
        Complex amplitudes :math:`Q_h` of :math:`e^{i h\Omega t}` [m, rad]
        (:math:`q = \bar q + 2\,\mathrm{Re}\sum_h Q_h e^{ih\Omega t}`).
    """
    n_tab = force_table.shape[0]
    spec = np.fft.rfft(force_table, axis=0) / n_tab
    if n_harmonics is None:
        n_harmonics = n_tab // 2 - 1
    omega = 2 * np.pi / period
    q_mean = np.linalg.solve(k, spec[0].real + mesh_stiffness * half_backlash * mesh_vector)
    coeff = np.zeros((n_harmonics, 6), dtype=complex)
    for h in range(1, n_harmonics + 1):
        wh = h * omega
        coeff[h - 1] = np.linalg.solve(k - wh * wh * m + 1j * wh * c, spec[h])
    return q_mean, coeff


def evaluate_periodic(q_mean, coeff, period, times):
    r"""Evaluate a harmonic-balance solution and its rate at given times.

    :math:`q = \bar q + 2\,\mathrm{Re}\sum_h Q_h e^{ih\Omega t}`, :math:`\Omega = 2\pi/T`.

    Parameters
    ----------
    q_mean : ndarray, shape (6,)
        Static part [m, rad].
    coeff : ndarray, shape (H, 6)
        Complex amplitudes [m, rad] (:func:`linear_periodic_response`).
    period : float
        Period :math:`T` [s].
    times : array_like, shape (n,)
        Times [s].

    Returns
    -------
    q : ndarray, shape (n, 6)
        Displacements [m, rad].
    v : ndarray, shape (n, 6)
        Velocities [m/s, rad/s].
    """
    omega = 2 * np.pi / period
    h = np.arange(1, coeff.shape[0] + 1)
    e = np.exp(1j * omega * np.outer(times, h))
    q = q_mean + 2 * np.real(e @ coeff)
    v = 2 * np.real((e * (1j * omega * h)) @ coeff)
    return q, v
