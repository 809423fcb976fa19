"""Regenerate examples/lp_tests_synthetic.csv: SYNTHETIC volumetric-efficiency tests of the
Table 6 pump for `gearpump validate` (not measurements).

Six pumps of one batch, each with its own clearances drawn around the pump file's nominal
values (radial 20 um, lateral 10 um; standard deviations 3 um and 2 um), tested at 1500 and
3020 rpm and 10 and 28 bar, 50 degC. The flow is the LP model's (1 deg step, centred gears)
times 1 + 0.003 N(0, 1): a 0.3 % flow-meter noise. Seeded.

Run:  python examples/make_synthetic_lp_tests.py [OUTPUT.csv]
"""

import math
import sys
from pathlib import Path

import numpy as np

from gearpump.config import load_pump_file
from gearpump.kinematics.closed_form import displacement_closed_form
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.validation import predict, pump_for

HERE = Path(__file__).resolve().parent
NOISE = 0.003


def rows():
    rng = np.random.default_rng(20261215)
    pump = load_pump_file(HERE / "ch3_table6.toml", ['kinematics.angular_step="1 deg"'])
    disp = displacement_closed_form(gear_pair_from_input(pump.gears))
    table, pumps = [], []
    for sample in range(1, 7):
        radial = 20e-6 + 3e-6 * rng.standard_normal(2)
        lateral = 10e-6 + 2e-6 * rng.standard_normal()
        for rpm in (1500, 3020):
            for bar in (10, 28):
                table.append((sample, radial, lateral, rpm, bar))
                pumps.append(pump_for(pump, radial, lateral, rpm * math.pi / 30, bar * 1e5,
                                      323.15))
    eta = predict(pumps, basis="geometric")   # the flow is Q_e = (Q_e / (V_g n)) V_g n
    lines = ["# SYNTHETIC data made by examples/make_synthetic_lp_tests.py with the LP model "
             "(1 deg step) and 0.3 % flow noise: not measurements",
             "sample,radial_clearance_1 [um],radial_clearance_2 [um],lateral_clearance [um],"
             "speed [rpm],delta_p [bar],temperature [degC],flow [L/min]"]
    for (sample, radial, lateral, rpm, bar), e in zip(table, eta):
        q = e * disp * rpm / 60 * (1 + NOISE * rng.standard_normal()) * 6e4
        lines.append(f"{sample},{radial[0] * 1e6:.3f},{radial[1] * 1e6:.3f},{lateral * 1e6:.3f},"
                     f"{rpm},{bar},50,{q:.6f}")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "lp_tests_synthetic.csv"
    out.write_text(rows())
    print(f"wrote {out}")
