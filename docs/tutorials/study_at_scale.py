# %% [markdown]
# # A study at scale: a tolerance Monte Carlo at two delivery pressures
#
# A study file names a pump, an analysis and the points to run it at: here 8 pumps drawn by
# Latin hypercube from the tolerances of the Table 6 pump's clearances, each at two delivery
# pressures (16 LP points, at a coarse 2 degree step so that the tutorial runs in seconds).
# Every point goes through a store under its content hash: the second run below computes
# nothing, and a run killed half-way would compute only what is missing.

# %%
import tempfile
from importlib import resources
from pathlib import Path

import numpy as np

import gearpump as gp

folder = Path(tempfile.mkdtemp(prefix="gearpump-study-"))
pump_file = resources.files("gearpump") / "data" / "examples" / "ch3_table6.toml"
study_file = folder / "tolerances.toml"
study_file.write_text(f"""
[study]
name = "clearance tolerances at two pressures"
pump = "{pump_file}"
analysis = "lp"
outputs = ["volumetric_efficiency", "peak_pressure_pa"]

[set]
"kinematics.angular_step" = "2 deg"

[sample]
method = "lhs"
n = 8
seed = 3
"casing.radial_clearance" = {{ dist = "normal", mean = "20 um", std = "3 um", truncate = ["12 um", "28 um"] }}
"casing.lateral_clearance" = {{ dist = "uniform", low = "7 um", high = "13 um" }}

[grid]
"operating.outlet_pressure" = ["11.01325 bar", "29.01325 bar"]
""")
study = gp.load_study(study_file)          # every point is validated here, before any runs

# %%
first = gp.run_study(study, workers=2)
second = gp.run_study(study, workers=2)
print(f"first run: {first.executed} points computed in {first.wall_time_s:.1f} s; "
      f"second run: {second.executed} computed, {second.reused} from the store")
print(gp.study_status(study).to_dict())

# %% [markdown]
# `collect_study` lays the records on the study's dimensions, `sample` and the grid key, with
# the sampled clearances as coordinates along `sample`, and adds the Monte Carlo quantiles.

# %%
result = gp.collect_study(study)
data = result.to_xarray()
eta_v = data["volumetric_efficiency"]
print(eta_v.dims, eta_v.shape)
low, high = (eta_v.isel({"operating.outlet_pressure": i}).values for i in (0, 1))
print("eta_v at 10 bar:", np.round(low, 4))
print("eta_v at 28 bar:", np.round(high, 4))
q = data["volumetric_efficiency_quantiles"]
print("5 / 50 / 95 % of eta_v at 28 bar:",
      np.round(q.sel(quantile=[0.05, 0.5, 0.95]).isel({"operating.outlet_pressure": 1}).values, 4))

# %% [markdown]
# Every pump delivers less at the higher pressure (the leakage grows with the pressure
# difference), and the pumps with the widest lateral clearance deliver least: the face gaps
# leak with the cube of their height. The rank correlation says how strongly.

# %%
lateral = data["casing.lateral_clearance"].values
order = np.argsort(np.argsort(lateral))
rank_eta = np.argsort(np.argsort(high))
spearman = float(np.corrcoef(order, rank_eta)[0, 1])
print(f"every pump loses eta_v with pressure: {bool(np.all(high < low))}; "
      f"rank correlation of eta_v with the lateral clearance: {spearman:.2f}")
figures = result.figures()
print(sorted(figures))
figures["grid_volumetric_efficiency"]
