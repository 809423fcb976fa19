"""Result of the LP model coupled with the gear micromotion (``gearpump lp --micromotion``).

The LP result of the coupled solution, whose summary adds the bearing eccentricities, the
film thickness and the tip clearances; its figure is the gear-centre orbit.
"""

from __future__ import annotations

import numpy as np

from gearpump.results.lp import LPResult


class MicromotionResult(LPResult):
    """Coupled LP / journal-bearing solution (``gear_centre_offset`` [m] per frame).

    An :class:`~gearpump.results.lp.LPResult` whose summary adds the bearing eccentricity
    ratios [-], the minimum film thickness [m] and the tip clearances [m] (thesis §3.3,
    Eqn 34).

    Parameters
    ----------
    dataset : xarray.Dataset
        The result's data (SI, units in each variable's ``attrs``).
    solution : object, optional
        The coupled periodic solution.
    pump : PumpInput, optional
        The pump (SI).
    """

    def _draw(self, ax, **kw) -> None:
        """Gear-centre orbits over one mesh cycle, in the pump frame [um]."""
        ds = self.dataset
        offset = ds["gear_centre_offset"].values * 1e6
        for g in (0, 1):
            x, y = offset[:, g, 0], offset[:, g, 1]
            ax.plot(np.append(x, x[0]), np.append(y, y[0]), label=f"gear {g + 1}", **kw)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("x offset [um] (line of centres)")
        ax.set_ylabel("y offset [um] (towards the inlet)")
        ax.set_title(f"{ds.attrs['pump']}: gear-centre orbits, eta_v = "
                     f"{ds.attrs['volumetric_efficiency']:.4f}")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)

    def _figure(self, **kw):
        from gearpump.plotting import new_figure

        fig, ax = new_figure(figsize=(6, 6))
        self._draw(ax, **kw)
        return fig
