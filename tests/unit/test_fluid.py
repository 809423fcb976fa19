"""Oil properties against grade points and consistency (the flow laws: test_flow_laws.py)."""

import math

import numpy as np
import pytest

from gearpump.fluid.oil import (
    OILS,
    ROELANDS_PR,
    bulk_modulus,
    density,
    dynamic_viscosity,
    kinematic_viscosity,
)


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
