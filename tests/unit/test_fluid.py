"""Oil properties and flow laws against analytic limits and finite differences."""

import math

import numpy as np
import pytest

from gearpump.fluid.flow_laws import (
    couette_poiseuille,
    couette_poiseuille_derivative,
    orifice,
    orifice_derivative,
    transition_pressure,
)
from gearpump.fluid.oil import (
    OILS,
    ROELANDS_PR,
    bulk_modulus,
    density,
    dynamic_viscosity,
    kinematic_viscosity,
)


def test_orifice_tends_to_eqn31_and_is_laminar_near_zero():
    area, cd, rho = 2e-6, 0.7, 860.0
    pt = float(transition_pressure(area, cd, rho, 30e-6))
    for dp in (30 * pt, 300 * pt, 3e6):
        q31 = cd * area * math.sqrt(2 * dp / rho)
        assert orifice(dp, area, cd, rho, pt) == pytest.approx(q31, rel=0.26 * (pt / dp) ** 2 + 1e-15)
    dps = np.linspace(-3 * pt, 3 * pt, 101)
    q = orifice(dps, area, cd, rho, pt)
    np.testing.assert_allclose(q, -q[::-1], rtol=0, atol=1e-20)  # odd in the pressure drop
    slope0 = cd * area * math.sqrt(2 / rho) / math.sqrt(pt)
    assert orifice_derivative(0.0, area, cd, rho, pt) == pytest.approx(slope0, rel=1e-12)


def test_orifice_derivative_against_finite_differences():
    area, cd, rho, pt = 1e-6, 0.65, 870.0, 2.5e3
    for dp in (-2e5, -pt, 0.0, 0.3 * pt, 4e4):
        h = 1e-4 * max(abs(dp), pt)
        fd = (orifice(dp + h, area, cd, rho, pt) - orifice(dp - h, area, cd, rho, pt)) / (2 * h)
        assert orifice_derivative(dp, area, cd, rho, pt) == pytest.approx(fd, rel=1e-7)


def test_transition_pressure_meets_the_transition_reynolds_number():
    area, cd, rho, nu = 3e-6, 0.7, 850.0, 20e-6
    pt = transition_pressure(area, cd, rho, nu, transition_reynolds=10.0)
    d_h = math.sqrt(4 * area / math.pi)
    v = cd * math.sqrt(2 * pt / rho)  # turbulent-law mean velocity at the transition
    assert v * d_h / nu == pytest.approx(10.0, rel=1e-12)


def test_couette_poiseuille_limits():
    w, h, length, mu = 0.02, 20e-6, 3e-3, 0.03
    q = couette_poiseuille(5e5, w, h, length, mu)
    assert q == pytest.approx(w * h ** 3 * 5e5 / (12 * mu * length), rel=1e-14)
    assert couette_poiseuille(0.0, w, h, length, mu, wall_speed=10.0) == pytest.approx(0.5 * w * h * 10.0)
    assert couette_poiseuille_derivative(w, h, length, mu) == pytest.approx(q / 5e5, rel=1e-14)


@pytest.mark.parametrize("name", sorted(OILS))
def test_grade_points_and_temperature_trend(name):
    oil = OILS[name]
    assert kinematic_viscosity(oil, 313.15) == pytest.approx(oil.viscosity_40c, rel=1e-10)
    assert kinematic_viscosity(oil, 373.15) == pytest.approx(oil.viscosity_100c, rel=1e-10)
    t = np.linspace(273.15, 423.15, 50)
    assert np.all(np.diff(kinematic_viscosity(oil, t)) < 0)
    assert np.all(np.diff(density(oil, 1e5, t)) < 0)


@pytest.mark.parametrize("name", sorted(OILS))
def test_bulk_modulus_is_consistent_with_the_density(name):
    oil = OILS[name]
    for p in (2e5, 50e5, 300e5):
        h = 1e3
        drho = (density(oil, p + h, 323.15) - density(oil, p - h, 323.15)) / (2 * h)
        assert bulk_modulus(oil, p, 323.15) == pytest.approx(density(oil, p, 323.15) / drho, rel=1e-6)
    k40 = bulk_modulus(oil, 1e5, 313.15)
    assert 1.3e9 < k40 < 1.9e9  # mineral oils and ATF at 40 degC, 1 bar


@pytest.mark.parametrize("name", sorted(OILS))
def test_pressure_viscosity_laws(name):
    oil = OILS[name]
    mu0 = dynamic_viscosity(oil, 101325.0, 313.15)
    # the Roelands law starts with the pressure-viscosity coefficient (ln mu0 + 9.67) Z / p_r
    dp = 1e5
    slope = math.log(dynamic_viscosity(oil, 101325.0 + dp, 313.15) / mu0) / dp
    assert slope == pytest.approx((math.log(mu0) + 9.67) * oil.roelands_z / ROELANDS_PR, rel=1e-3)
    assert dynamic_viscosity(oil, 101325.0 + 1e7, 313.15, "barus") == pytest.approx(
        mu0 * math.exp(oil.pressure_viscosity * 1e7), rel=1e-12)
    # both laws agree to 20 % up to 300 bar for these oils
    assert dynamic_viscosity(oil, 300e5, 313.15) == pytest.approx(
        dynamic_viscosity(oil, 300e5, 313.15, "barus"), rel=0.2)
    with pytest.raises(ValueError):
        dynamic_viscosity(oil, 1e5, 313.15, "other")


def test_vapour_pressure_floor():
    oil = OILS["VG32"]
    assert density(oil, -5e5, 320.0) == density(oil, oil.vapour_pressure, 320.0)
    assert bulk_modulus(oil, 0.0, 320.0) == bulk_modulus(oil, oil.vapour_pressure, 320.0)


@pytest.mark.parametrize("name", sorted(OILS))
def test_the_compiled_density_kernel_is_the_tait_law_of_fluid_oil(name):
    """Two implementations of one law: the solver's compiled kernel, fed the law array that
    oil_state packs, against the numpy Tait density and bulk modulus of fluid.oil."""
    from gearpump.config.schema import OilInput
    from gearpump.fluid.density_kernel import density as kernel
    from gearpump.fluid.properties import oil_state

    t = 273.15 + 50.0
    state = oil_state(OilInput(model=name), t, 101325.0)
    for p in (101325.0, 50e5, 300e5):
        rho, drho = kernel(p, state.law)
        assert rho == pytest.approx(float(density(OILS[name], p, t)), rel=1e-12)
        # K = rho dp/drho, so drho/dp = rho / K
        assert drho == pytest.approx(rho / float(bulk_modulus(OILS[name], p, t)), rel=1e-10)
    # below the floor: the mixture density falls linearly to zero at P = 0
    floor = state.floor_pressure
    assert kernel(0.5 * floor, state.law)[0] == pytest.approx(
        0.5 * kernel(floor, state.law)[0], rel=1e-12)
