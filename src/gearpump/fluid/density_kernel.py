r"""The oil's density law as a compiled kernel, for the LP network integrator's inner loop.

The law is packed in an array ``[kind, a, b, c, d, p_floor, k_cav]``
(:func:`gearpump.fluid.properties.oil_state` builds it):

- kind 0, constant bulk modulus: :math:`\rho = \rho_r e^{(P-P_r)/K}` with
  ``a, b, c = rho_r [kg/m^3], P_r [Pa], K [Pa]``;
- kind 1, Tait: :math:`\rho = \rho_0/(1 - C\ln((B+P)/(B+P_0)))` with
  ``a, b, c, d = rho_0 [kg/m^3], B [Pa], C [-], P_0 [Pa]``.

Below the floor pressure :math:`P_f` (``p_floor`` [Pa]) the mixture density falls linearly,
:math:`\rho(P_f)[1 + (P-P_f)/K_c]` with :math:`K_c` (``k_cav`` [Pa]) :math:`= P_f`: vapour and
released gas take the volume while the pressure drops from :math:`P_f` to 0 as the void
fraction :math:`1-\rho/\rho(P_f)` goes from 0 to 1.

The same laws as :mod:`gearpump.fluid.oil` (which evaluates them on numpy arrays), here as one
scalar numba function so that the integrator can call it per node and per Newton iteration.
"""

from __future__ import annotations

import math

from numba import njit

__all__ = ["density"]


@njit(cache=True)
def density(p, law):
    r"""Return the oil density and its slope at one pressure (compiled, scalar).

    Kind 0 (constant bulk modulus :math:`K`), the law behind the thesis' continuity
    equation (Eqn 26, :math:`dP = (B/V)\,dV` with :math:`B = \rho\,dP/d\rho`):

    .. math::
        \rho = \rho_r e^{(P-P_r)/K}, \qquad \frac{d\rho}{dP} = \frac{\rho}{K}.

    Kind 1, the Tait equation (Dymond & Malhotra, *Int. J. Thermophys.* 9 (1988) 941):

    .. math::
        \rho = \frac{\rho_0}{1 - C\ln\frac{B+P}{B+P_0}}, \qquad
        \frac{d\rho}{dP} = \frac{\rho_0\,C}{(B+P)\,(1 - C\ln\frac{B+P}{B+P_0})^2}.

    Below the floor :math:`P_f` the mixture law of the module docstring,
    :math:`\rho(P_f)[1 + (P-P_f)/K_c]`, slope :math:`\rho(P_f)/K_c`.

    Parameters
    ----------
    p : float
        Absolute pressure [Pa].
    law : ndarray
        The packed law (7,) ``[kind, a, b, c, d, p_floor, k_cav]`` of the module docstring
        (kind [-]; a [kg/m^3]; b, c, d in [Pa] or [-] as the kind says; p_floor [Pa];
        k_cav [Pa]).

    Returns
    -------
    rho : float
        Density [kg/m^3].
    drho_dp : float
        Its derivative with respect to the pressure [kg/m^3/Pa] (below the floor, the slope
        of the mixture law).
    """
    kind = int(law[0])
    p_floor = law[5]
    k_cav = law[6]
    q = p if p > p_floor else p_floor
    if kind == 0:
        rho_r, p_r, k = law[1], law[2], law[3]
        rho = rho_r * math.exp((q - p_r) / k)
        drho = rho / k
    else:
        rho0, b, c, p0 = law[1], law[2], law[3], law[4]
        den = 1.0 - c * math.log((b + q) / (b + p0))
        rho = rho0 / den
        drho = rho0 / (den * den) * c / (b + q)
    if p < p_floor:
        return rho * (1.0 + (p - p_floor) / k_cav), rho / k_cav
    return rho, drho
