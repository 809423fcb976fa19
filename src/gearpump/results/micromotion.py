"""Result of the LP model coupled with the gear micromotion (``gearpump lp --micromotion``).

The LP result of the coupled solution, whose summary adds the bearing eccentricities, the
film thickness and the tip clearances; its figure is the gear-centre orbit. The study's
record of the coupled solution (with the centred LP result and the iteration count) is
:class:`MicromotionSolution`.
"""

from __future__ import annotations

from dataclasses import dataclass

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

    @classmethod
    def from_coupled(cls, sol, pump, *, zero=None, centred: LPResult, offset, eccentricity_ratio,
                     min_tip_clearance, iterations: int, residual: float, converged: bool,
                     wall_time: float) -> MicromotionResult:
        r"""Build the result of the coupled LP solution ``sol`` of ``pump``.

        Parameters
        ----------
        sol : LPSolution
            The coupled periodic solution.
        pump : PumpInput
            The pump (SI).
        zero : object, optional
            The solution at :math:`\Delta p = 0` with centred gears (the ISO 8426 derived
            displacement and the loss budget; :meth:`LPResult.from_solution`).
        centred : LPResult
            The LP result with centred gears (its volumetric efficiency is kept).
        offset : numpy.ndarray
            Gear-centre offsets [m], shape (n, 2, 2).
        eccentricity_ratio : numpy.ndarray
            Bushing eccentricity ratios [-], shape (n, 2).
        min_tip_clearance : numpy.ndarray
            Smallest tip gap [m] per gear, shape (2,).
        iterations : int
            Coupled iterations taken [-].
        residual : float
            RMS change of the gear-centre positions at the last iteration [m].
        converged : bool
            Whether the coupling met its tolerance.
        wall_time : float
            Wall time of the study [s].

        Returns
        -------
        MicromotionResult
            The LP dataset with the micromotion variables and attributes.
        """
        result = cls.from_solution(sol, pump, zero=zero)
        ratio = np.asarray(eccentricity_ratio)
        ds = result.dataset
        ds.attrs["micromotion"] = 1
        ds.attrs["micromotion_iterations"] = iterations
        ds.attrs["micromotion_residual_m"] = residual
        ds.attrs["micromotion_converged"] = int(converged)
        ds.attrs["volumetric_efficiency_centred"] = centred.dataset.attrs["volumetric_efficiency"]
        ds["gear_centre_offset"] = (("theta", "gear", "xy"), offset,
                                    {"units": "m", "long_name": "gear-centre offset from the "
                                                                "bore centre, pump frame"})
        ds["bearing_eccentricity_ratio"] = (("theta", "gear"), ratio, {"units": "1"})
        ds.attrs["min_tip_clearance_m"] = list(min_tip_clearance)
        ds.attrs["eccentricity_ratio"] = ratio.max(axis=0).tolist()
        ds.attrs["min_film_thickness_m"] = (pump.bearings.radial_clearance
                                            * (1 - ratio.max(axis=0))).tolist()
        ds.attrs["wall_time_s"] = wall_time
        return result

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


@dataclass(frozen=True)
class MicromotionSolution:
    """What the coupled study returns.

    Attributes
    ----------
    result : MicromotionResult
        The coupled result.
    centred : LPResult
        The LP result with centred gears.
    eccentricity : numpy.ndarray
        Gear-centre offsets [m], shape (n, 2, 2).
    eccentricity_ratio : numpy.ndarray
        Bushing eccentricity ratios [-], shape (n, 2).
    min_tip_clearance : numpy.ndarray
        Smallest tip gap [m] per gear, shape (2,).
    iterations : int
        Coupled iterations taken [-].
    residual : float
        RMS change of the gear-centre positions at the last iteration [m].
    converged : bool
        Whether the coupling met its tolerance.
    centred_start : tuple
        Frame-0 pressures [Pa] and load-orifice coefficient [m^2] of the centred run (a finer
        grid starts from them).
    """

    result: MicromotionResult
    centred: LPResult
    eccentricity: np.ndarray
    eccentricity_ratio: np.ndarray
    min_tip_clearance: np.ndarray
    iterations: int
    residual: float
    converged: bool
    centred_start: tuple = (None, None)
