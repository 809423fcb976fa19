# %% [markdown]
# # Cavitation detection: from measurement files to figures
#
# A test engineer sweeps a pump in speed at two oil temperatures and records a casing
# accelerometer, a line hydrophone and the inlet and outlet pressure transducers at every
# speed, with the mean delivered flow. `gp.detect_cavitation` reads the campaign manifest
# (a TOML file that names the pump file, the channels and one entry per run file), and
# returns where each channel sees cavitation start, against speed and against the cavitation
# number, how much earlier than the volumetric efficiency drops, and the figures
# (docs/cavitation-detection.md).
#
# Here the "measurements" are a synthetic campaign whose answer is known
# (`gp.synthesize_campaign`: inception at 3200 rpm at 40 °C), written as WAV files; a real
# campaign is the same manifest pointing at the rig's files (WAV, CSV, HDF5, TDMS or UFF).

# %%
import math
import tempfile
from importlib import resources
from pathlib import Path

import numpy as np

import gearpump as gp

folder = Path(tempfile.mkdtemp(prefix="gearpump-campaign-"))
pump_file = str(resources.files("gearpump") / "data" / "examples" / "ch3_table6.toml")
speeds_rpm = np.linspace(1000.0, 6000.0, 15)
truth = gp.synthesize_campaign(folder, pump_file, onset_speed=3200 * math.pi / 30,
                               speeds=speeds_rpm * math.pi / 30,
                               temperatures=(313.15, 353.15), duration=0.5, sample_rate=50e3,
                               formats=("wav",))
healthy = gp.synthesize_campaign(folder / "twin", pump_file, onset_speed=3200 * math.pi / 30,
                                 speeds=speeds_rpm * math.pi / 30,
                                 temperatures=(313.15, 353.15), duration=0.5,
                                 sample_rate=50e3, formats=("wav",), cavitating=False)
manifest = folder / "wav" / "campaign.toml"
print(manifest.read_text(encoding="utf-8")[:700])

# %% [markdown]
# The manifest carries a unit on every value. Detection, with the prototype built not to
# cavitate (the twin campaign) as the reference for the intensity index:

# %%
result = gp.detect_cavitation(manifest, reference=folder / "twin" / "wav" / "campaign.toml")
s = result.summary()
print("temperature groups [degC]:", [round(t - 273.15) for t in s["temperatures_k"]])
print("true inception [rpm]:     ", [round(v) for v in truth["inception_speed_rpm"]])
for ch in s["channels"]:
    lo, hi = s["band_hz"][ch]
    by_t = ["none" if v is None else f"{v:.0f}" for v in s["onset_speed_rpm_by_temperature"][ch]]
    lead = s["lead_rpm"][ch]
    print(f"{ch:6s} band {lo / 1e3:5.1f}-{hi / 1e3:5.1f} kHz  onset by temperature {by_t} rpm  "
          f"lead over the efficiency drop {'-' if lead is None else f'{lead:.0f} rpm'}")
print("efficiency drop (1 %):", s["efficiency_drop_speed_rpm"], "rpm")

# %% [markdown]
# The accelerometer, the hydrophone and the inlet transducer hear the bubble collapses and
# find the onset within one speed step of the truth, earlier in hot oil; the outlet transducer
# sees cavitation only once it is developed (the ripple grows), after the efficiency has
# started to drop. The band RMS against speed and against the cavitation number, with the
# onsets and their 95 % intervals:

# %%
fig = result.plot()
onset_acc = s["onset_speed_rpm_by_temperature"]["acc"]
intensity_max = s["intensity_index_max"]["acc"]
print(f"accelerometer band RMS at the fastest run: {intensity_max:.0f} x the reference's")

# %% [markdown]
# `result.plot_files(folder)` writes every figure (waterfalls against frequency and mesh
# order, efficiency with the drop, kurtogram and squared-envelope spectrum of the run with the
# lowest cavitation number, intensity index); `result.save("detect.nc")` the data. From the
# command line the same is
# `gearpump cavitation detect campaign.toml --reference twin.toml --plot figs --out detect.nc --json`.

# %%
written = result.plot_files(folder / "figures")
print([p.name for p in written])
