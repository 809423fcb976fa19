"""The issue-10 facade example, timed (run twice: the second run has warm caches).

Run:  python benchmarks/facade_example.py   (from the repository root)
"""

import time

t0 = time.perf_counter()
import numpy as np  # noqa: E402 - the import time is part of what is timed

import gearpump as gp  # noqa: E402

pump = gp.load_pump("examples/ch3_table6.toml")
pump2 = pump.replace({"operating.speed": "1500 rpm", "casing.radial_clearance": "30 um"})
geo = gp.run_geometry(pump)
lp = gp.run_lp(pump2)
loads = gp.run_loads(lp, method="CM")
pump_ch2 = gp.load_pump("examples/ch2_table1.toml")
modal = gp.run_modal(pump_ch2)
sweep = gp.run_dynamics(pump_ch2, speeds_rpm=np.linspace(1000, 3000, 5), outlet_pressures_pa=[2e6])
brg = gp.run_bearing(diameter=0.02, length=0.02, radial_clearance=20e-6, viscosity=0.018,
                     speed_rpm=3020, load=2000.0)
fig = lp.plot()
print(f"facade example: {time.perf_counter() - t0:.2f} s; eta_v {lp.summary()['volumetric_efficiency']:.5f}")
