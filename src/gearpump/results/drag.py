"""Result of the drag-torque regression (thesis Eqns 16-18, Fig. 8; ``gearpump fit-drag``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from gearpump.results.protocol import Result

SPEED_CONVENTION = "c = a1 * (omega / 1 rad/s)^(-a2) + a3, T_d = c r_b^2 omega"


@dataclass(frozen=True)
class DragFitResult(Result):
    r"""Drag coefficients from tests and their fit :math:`c = a_1\omega^{-a_2} + a_3` (thesis Eqns 16-18).

    Parameters
    ----------
    pump_name : str
        Name of the pump.
    speed : ndarray
        Driving-gear speeds of the tests :math:`\omega` [rad/s].
    coefficient : ndarray
        Drag coefficients from the tests by thesis Eqn 17, :math:`c` [N s/m].
    fit : DragFit
        The fitted :math:`a_1` [N s/m], :math:`a_2` [-], :math:`a_3` [N s/m]
        (:mod:`gearpump.loads.drag`).
    source : str
        Where the theoretical flow came from.
    """

    pump_name: str
    speed: np.ndarray
    coefficient: np.ndarray
    fit: object              # gearpump.loads.drag.DragFit
    source: str              # where the theoretical flow came from

    def _summary(self) -> dict:
        fit = self.fit
        return {
            "drag_a1_n_s_per_m": fit.a1, "drag_a2": fit.a2, "drag_a3_n_s_per_m": fit.a3,
            "drag_a1_stderr_n_s_per_m": fit.stderr[0], "drag_a2_stderr": fit.stderr[1],
            "drag_a3_stderr_n_s_per_m": fit.stderr[2],
            "residual_rms_n_s_per_m": fit.residual_rms, "r_squared": fit.r_squared,
            "n_points": fit.n_points, "theoretical_flow_from": self.source,
            "speed_convention": SPEED_CONVENTION,
        }

    def _dataset(self) -> xr.Dataset:
        order = np.argsort(self.speed)
        w = np.asarray(self.speed)[order]
        return xr.Dataset(
            {"drag_coefficient": ("test", np.asarray(self.coefficient)[order],
                                  {"units": "N s/m", "long_name": "from the tests, Eqn 17"}),
             "drag_coefficient_fit": ("test", self.fit.coefficient(w), {"units": "N s/m"})},
            coords={"speed": ("test", w, {"units": "rad/s"})},
            attrs={"pump": self.pump_name, "drag_a1_n_s_per_m": self.fit.a1,
                   "drag_a2": self.fit.a2, "drag_a3_n_s_per_m": self.fit.a3})

    def _draw(self, ax, **kw) -> None:
        """Draw c against speed with the fitted law (thesis Fig. 8); works on a loaded result."""
        ds = self.to_xarray()
        a = ds.attrs
        w = ds["speed"].values
        ax.plot(w, ds["drag_coefficient"].values, "o", ms=4, alpha=0.6, label="tests (Eqn 17)", **kw)
        ax.plot(w, ds["drag_coefficient_fit"].values, "k-",
                label=f"c = {a['drag_a1_n_s_per_m']:.4g} w^-{a['drag_a2']:.3f} + "
                      f"{a['drag_a3_n_s_per_m']:.3g}")
        ax.set_xlabel("driving-gear speed [rad/s]")
        ax.set_ylabel("drag coefficient c [N s/m]")
        ax.set_title(f"{a['pump']}: drag-torque regression (thesis Fig. 8)")
        ax.legend()
        ax.grid(True, alpha=0.3)

    def _figure(self, **kw):
        from gearpump.plotting import new_figure

        fig, ax = new_figure(figsize=(7, 4.5))
        self._draw(ax, **kw)
        return fig
