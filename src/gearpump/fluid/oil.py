r"""Oil properties against pressure and temperature (pure SI functions) and parameter sets.

- Density and bulk modulus: Tait equation (Dymond & Malhotra, Int. J. Thermophys. 9 (1988)
  941) with the universal :math:`C = 0.0894`, and linear thermal expansion at ambient:

  .. math:: \frac{\rho_0(T)}{\rho(p, T)} = 1 - C\ln\frac{B(T) + p}{B(T) + p_0},\qquad
            \rho_0(T) = \frac{\rho_{15}}{1 + \alpha_T (T - T_{15})},\qquad
            B(T) = B_{15} e^{-\beta_B (T - T_{15})}

  so the isothermal tangent bulk modulus is
  :math:`K = -V\,\partial p/\partial V = (B + p)\,[1 - C\ln((B+p)/(B+p_0))]/C`.
- Kinematic viscosity against temperature: Walther / ASTM D341,
  :math:`\log_{10}\log_{10}(\nu_{cSt} + 0.7) = A - B\log_{10} T_K`, fitted through the
  40 and 100 degC grade values.
- Pressure: Barus :math:`\mu = \mu_0 e^{\alpha p}` or Roelands
  :math:`\mu = \mu_0 \exp\{(\ln\mu_0 + 9.67)[(1 + p/p_r)^Z - 1]\}` with
  :math:`p_r = 1.96\times10^8` Pa (Roelands 1966; Hamrock, *Fundamentals of Fluid Film
  Lubrication*, 2004, ch. 4).

Pressures are absolute [Pa], temperatures [K]. Below the vapour pressure the liquid
properties are evaluated at the vapour pressure (a floor), until a cavitation model is used.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

T15 = 288.15  # [K]
TAIT_C = 0.0894
ROELANDS_PR = 1.96e8  # [Pa]


@dataclass(frozen=True)
class OilParameters:
    r"""One oil: grade data and the coefficients of the property laws.

    Attributes
    ----------
    name : str
        Description of the oil.
    density_15c : float
        Density at 15 degC and 1 atm :math:`\rho_{15}` [kg/m^3].
    thermal_expansion : float
        Volumetric thermal expansion coefficient :math:`\alpha_T` [1/K].
    viscosity_40c, viscosity_100c : float
        Kinematic viscosities at 40 and 100 degC, 1 atm [m^2/s].
    tait_b_15c : float
        Tait parameter :math:`B_{15}` at 15 degC [Pa].
    tait_b_temperature : float
        Temperature coefficient :math:`\beta_B` of :math:`B` [1/K].
    pressure_viscosity : float
        Barus pressure-viscosity coefficient :math:`\alpha` [1/Pa].
    roelands_z : float
        Roelands pressure-viscosity index :math:`Z` [-].
    vapour_pressure : float
        Vapour pressure [Pa], absolute.
    source : str
        Where the numbers come from.
    """

    name: str
    density_15c: float            # [kg/m^3]
    thermal_expansion: float      # alpha_T [1/K]
    viscosity_40c: float          # kinematic [m^2/s]
    viscosity_100c: float         # kinematic [m^2/s]
    tait_b_15c: float             # B at 15 degC [Pa]
    tait_b_temperature: float     # beta_B [1/K]
    pressure_viscosity: float     # Barus alpha [1/Pa]
    roelands_z: float             # [-]
    vapour_pressure: float        # [Pa]
    source: str

    def walther_coefficients(self) -> tuple[float, float]:
        r"""Return the Walther (ASTM D341) coefficients through the 40 and 100 degC grade points.

        :math:`\log_{10}\log_{10}(\nu_{cSt} + 0.7) = A - B\log_{10} T_K` (ASTM D341).

        Returns
        -------
        tuple of float
            ``(A, B)`` [-], for :math:`\nu` in cSt and :math:`T` in K.
        """
        t1, t2 = 313.15, 373.15
        y1 = math.log10(math.log10(self.viscosity_40c * 1e6 + 0.7))
        y2 = math.log10(math.log10(self.viscosity_100c * 1e6 + 0.7))
        b = (y1 - y2) / (math.log10(t2) - math.log10(t1))
        return y1 + b * math.log10(t1), b


def _floor(pressure, oil):
    return np.maximum(np.asarray(pressure, dtype=float), oil.vapour_pressure)


def density(oil: OilParameters, pressure, temperature, reference_pressure=101325.0):
    r"""Tait density of the oil at a pressure and temperature.

    .. math:: \rho = \frac{\rho_0(T)}{1 - C\ln\frac{B(T) + p}{B(T) + p_0}},\qquad
              \rho_0(T) = \frac{\rho_{15}}{1 + \alpha_T (T - T_{15})},\qquad
              B(T) = B_{15} e^{-\beta_B (T - T_{15})}

    with :math:`C = 0.0894` (Dymond & Malhotra 1988); pressures below the vapour pressure are
    raised to it.

    Parameters
    ----------
    oil : OilParameters
        The oil's grade data and law coefficients.
    pressure : float or array_like
        Absolute pressure :math:`p` [Pa].
    temperature : float or array_like
        Temperature :math:`T` [K].
    reference_pressure : float
        Pressure :math:`p_0` of the reference density [Pa], absolute.

    Returns
    -------
    float or ndarray
        Density :math:`\rho` [kg/m^3].
    """
    p = _floor(pressure, oil)
    t = np.asarray(temperature, dtype=float)
    rho0 = oil.density_15c / (1.0 + oil.thermal_expansion * (t - T15))
    b = oil.tait_b_15c * np.exp(-oil.tait_b_temperature * (t - T15))
    return rho0 / (1.0 - TAIT_C * np.log((b + p) / (b + reference_pressure)))


def bulk_modulus(oil: OilParameters, pressure, temperature, reference_pressure=101325.0):
    r"""Isothermal tangent bulk modulus :math:`K = \rho\,\partial p/\partial\rho` of the Tait oil.

    .. math:: K = (B + p)\left[1 - C\ln\frac{B + p}{B + p_0}\right] / C

    the derivative of :func:`density` (Dymond & Malhotra 1988).

    Parameters
    ----------
    oil : OilParameters
        The oil's grade data and law coefficients.
    pressure : float or array_like
        Absolute pressure :math:`p` [Pa].
    temperature : float or array_like
        Temperature :math:`T` [K].
    reference_pressure : float
        Pressure :math:`p_0` of the reference density [Pa], absolute.

    Returns
    -------
    float or ndarray
        :math:`K` [Pa].
    """
    p = _floor(pressure, oil)
    t = np.asarray(temperature, dtype=float)
    b = oil.tait_b_15c * np.exp(-oil.tait_b_temperature * (t - T15))
    return (b + p) * (1.0 - TAIT_C * np.log((b + p) / (b + reference_pressure))) / TAIT_C


def kinematic_viscosity(oil: OilParameters, temperature):
    r"""Kinematic viscosity at atmospheric pressure by ASTM D341 (Walther).

    .. math:: \nu_{cSt} = 10^{10^{A - B\log_{10} T}} - 0.7

    with :math:`(A, B)` of :meth:`OilParameters.walther_coefficients`.

    Parameters
    ----------
    oil : OilParameters
        The oil's grade data and law coefficients.
    temperature : float or array_like
        Temperature :math:`T` [K].

    Returns
    -------
    float or ndarray
        :math:`\nu` [m^2/s].
    """
    a, b = oil.walther_coefficients()
    t = np.asarray(temperature, dtype=float)
    return (10.0 ** (10.0 ** (a - b * np.log10(t))) - 0.7) * 1e-6


def dynamic_viscosity(oil: OilParameters, pressure, temperature, model: str = "roelands"):
    r"""Dynamic viscosity: ASTM D341 at ambient pressure times the Barus or Roelands factor.

    .. math:: \mu = \mu_0 e^{\alpha p_g}\ \text{(Barus)},\qquad
              \mu = \mu_0 \exp\{(\ln\mu_0 + 9.67)[(1 + p_g/p_r)^Z - 1]\}\ \text{(Roelands)}

    with :math:`\mu_0 = \nu(T)\,\rho(1\,atm, T)`, the gauge pressure :math:`p_g \ge 0` and
    :math:`p_r = 1.96\times10^8` Pa (Roelands 1966; Hamrock 2004 ch. 4).

    Parameters
    ----------
    oil : OilParameters
        The oil's grade data and law coefficients.
    pressure : float or array_like
        Absolute pressure [Pa].
    temperature : float or array_like
        Temperature [K].
    model : {"roelands", "barus"}
        Pressure-viscosity law.

    Returns
    -------
    float or ndarray
        :math:`\mu` [Pa s].
    """
    p = _floor(pressure, oil)
    mu0 = kinematic_viscosity(oil, temperature) * density(oil, 101325.0, temperature)
    gauge = np.maximum(p - 101325.0, 0.0)
    if model == "barus":
        return mu0 * np.exp(oil.pressure_viscosity * gauge)
    if model == "roelands":
        return mu0 * np.exp((np.log(mu0) + 9.67) * ((1.0 + gauge / ROELANDS_PR) ** oil.roelands_z - 1.0))
    raise ValueError(f"unknown pressure-viscosity model {model!r}; use 'barus' or 'roelands'")


#: Parameter sets. Grade viscosities: ISO 3448 midpoints (VG 32: 32 cSt, VG 46: 46 cSt at
#: 40 degC) with 100 degC values of typical VI-100 mineral oils (5.4 and 6.8 cSt); ATF: a
#: Dexron-VI-type fluid (29.5 cSt at 40 degC, 6.0 cSt at 100 degC, product data sheets).
#: Tait B and its temperature coefficient: typical mineral-oil values giving K = 1.4-1.6 GPa
#: at 40 degC, 1 bar (1.7-1.9 GPa at 300 bar) (ISO 4391 scale; Gholizadeh et al., Int. J. Fluid Power 2011).
#: Pressure-viscosity: alpha = 2.0e-8 1/Pa (mineral oils at 40 degC, Hamrock 2004 table 4.3),
#: Roelands Z = 0.6.
OILS = {
    "VG32": OilParameters("ISO VG 32 mineral oil", 870.0, 6.5e-4, 32e-6, 5.4e-6,
                          1.55e8, 5.5e-3, 2.0e-8, 0.6, 300.0, "ISO 3448; Tait: Dymond & Malhotra 1988"),
    "VG46": OilParameters("ISO VG 46 mineral oil", 875.0, 6.5e-4, 46e-6, 6.8e-6,
                          1.60e8, 5.5e-3, 2.1e-8, 0.6, 300.0, "ISO 3448; Tait: Dymond & Malhotra 1988"),
    "ATF": OilParameters("automatic transmission fluid (Dexron VI type)", 845.0, 6.8e-4,
                         29.5e-6, 6.0e-6, 1.45e8, 5.5e-3, 1.6e-8, 0.6, 300.0,
                         "product data sheets; Tait: Dymond & Malhotra 1988"),
}
