# %% [markdown]
# # An LP operating point with loads and micromotion
#
# The lumped-parameter model of [the LP page](../lp-model.md) follows every tooth space round
# the casing and solves the pressures over the mesh cycle. From one solution we get the
# volumetric efficiency and the ripple, then the pressure loads on both gears
# ([loads](../loads.md)), and finally the gear-centre motion on the bushings coupled back
# into the leakage ([micromotion](../micromotion.md)). The thesis Table 6 pump at
# 28 bar and 3020 rpm, with a coarse 1 degree step.

# %%
import math
from importlib import resources

import numpy as np

import gearpump as gp

example = resources.files("gearpump") / "data" / "examples" / "ch3_table6.toml"
pump = gp.load_pump(str(example), overrides=["kinematics.angular_step=1 deg"])

# %% [markdown]
# ## The operating point
#
# The first run builds the geometry tables (cached in `$GEARPUMP_CACHE`) and compiles the
# kernels. `summary()` is what `gearpump lp ... --json` prints.

# %%
lp = gp.run_lp(pump)
point = lp.summary()
eta_v = point["volumetric_efficiency"]
speed = pump.operating.speed                                    # [rad/s]
theoretical_flow = point["displacement_m3_per_rev"] * speed / (2 * math.pi)   # [m^3/s]
print(f"eta_v = {eta_v:.4f}, delivery {point['mean_outlet_flow_m3_s'] * 6e4:.3f} L/min "
      f"of {theoretical_flow * 6e4:.3f} L/min, ripple {point['outlet_pressure_ripple_pa'] / 1e5:.2f} bar")
print("converged:", point["converged"], " mass balance error:", point["mass_balance_error"])
fig_lp = lp.plot()

# %% [markdown]
# ## Pressure loads
#
# `gp.run_loads` reuses the LP solution (no second solve). CM integrates the control-volume
# pressures on their own flanks; the forces are also given normalised by $2 r_a \Delta p\, b$
# (thesis Eqn 68).

# %%
loads = gp.run_loads(lp, method="CM")
forces = loads.summary()
mean_force_n = np.array(forces["mean_force_n"])                 # gear x (x, y) [N]
normalised_force = np.hypot(*np.array(forces["mean_normalised_force"]).T)
for gear in (0, 1):
    print(f"gear {gear + 1}: mean force {mean_force_n[gear].round(1)} N, "
          f"normalised magnitude {normalised_force[gear]:.3f}")
fig_loads = loads.plot()

# %% [markdown]
# ## Micromotion
#
# The pressure loads push each gear towards the inlet on its bushings. The result is the LP
# result of the coupled solution, with the eccentricity ratios, the minimum film thickness
# and the tip clearances.

# %%
mm = gp.run_micromotion(pump)
coupled = mm.summary()
eccentricity = np.array(coupled["eccentricity_ratio"])
min_film_m = np.array(coupled["min_film_thickness_m"])
print("eccentricity ratio:", eccentricity.round(3))
print("minimum film [um]:", (min_film_m * 1e6).round(2),
      " plain-bearing h_min = C (1 - eps) [um]:",
      (pump.bearings.radial_clearance * (1 - eccentricity) * 1e6).round(2))
print(f"eta_v centred {coupled['volumetric_efficiency_centred']:.4f}, "
      f"with micromotion {coupled['volumetric_efficiency']:.4f}")
fig_mm = mm.plot()
