# %% [markdown]
# # Geometry of a new pump from scratch
#
# A pump is a TOML file with a unit on every dimensional value ([the pump file](../pump-file.md)).
# Here we write one for a new 12-tooth pump, load it with `gp.load_pump` (validated and frozen),
# compute its gear-pair geometry and kinematics with `gp.run_geometry`, and check the
# displacement against the closed form of [the kinematics page](../kinematics.md).

# %%
import math
import tempfile
from pathlib import Path

import gearpump as gp

# %% [markdown]
# ## The pump file
#
# Twelve teeth with the standard rack undercut at zero profile shift, so both gears get
# `x = +0.3` (the undercut-free shift is $1 - z \sin^2\alpha_n / 2 = 0.298$). The kinematic
# flow assumes ideal relief grooves ([kinematics, section 2](../kinematics.md)); the step of
# the kinematics is a coarse 1 degree to keep this page fast.

# %%
PUMP_TOML = """
[pump]
name = "Tutorial pump, 12/12 teeth"

[gears]
teeth = [12, 12]
normal_module = "2 mm"
normal_pressure_angle = "20 deg"
helix_angle = "0 deg"
facewidth = "15 mm"
profile_shift = [0.3, 0.3]
addendum_coefficient = 1.0
dedendum_coefficient = 1.25
root_fillet_coefficient = 0.38
backlash = "40 um"

[casing]
radial_clearance = "25 um"
lateral_clearance = "15 um"
inlet_port_angle = "60 deg"
outlet_port_angle = "45 deg"

[oil]
density = "860 kg/m^3"
viscosity = "20 mPa*s"
bulk_modulus = "1.6 GPa"

[operating]
speed = "1500 rpm"
outlet_pressure = "101.01325 bar"
inlet_pressure = "1.01325 bar"
temperature = "50 degC"

[kinematics]
angular_step = "1 deg"
"""
folder = Path(tempfile.mkdtemp(prefix="gearpump-tutorial-"))
pump_file = folder / "tutorial_pump.toml"
pump_file.write_text(PUMP_TOML, encoding="utf-8")
pump = gp.load_pump(pump_file)
print(pump.gears.teeth, pump.gears.normal_module, "m")   # SI inside: the module in metres

# %% [markdown]
# ## Geometry and kinematics
#
# `summary()` is the dict `gearpump geometry tutorial_pump.toml --json` prints; the key names
# end in their SI unit.

# %%
geo = gp.run_geometry(pump)
summary = geo.summary()
for key in ("center_distance_m", "operating_pressure_angle_deg", "transverse_contact_ratio",
            "tip_radius_m", "undercut", "displacement_m3_per_rev"):
    print(f"{key:32s} {summary[key]}")

# %% [markdown]
# ## Displacement: the volumes against the closed form
#
# With ideal relief grooves and equal gears the displacement per revolution is
#
# $$ V_d = 2\pi b \left(r_a^2 - r_w^2 - \frac{p_{bt}^2}{12}\right) $$
#
# with the tip radius $r_a$, the operating pitch radius $r_w = a/2$ and the transverse base
# pitch $p_{bt}$. `run_geometry` computes the displacement from the tooth-space volumes
# instead; the two agree to a fraction of a percent even at a 1 degree step.

# %%
b = pump.gears.facewidth
r_a = summary["tip_radius_m"][0]
r_w = summary["center_distance_m"] / 2
p_bt = summary["base_pitch_m"]
displacement_closed_form = 2 * math.pi * b * (r_a**2 - r_w**2 - p_bt**2 / 12)
displacement_volumes = summary["displacement_m3_per_rev"]
print(f"closed form {displacement_closed_form * 1e6:.4f} cm^3/rev, "
      f"from the volumes {displacement_volumes * 1e6:.4f} cm^3/rev, "
      f"difference {100 * (displacement_volumes / displacement_closed_form - 1):+.3f} %")

# %% [markdown]
# ## Plots
#
# `plot()` returns a matplotlib Figure of the gear pair in its bore (and never changes the
# backend); the kinematics result draws the tooth-space volumes, the flow and the trapped
# volume over a revolution.

# %%
fig_pair = geo.plot()
fig_kinematics = geo.kinematics.plot()
fig_pair.savefig(folder / "pair.png")
print("figures written to", folder)
