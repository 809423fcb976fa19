# %% [markdown]
# # A Chapter 2 sweep: modes and a Campbell diagram
#
# The Chapter 2 model of [the dynamics page](../dynamics.md) is a 6-DOF nonlinear model of the
# gear pair on its bearings. We take the thesis Table 1 pump, compute its modes with
# `gp.run_modal`, draw the Campbell diagram, and run a small forced-response sweep over speed
# and outlet pressure with `gp.run_dynamics`.

# %%
from importlib import resources

import numpy as np

import gearpump as gp

example = resources.files("gearpump") / "data" / "examples" / "ch2_table1.toml"
pump = gp.load_pump(str(example), overrides=["kinematics.angular_step=1 deg"])

# %% [markdown]
# ## Modes
#
# Six natural frequencies at the operating point; the mesh participation says how much of
# each mode's strain energy sits in the mesh spring (the mode with a share near 1 is the
# torsional mesh mode).

# %%
campbell_speeds_rpm = np.linspace(500, 6000, 23)
modal = gp.run_modal(pump, speeds_rpm=campbell_speeds_rpm)
modes = modal.summary()
natural_frequencies_hz = np.array(modes["natural_frequencies_hz"])
for i, (f, share) in enumerate(zip(natural_frequencies_hz, modes["mesh_participation"]), 1):
    print(f"mode {i}: {f:8.1f} Hz, mesh share {share:.3f}")
fig_modes = modal.plot()

# %% [markdown]
# ## Campbell diagram
#
# The mesh frequency of the driving gear is $f_m = z_1 n / 60$. Where a harmonic
# $h f_m$ crosses a natural frequency $f_k$ the pump runs at a resonance, at the speed
# $n = 60 f_k / (h z_1)$.

# %%
campbell = modal.to_xarray()["campbell_frequency"]       # [Hz], speed x mode
fig_campbell = modal.plot_campbell(harmonics=3)
z1 = pump.gears.teeth[0]
first_mode_crossing_rpm = 60 * natural_frequencies_hz[0] / z1
print(f"1 x mesh meets mode 1 ({natural_frequencies_hz[0]:.0f} Hz) at {first_mode_crossing_rpm:.0f} rpm")

# %% [markdown]
# ## A small sweep
#
# Three speeds and two outlet pressures (absolute, in Pa). The result holds the RMS of the
# mesh force, of the bearing forces and of the dynamic transmission error per point.

# %%
sweep = gp.run_dynamics(pump, speeds_rpm=[1000, 2000, 3000], outlet_pressures_pa=[11e5, 21e5])
ds = sweep.to_xarray()
mesh_force_mean_n = ds["mesh_force_mean"].values            # [N], pressure x speed
mesh_force_rms_n = ds["mesh_force_rms"].values
print("mean mesh force [N]\n", mesh_force_mean_n.round(1))
print("mesh force RMS [N]\n", mesh_force_rms_n.round(1))
print("converged:", sweep.summary()["converged_points"], "of", sweep.summary()["points"])
fig_sweep = sweep.plot()
