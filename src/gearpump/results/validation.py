"""Predicted against measured volumetric efficiency for a batch of pumps (thesis §3.8)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from gearpump.results.protocol import DatasetResult


class ValidationResult(DatasetResult):
    """Predicted against measured volumetric efficiency (``gearpump validate``).

    One row per test: measured clearances [m], speed [rad/s], pressure rise [Pa], temperature
    [K], measured and predicted volumetric efficiency and their difference [-].

    Parameters
    ----------
    dataset : xarray.Dataset
        The result's data (SI, units in each variable's ``attrs``).
    """

    def __init__(self, dataset: xr.Dataset):
        self.dataset = dataset

    @classmethod
    def build(cls, table, measured, predicted, sensitivity, pump, micromotion) -> ValidationResult:
        """Build the result from the test table and the two efficiencies.

        Parameters
        ----------
        table : dict of array_like
            Test columns ``sample``, ``radial_clearance_1``/``_2`` and ``lateral_clearance`` [m],
            ``speed`` [rad/s], ``delta_p`` [Pa], ``temperature`` [K].
        measured : ndarray
            Measured volumetric efficiency :math:`Q/(D n)` [-].
        predicted : ndarray
            LP prediction [-].
        sensitivity : dict of float
            Derivative of the predicted efficiency with respect to each clearance [1/m]
            (kept in ``attrs`` as ``sensitivity_NAME_per_m``).
        pump : PumpInput
            The pump (SI).
        micromotion : bool
            Whether the prediction coupled the gear micromotion.

        Returns
        -------
        ValidationResult
            The dataset; ``attrs`` hold the mean, RMS and largest error [-] and the
            correlation [-].
        """
        err = predicted - measured
        n = len(measured)

        def var(data, units, name):
            return ("test", np.asarray(data), {"units": units, "long_name": name})

        ds = xr.Dataset(
            data_vars={
                "sample": var(table["sample"], "1", "pump sample id"),
                "radial_clearance_1": var(table["radial_clearance_1"], "m", "measured, gear 1"),
                "radial_clearance_2": var(table["radial_clearance_2"], "m", "measured, gear 2"),
                "lateral_clearance": var(table["lateral_clearance"], "m", "measured"),
                "speed": var(table["speed"], "rad/s", "driving-gear speed"),
                "delta_p": var(table["delta_p"], "Pa", "outlet - inlet pressure"),
                "temperature": var(table["temperature"], "K", "oil temperature"),
                "measured_volumetric_efficiency": var(measured, "1", "Q / (D n)"),
                "predicted_volumetric_efficiency": var(predicted, "1", "LP model"),
                "error": var(err, "1", "predicted - measured"),
            },
            coords={"test": np.arange(n)},
            attrs={
                "pump": pump.pump.name, "micromotion": int(micromotion),
                "mean_error": float(err.mean()), "rms_error": float(np.sqrt(np.mean(err ** 2))),
                "max_abs_error": float(np.max(np.abs(err))),
                "correlation": float(np.corrcoef(measured, predicted)[0, 1]) if n > 2 else float("nan"),
                **{f"sensitivity_{k}_per_m": float(v) for k, v in sensitivity.items()},
            },
        )
        return cls(ds)

    def _summary(self) -> dict:
        a = self.dataset.attrs
        return {
            "tests": int(self.dataset.sizes["test"]),
            "mean_error": a["mean_error"], "rms_error": a["rms_error"],
            "max_abs_error": a["max_abs_error"], "correlation": a["correlation"],
            "efficiency_basis": a.get("efficiency_basis", "geometric"),
            "sensitivity_per_m": {k[len("sensitivity_"):-len("_per_m")]: v for k, v in a.items()
                                  if k.startswith("sensitivity_")},
            "measured_volumetric_efficiency":
                self.dataset["measured_volumetric_efficiency"].values.tolist(),
            "predicted_volumetric_efficiency":
                self.dataset["predicted_volumetric_efficiency"].values.tolist(),
        }

    def _draw(self, ax, **kw) -> None:
        """Parity plot: predicted against measured eta_v."""
        ds = self.dataset
        m = ds["measured_volumetric_efficiency"].values
        p = ds["predicted_volumetric_efficiency"].values
        ax.scatter(m, p, s=18)
        lo, hi = min(m.min(), p.min()), max(m.max(), p.max())
        pad = 0.1 * (hi - lo + 1e-6)
        ax.plot([lo - pad, hi + pad], [lo - pad, hi + pad], "k--", lw=1)
        ax.set_xlabel("measured η_v")
        ax.set_ylabel("predicted η_v")
        ax.set_title(f"{ds.attrs['pump']}: RMS error {ds.attrs['rms_error'] * 100:.2f} pp")
        ax.grid(True, alpha=0.3)

    def _figure(self, **kw):
        from gearpump.plotting import new_figure

        fig, ax = new_figure(figsize=(5.5, 5))
        self._draw(ax, **kw)
        return fig

    def plot_files(self, path) -> list:
        """Write the parity plot (FILE) and eta_v against speed per pressure (FILE_conditions).

        Parameters
        ----------
        path : str or Path
            Target file; its suffix picks the format.

        Returns
        -------
        list of Path
            The files written.
        """
        from pathlib import Path

        from gearpump.plotting import new_figure, save_figure

        ds = self.dataset
        m = ds["measured_volumetric_efficiency"].values
        p = ds["predicted_volumetric_efficiency"].values
        files = [save_figure(self._figure(), path)]
        path = Path(path)
        fig, ax = new_figure(figsize=(7, 4.5))
        rpm = ds["speed"].values * 30 / np.pi
        dp = ds["delta_p"].values / 1e5
        for level in np.unique(np.round(dp, 3)):
            sel = np.isclose(dp, level)
            order = np.argsort(rpm[sel])
            ax.plot(rpm[sel], m[sel], "o", ms=4, label=f"measured, {level:g} bar")
            ax.plot(rpm[sel][order], p[sel][order], "x", ms=5, label=f"predicted, {level:g} bar")
        ax.set_xlabel("speed [rpm]")
        ax.set_ylabel("η_v")
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
        files.append(save_figure(fig, path.with_name(path.stem + "_conditions" + path.suffix)))
        return files
