"""Result of one finite plain journal bearing under a steady load (``gearpump bearing``)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import xarray as xr

from gearpump.results.protocol import Result


@dataclass(frozen=True)
class BearingResult(Result):
    """The steady point of :func:`gearpump.bearings.journal.solve_bearing` with its bearing.

    The dataset holds the stiffness [N/m] and damping [N s/m] matrices in the load frame.

    Parameters
    ----------
    bearing : JournalBearing
        Bushing geometry [m] and oil viscosity [Pa s].
    point : gearpump.bearings.journal.BearingResult
        Eccentricity ratio [-], attitude angle [rad], minimum film [m], Sommerfeld number [-],
        stiffness [N/m] and damping [N s/m].
    """

    bearing: object      # gearpump.bearings.journal.JournalBearing
    point: object        # gearpump.bearings.journal.BearingResult

    def _summary(self) -> dict:
        return self.point.to_dict()

    def _dataset(self) -> xr.Dataset:
        p, b = self.point, self.bearing
        axis = ["x (load)", "y (+90 deg)"]
        return xr.Dataset(
            {"stiffness": (("row", "col"), np.asarray(p.stiffness), {"units": "N/m"}),
             "damping": (("row", "col"), np.asarray(p.damping), {"units": "N s/m"})},
            coords={"row": axis, "col": axis},
            attrs={"eccentricity_ratio": p.eccentricity_ratio,
                   "attitude_angle_rad": p.attitude_angle,
                   "min_film_thickness_m": p.min_film_thickness,
                   "sommerfeld_number": p.sommerfeld_number, "load_n": p.load,
                   "speed_rad_per_s": p.speed, "diameter_m": b.diameter, "length_m": b.length,
                   "radial_clearance_m": b.radial_clearance, "viscosity_pa_s": b.viscosity})

    def _draw(self, ax, **kw) -> None:
        """Draw the clearance circle and the journal centre at its eccentricity and attitude.

        Lengths in units of the radial clearance; the load points along -y.
        """
        a = self.to_xarray().attrs
        eps, phi = float(a["eccentricity_ratio"]), float(a["attitude_angle_rad"])
        t = np.linspace(0, 2 * math.pi, 361)
        ax.plot(np.cos(t), np.sin(t), "k-", lw=1, label="clearance circle")
        # load along -y; the centre sits at the attitude angle from the load line
        x, y = eps * math.sin(phi), -eps * math.cos(phi)
        ax.plot([0, x], [0, y], "-", color="tab:blue", **kw)
        ax.plot(x, y, "o", color="tab:blue", label=f"journal centre, ε = {eps:.3f}")
        ax.annotate("", (0, -1.0), (0, -0.55), arrowprops={"arrowstyle": "->"})
        ax.set_aspect("equal")
        ax.set_xlabel("x / C")
        ax.set_ylabel("y / C  (load along -y)")
        ax.set_title(f"attitude {math.degrees(phi):.1f} deg, h_min = "
                     f"{a['min_film_thickness_m'] * 1e6:.3g} um")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
