# %% [markdown]
# # A clearance study with `pump.replace`
#
# `pump.replace({...})` returns a validated, frozen copy of the pump with dotted keys changed,
# under the same rules (and with the same one-line errors) as `--set` on the command line. In a
# loop it makes a parameter study: here the radial tip clearance of the Table 6 pump, at a
# coarse 1 degree step. The geometry tables do not depend on the clearance, so only the first
# point builds them.

# %%
from importlib import resources

import matplotlib.pyplot as plt
import numpy as np

import gearpump as gp

example = resources.files("gearpump") / "data" / "examples" / "ch3_table6.toml"
pump = gp.load_pump(str(example), overrides=["kinematics.angular_step=1 deg"])

# %%
clearances_um = [15, 20, 30, 40, 50]
eta_v = []
tip_leakage = []
for c in clearances_um:
    variant = pump.replace({"casing.radial_clearance": f"{c} um"})
    point = gp.run_lp(variant).summary()
    eta_v.append(point["volumetric_efficiency"])
    leak = point["leakage_m3_s"]
    tip_leakage.append(leak["tip_drive"] + leak["tip_driven"])
    print(f"radial clearance {c:3d} um: eta_v = {point['volumetric_efficiency']:.4f}, "
          f"tip leakage {tip_leakage[-1] * 6e4:.4f} L/min")
eta_v = np.array(eta_v)
tip_leakage = np.array(tip_leakage)

# %% [markdown]
# The volumetric efficiency falls as the clearance opens: the tip leakage is a
# Couette-Poiseuille flow through the gap between each tip and the bore. Its pressure part grows
# with the cube of the gap and its shear part linearly, so doubling the gap multiplies the tip
# leakage by a factor between 2 and 8.
#
# !!! note "Below 15 um"
#     At this operating point the inlet tooth spaces cavitate (`point["cavitating"]`), and
#     below about 15 um the model's $\eta_v$ falls again (0.9980 at 10 um, 0.9964 at 5 um,
#     while the tip leakage keeps falling). The study above stays in the range where the tip
#     leakage governs.

# %%
print(f"tip leakage, 40 um over 20 um: x {tip_leakage[3] / tip_leakage[1]:.2f}")
fig, ax = plt.subplots()
ax.plot(clearances_um, eta_v, "o-")
ax.set_xlabel("radial clearance [um]")
ax.set_ylabel("volumetric efficiency [-]")
ax.set_title("Table 6 pump, 28 bar, 3020 rpm")
ax.grid(True, alpha=0.3)

# %% [markdown]
# ## A bad value
#
# A value that breaks a rule is refused with one line naming the key, the value and the rule.

# %%
try:
    pump.replace({"casing.radial_clearance": "-5 um"})
except gp.InputError as error:
    refusal = str(error)
    print(refusal)
