"""Pressure loads on both gears over a mesh cycle (thesis §3.4, Figs 27-29).

An xarray Dataset with units in ``attrs``, saved as NetCDF, plotted.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from gearpump.results.protocol import DatasetResult


class LoadsResult(DatasetResult):
    r"""Pressure force and torque on both gears over a mesh cycle (``gearpump loads``).

    Variables ``force`` [N] (per gear, x and y), ``torque`` [N m], ``force_magnitude`` [N],
    ``force_angle`` [rad], the normalised force :math:`F^* = F/(2 r_a \Delta P b)` and torque
    :math:`T^* = T/(b\Delta P (r_a^2 - r_f^2)/2)` [-] (thesis Eqns 68-69, with the pressure
    rise :math:`\Delta P` for the printed :math:`P_{out}`), and the axial forces [N] and
    tilting torques [N m] of helical gears, against ``theta`` [rad].

    Parameters
    ----------
    dataset : xarray.Dataset
        The result's data (SI, units in each variable's ``attrs``).
    """

    def __init__(self, dataset: xr.Dataset):
        self.dataset = dataset

    @classmethod
    def from_loads(cls, loads: dict, sol, pair, pump) -> LoadsResult:
        """Build the result from the loads of an LP solution.

        Parameters
        ----------
        loads : dict
            Arrays ``force`` [N], ``torque`` [N m], axial forces [N] and tilting torques [N m]
            over the mesh cycle (:mod:`gearpump.loads.pressure_methods`).
        sol : object
            The periodic LP solution (its tables give the angle grid [rad] and the pressures [Pa]).
        pair : GearPair
            The gear pair (lengths [m]).
        pump : PumpInput
            The pump (SI).

        Returns
        -------
        LoadsResult
            The dataset with the normalised loads of thesis Eqns 68-69.
        """
        n = sol.tables.n_steps
        theta = np.arange(n) * sol.tables.step
        dp = sol.outlet_pressure - sol.inlet_pressure
        ra, rf = np.array(pair.tip_radius), np.array(pair.root_radius)
        scale = 2 * ra * dp * pair.facewidth                        # thesis Eqn 68
        t_scale = pair.facewidth * dp * (ra ** 2 - rf ** 2) / 2     # thesis Eqn 69
        f = loads["force"]
        mag = np.hypot(f[..., 0], f[..., 1])
        ds = xr.Dataset(
            data_vars={
                "force": (("theta", "gear", "xy"), f, {"units": "N", "long_name":
                          "pressure force on each gear, pump frame"}),
                "torque": (("theta", "gear"), loads["torque"], {"units": "N m", "long_name":
                           "pressure torque about each gear centre, counter-clockwise +"}),
                "force_magnitude": (("theta", "gear"), mag, {"units": "N"}),
                "force_angle": (("theta", "gear"), np.arctan2(f[..., 1], f[..., 0]),
                                {"units": "rad", "long_name": "direction from the x axis"}),
                "normalised_force": (("theta", "gear", "xy"), f / scale[None, :, None],
                                     {"units": "1", "long_name":
                                      "F* = F / (2 r_a dP b), thesis Eqn 68"}),
                "normalised_torque": (("theta", "gear"), loads["torque"] / t_scale[None, :],
                                      {"units": "1", "long_name":
                                       "T* = T / (b dP (r_a^2 - r_f^2)/2), thesis Eqn 69"}),
                "axial_force": (("theta", "gear"), loads["axial_force"], {"units": "N",
                                "long_name": "axial pressure force (helical), z along the axis"}),
                "tilting_torque": (("theta", "gear", "xy"), loads["tilting_torque"],
                                   {"units": "N m", "long_name": "pressure tilting torque about "
                                                                  "the mid-face centre (helical)"}),
                "mesh_force": (("theta", "gear", "xy"), loads["mesh_force"], {"units": "N",
                               "long_name": "transverse mesh force on each gear, pump frame"}),
                "mesh_axial_force": (("theta", "gear"), loads["mesh_axial_force"],
                                     {"units": "N", "long_name": "axial mesh force (helical)"}),
                "net_axial_force": (("theta", "gear"), loads["net_axial_force"],
                                    {"units": "N", "long_name": "axial force, pressure + mesh"}),
                "net_tilting_torque": (("theta", "gear", "xy"), loads["net_tilting_torque"],
                                       {"units": "N m", "long_name": "tilting torque, pressure + "
                                                                      "mesh, mid-face centre"}),
            },
            coords={"theta": ("theta", theta, {"units": "rad"}), "gear": [1, 2],
                    "xy": ["x", "y"]},
            attrs={"method": loads["method"], "pump": pump.pump.name,
                   "pressure_difference_pa": dp, "facewidth_m": pair.facewidth,
                   "conventions": "x along the line of centres (O1 -> O2), y towards the inlet"},
        )
        return cls(ds)

    def _summary(self) -> dict:
        ds = self.dataset
        f = ds["force"].values
        t = ds["torque"].values
        mag = ds["force_magnitude"].values
        return {
            "method": ds.attrs["method"],
            "mean_force_n": f.mean(axis=0).tolist(),
            "mean_torque_nm": t.mean(axis=0).tolist(),
            "max_force_magnitude_n": mag.max(axis=0).tolist(),
            "force_magnitude_ripple_n": np.ptp(mag, axis=0).tolist(),
            "torque_ripple_nm": np.ptp(t, axis=0).tolist(),
            "mean_normalised_force": ds["normalised_force"].values.mean(axis=0).tolist(),
            "mean_normalised_torque": ds["normalised_torque"].values.mean(axis=0).tolist(),
            "mean_axial_force_n": ds["axial_force"].values.mean(axis=0).tolist(),
            "mean_tilting_torque_nm": ds["tilting_torque"].values.mean(axis=0).tolist(),
            "mean_mesh_force_n": ds["mesh_force"].values.mean(axis=0).tolist(),
            "mean_mesh_axial_force_n": ds["mesh_axial_force"].values.mean(axis=0).tolist(),
            "mean_net_axial_force_n": ds["net_axial_force"].values.mean(axis=0).tolist(),
            "mean_net_tilting_torque_nm": ds["net_tilting_torque"].values.mean(axis=0).tolist(),
            "mean_force_angle_deg": np.degrees(np.arctan2(f.mean(0)[:, 1], f.mean(0)[:, 0])).tolist(),
        }

    def plot_files(self, path, others=()) -> list:
        """Write the figure to ``path`` atomically, other methods' results dashed and dotted.

        Parameters
        ----------
        path : str or Path
            Target file; its suffix picks the format.
        others : tuple of LoadsResult
            Results of other methods drawn with the same axes.

        Returns
        -------
        list of Path
            ``[path]``.
        """
        from gearpump.plotting import save_figure

        return [save_figure(self._figure(others=others), path)]

    def _draw(self, ax, **kw) -> None:
        """|F| of both gears over one mesh cycle."""
        ds = self.dataset
        deg = np.degrees(ds["theta"].values)
        for g in (0, 1):
            ax.plot(deg, ds["force_magnitude"].values[:, g], label=f"gear {g + 1}, "
                    f"{ds.attrs['method']}", **kw)
        ax.set_xlabel("driving-gear angle over one mesh cycle [deg]")
        ax.set_ylabel("|F| [N]")
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)

    def _figure(self, others=()):
        """Draw force magnitude, direction and torque against the angle.

        ``others`` (other methods' results) are drawn dashed and dotted.
        """
        from gearpump.plotting import new_figure

        fig, axes = new_figure(3, 1, figsize=(8, 9), sharex=True)
        for result, style in ((self, "-"),) + tuple(zip(others, ("--", ":"))):
            ds = result.dataset
            deg = np.degrees(ds["theta"].values)
            for g in (0, 1):
                label = f"gear {g + 1}, {ds.attrs['method']}"
                axes[0].plot(deg, ds["force_magnitude"].values[:, g], style, label=label)
                axes[1].plot(deg, np.degrees(ds["force_angle"].values[:, g]), style, label=label)
                axes[2].plot(deg, ds["torque"].values[:, g], style, label=label)
        axes[0].set_ylabel("|F| [N]")
        axes[1].set_ylabel("force direction [deg]")
        axes[2].set_ylabel("torque [N m]")
        axes[2].set_xlabel("driving-gear angle over one mesh cycle [deg]")
        for ax in axes:
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
        fig.suptitle(f"{self.dataset.attrs['pump']}: pressure loads")
        fig.tight_layout()
        return fig
