"""Volumetric efficiency and drain-path shares of the Table 6 example (issue 11).

    PYTHONPATH=src python benchmarks/drain_paths.py [STEP] [--open-bore | --no-drain]

prints, at 10, 28 and 68 bar gauge, eta_v = Q_e / (V n) as the LP result defines it, the
cycle-mean net flow of the face-to-drain branches and of the bearings as fractions of Q_th,
and the mean bore pressures. ``--open-bore``: no bushings (the bore drains directly, shaft
12 mm); ``--no-drain``: neither bushings nor shaft (no drain paths, the tip-layer fix only).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from gearpump.config import load_pump_file
from gearpump.lp import postprocess
from gearpump.lp.network import LINEAR_KINDS
from gearpump.studies.lp import solve_lp

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "ch3_table6.toml"


def main(argv: list[str]) -> None:
    flags = [a for a in argv if a.startswith("--")]
    step = next((a for a in argv if not a.startswith("--")), "0.1 deg")
    for bar in (10, 28, 68):
        pump = load_pump_file(EXAMPLE, [f'kinematics.angular_step="{step}"',
                                        f'operating.outlet_pressure="{bar + 1.01325} bar"'])
        if "--open-bore" in flags:
            pump = pump.model_copy(update={"bearings": None, "gears": pump.gears.model_copy(
                update={"shaft_diameter": 0.012})})
        if "--no-drain" in flags:
            pump = pump.model_copy(update={"bearings": None})
        sol = solve_lp(pump)
        s = postprocess.summarise(sol)
        _, q_lin = postprocess.branch_flows(sol)
        kinds = sol.network.linear_kind[0]
        q_th = s["theoretical_flow_m3_s"]
        shares = {name: float(q_lin[:, kinds == LINEAR_KINDS.index(name)].sum(axis=1).mean())
                  / q_th for name in ("face_drain", "bearing")}
        bores = [float(sol.pressures[:, b].mean()) / 1e5 for b in sol.network.bore_nodes]
        print(json.dumps({"gauge_bar": bar, "flow_ratio_geometric": s["flow_ratio_geometric"],
                          "share_of_q_th": shares, "bore_pressure_bar_abs": bores}))


if __name__ == "__main__":
    main(sys.argv[1:])
