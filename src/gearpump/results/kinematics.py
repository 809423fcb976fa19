"""Result of the kinematic analysis.

An xarray Dataset with units in ``attrs``, saved as NetCDF, with its own figures.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from gearpump.results.protocol import DatasetResult


class KinematicsResult(DatasetResult):
    """Tooth-space volumes, kinematic flow, trapped volume and flank distance vs angle.

    Made by :func:`gearpump.kinematics.analysis.analyse_kinematics`: variables
    ``tooth_space_volume_drive``/``_driven`` [m^3], ``tooth_space_dvolume_*`` [m^3/rad],
    ``kinematic_flow`` (with ``_inlet`` and ``_closed_form``) [m^3/s], ``trapped_volume``
    [m^3] and ``min_flank_distance`` [m] against the driving-gear angle ``theta`` [rad].

    Parameters
    ----------
    dataset : xarray.Dataset
        The result's data (SI, units in each variable's ``attrs``).
    """

    def __init__(self, dataset: xr.Dataset):
        self.dataset = dataset

    # --- scalar summary ----------------------------------------------------------------
    def _summary(self) -> dict:
        a = self.dataset.attrs
        keys = ("displacement_m3_per_rev", "displacement_closed_form_m3_per_rev",
                "displacement_flow_integral_m3_per_rev", "flow_irregularity",
                "flow_irregularity_closed_form", "flow_irregularity_numerical", "trapped_volume_min_m3",
                "trapped_volume_max_m3", "tooth_space_volume_max_drive_m3",
                "tooth_space_volume_max_driven_m3", "min_flank_distance_m", "mean_flow_m3_s",
                "angular_step_rad", "axial_slices")
        return {k: a[k] for k in keys}

    # --- figures -----------------------------------------------------------------------
    def _draw(self, ax, **kw) -> None:
        """Kinematic flow vs driving-gear angle, numerical and closed form."""
        ds = self.dataset
        deg = np.degrees(ds["theta"].values)
        ax.plot(deg, ds["kinematic_flow"].values * 6e4, label="numerical (tooth spaces)", **kw)
        ax.plot(deg, ds["kinematic_flow_closed_form"].values * 6e4, "--", label="closed form")
        ax.set_xlabel("driving-gear angle [deg]")
        ax.set_ylabel("kinematic flow [L/min]")
        ax.legend(loc="best", fontsize=8)
        ax.grid(True, alpha=0.3)

    def _figure(self, axes=None):
        """Tooth-space volume, kinematic flow and trapped volume vs driving-gear angle."""
        from gearpump.plotting import new_figure

        ds = self.dataset
        deg = np.degrees(ds["theta"].values)
        if axes is None:
            fig, axes = new_figure(3, 1, figsize=(8, 8), sharex=True)
        else:
            fig = axes[0].figure
        axes[0].plot(deg, ds["tooth_space_volume_drive"].values[0] * 1e9, label="driving gear, space 0")
        axes[0].plot(deg, ds["tooth_space_volume_driven"].values[0] * 1e9, label="driven gear, space 0")
        axes[0].set_ylabel("tooth-space volume [mm³]")
        axes[0].legend(loc="best", fontsize=8)
        axes[1].plot(deg, ds["kinematic_flow"].values * 6e4, label="numerical (tooth spaces)")
        axes[1].plot(deg, ds["kinematic_flow_closed_form"].values * 6e4, "--", label="closed form")
        axes[1].set_ylabel("kinematic flow [L/min]")
        axes[1].legend(loc="best", fontsize=8)
        axes[2].plot(deg, ds["trapped_volume"].values * 1e9)
        axes[2].set_ylabel("trapped volume [mm³]")
        axes[2].set_xlabel("driving-gear angle [deg]")
        for ax in axes:
            ax.grid(True, alpha=0.3)
        fig.suptitle(f"Kinematics: displacement {ds.attrs['displacement_m3_per_rev'] * 1e6:.4f} cm³/rev, "
                     f"irregularity {ds.attrs['flow_irregularity']:.4f}")
        fig.tight_layout()
        return fig
