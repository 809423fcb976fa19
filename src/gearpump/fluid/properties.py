r"""The oil of a pump file at its operating temperature, as the LP solver uses it.

``[oil] model = "constant"``: density, viscosity and bulk modulus are the given values at the
reference pressure (the inlet pressure); the density follows
:math:`\rho = \rho_r e^{(P - P_r)/K}` (constant bulk modulus) and the viscosity
:math:`\mu = \mu_r e^{\alpha (P - P_r)}` (Barus).

Named models (:data:`gearpump.fluid.oil.OILS`): Tait density and bulk modulus, ASTM D341
viscosity at the temperature, Barus pressure factor with the oil's :math:`\alpha` (in the
solver, whose gaps see at most a few hundred bar, Barus and Roelands differ by < 2 %).

Below the floor pressure :math:`P_f = \max(p_v, 500\,Pa)` vapour and released gas take up
volume: the mixture density falls linearly to zero as the pressure falls from :math:`P_f` to
0 (gearpump.fluid.density_kernel), so the pressure is positive while the void fraction
is below one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearpump.fluid.oil import OILS, T15, TAIT_C, bulk_modulus, density, dynamic_viscosity

#: lowest floor pressure [Pa] of the vapour / gas-release model
MIN_FLOOR_PRESSURE = 500.0


@dataclass(frozen=True)
class OilState:
    r"""Oil properties at the operating temperature and the reference pressure.

    Attributes
    ----------
    name : str
        Description of the oil.
    density : float
        Density at the reference pressure [kg/m^3].
    viscosity : float
        Dynamic viscosity at the reference pressure [Pa s].
    bulk_modulus : float
        Bulk modulus at the reference pressure [Pa].
    pressure_viscosity : float
        Barus coefficient :math:`\alpha` [1/Pa].
    reference_pressure : float
        Reference pressure (the inlet pressure) [Pa], absolute.
    floor_pressure : float
        Floor pressure :math:`P_f = \max(p_v, 500\,Pa)` of the vapour / gas-release model [Pa].
    law : ndarray, shape (7,)
        Density-law parameters for the solver (:mod:`gearpump.fluid.density_kernel`), SI.
    """

    name: str
    density: float              # at the reference pressure [kg/m^3]
    viscosity: float            # dynamic, at the reference pressure [Pa s]
    bulk_modulus: float         # at the reference pressure [Pa]
    pressure_viscosity: float   # Barus alpha [1/Pa]
    reference_pressure: float   # [Pa]
    floor_pressure: float       # [Pa]
    law: np.ndarray             # density-law parameters for the solver

    @property
    def kinematic_viscosity(self) -> float:
        r"""Kinematic viscosity :math:`\mu/\rho` at the reference pressure [m^2/s]."""
        return self.viscosity / self.density


def oil_state(oil, temperature: float, reference_pressure: float) -> OilState:
    """Resolve an ``[oil]`` section (:class:`gearpump.config.schema.OilInput`) at a temperature.

    The constant model keeps the given values; a named model evaluates :func:`density`,
    :func:`bulk_modulus` (Tait, Dymond & Malhotra 1988) and :func:`dynamic_viscosity`
    (ASTM D341, Barus) at the reference pressure (module docstring).

    Parameters
    ----------
    oil : OilInput
        The pump file's ``[oil]`` section (SI).
    temperature : float
        Oil temperature [K].
    reference_pressure : float
        Reference pressure (the inlet pressure) [Pa], absolute.

    Returns
    -------
    OilState
        Properties at the reference pressure and the solver's density-law parameters.
    """
    floor = max(oil.vapour_pressure, MIN_FLOOR_PRESSURE)
    k_cav = floor
    if oil.model == "constant":
        alpha = oil.pressure_viscosity or 0.0
        law = np.array([0.0, oil.density, reference_pressure, oil.bulk_modulus, 0.0, floor, k_cav])
        return OilState("constant properties", oil.density, oil.viscosity, oil.bulk_modulus,
                        alpha, reference_pressure, floor, law)
    params = OILS[oil.model]
    rho = float(density(params, reference_pressure, temperature))
    k = float(bulk_modulus(params, reference_pressure, temperature))
    mu = float(dynamic_viscosity(params, reference_pressure, temperature, model="barus"))
    alpha = params.pressure_viscosity if oil.pressure_viscosity is None else oil.pressure_viscosity
    rho0 = params.density_15c / (1.0 + params.thermal_expansion * (temperature - T15))
    b = params.tait_b_15c * math.exp(-params.tait_b_temperature * (temperature - T15))
    law = np.array([1.0, rho0, b, TAIT_C, 101325.0, floor, k_cav])
    return OilState(params.name, rho, mu, k, alpha, reference_pressure, floor, law)
