"""Regenerate examples/flow_maps/tip_factor.csv: a tip-gap flow map in the layout of the
thesis's CFD campaign (Table 4: 14 tip clearances, 5-130 um; Table 5: 11 pressure
differences, 10-0.02 bar), from a stated physical model, not from CFD.

Model: the tip land of the Table 6 pump (length L = 0.6316 mm, oil 18 mPa s, 860 kg/m^3) as
a short plane slot whose laminar friction is in series with the local losses of its sharp
entrance and its exit (Idelchik, *Handbook of Hydraulic Resistance*, 3rd ed., 1996: Ch. 3,
entrance with a sharp edge flush with the wall, zeta_in = 0.5; Ch. 4, sudden expansion into a
large volume, the tooth space, zeta_out = 1.0), per unit width:

    dp = R q + K (rho / 2) (q / h)^2,   R = 12 mu L / h^3,   K = zeta_in + zeta_out = 1.5,

so that q = 2 dp / (R + sqrt(R^2 + 4 a dp)) with a = K rho / (2 h^2), and the factor on the
Poiseuille flow dp / R is

    F(h, dp) = 2 / (1 + sqrt(1 + 4 a dp / R^2)),

1 in the thin-film limit and below 1 where the jet's dynamic head matters (wide gaps, high
dp). Use it with ``[lp.flow_maps] tip = "flow_maps/tip_factor.csv"`` and
``extrapolate = true`` (Table 5 starts at 0.02 bar and stops at 10 bar).

Run:  python examples/flow_maps/make_tip_factor.py [OUTPUT.csv]
"""

import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: thesis Table 4 (um) and Table 5 (bar), in the thesis's order
CLEARANCES_UM = (5, 10, 15, 20, 25, 30, 35, 40, 60, 80, 100, 120, 125, 130)
PRESSURES_BAR = (10, 7.5, 6.00, 5.00, 4.30, 1.00, 0.75, 0.60, 0.50, 0.43, 0.02)
LAND = 0.6316e-3        # tip land of examples/ch3_table6.toml [m]
VISCOSITY = 0.018       # [Pa s]
DENSITY = 860.0         # [kg/m^3]
LOSS = 0.5 + 1.0        # entrance + exit loss coefficient [-]


def factor(h: float, dp: float) -> float:
    """F = q / (dp / R) of the slot with its entrance and exit losses."""
    r = 12.0 * VISCOSITY * LAND / h ** 3
    a = LOSS * DENSITY / (2.0 * h * h)
    return 2.0 / (1.0 + math.sqrt(1.0 + 4.0 * a * dp / (r * r)))


def main(out: Path) -> None:
    lines = ["# Tip-gap flow map (SYNTHETIC, not CFD): factor on the Poiseuille flow of the",
             "# tip gap, slot with Idelchik entrance + exit losses (K = 1.5), L = 0.6316 mm,",
             "# 18 mPa s, 860 kg/m^3; layout of thesis Tables 4 and 5.",
             "# Regenerate: python examples/flow_maps/make_tip_factor.py",
             "clearance [um],delta_p [bar],factor [-]"]
    for h in CLEARANCES_UM:
        for bar in PRESSURES_BAR:
            lines.append(f"{h},{bar},{factor(h * 1e-6, bar * 1e5):.9f}")
    out.write_text("\n".join(lines) + "\n", encoding="utf-8")


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else HERE / "tip_factor.csv")
