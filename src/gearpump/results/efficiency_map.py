r"""Efficiency map of a pump (``gearpump map``), with catalogue-style figures.

η_v, η_hm, η_t and the shaft torque over speed x outlet pressure (x viscosity). The
efficiencies are those of ISO 4409: the volumetric efficiency
:math:`\eta_v = Q_e/(V_i n)` (derived displacement :math:`V_i` of ISO 8426, as the LP
summary defines it), the hydro-mechanical efficiency
:math:`\eta_{hm} = V_i\,\Delta p/(2\pi T)` and the overall efficiency
:math:`\eta_t = \eta_v\,\eta_{hm}` (the thesis' :math:`\eta_{HM}` of Eqn 38,
:math:`T_d^{tot} = T_{shaft}(1 - \eta_{HM})`); the study that computes them is
:mod:`gearpump.studies.efficiency`.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from gearpump.results.protocol import DatasetResult

#: keys of ``gearpump map --json`` (issue 11 item 6; extend, never rename)
MAP_JSON_KEYS = ("speeds_rpm", "outlet_pressures_pa", "volumetric_efficiency",
                 "hydromechanical_efficiency", "overall_efficiency", "shaft_torque_nm",
                 "wall_time_s")

_VARIABLES = {
    "volumetric_efficiency": ("1", "volumetric efficiency eta_v (as the LP summary defines it)"),
    "hydromechanical_efficiency": ("1", "hydro-mechanical efficiency eta_hm (ISO 4409)"),
    "overall_efficiency": ("1", "overall efficiency eta_t = eta_v eta_hm"),
    "shaft_torque_nm": ("N m", "driving-shaft torque"),
    "mean_outlet_flow_m3_s": ("m^3/s", "mean delivery flow"),
    "torque_pressure_nm": ("N m", "shaft torque budget: pressure (CM loads)"),
    "torque_tip_shear_nm": ("N m", "shaft torque budget: tip-land shear"),
    "torque_face_shear_nm": ("N m", "shaft torque budget: lateral-face shear"),
    "torque_bearings_nm": ("N m", "shaft torque budget: journal-bearing friction"),
    "torque_mesh_friction_nm": ("N m", "shaft torque budget: mesh friction"),
    "torque_drag_nm": ("N m", "shaft torque budget: Chapter 2 empirical drag"),
}


class EfficiencyMapResult(DatasetResult):
    """Efficiency map: variables on (speed, outlet_pressure[, viscosity]).

    The coordinates are the speed [rpm], the absolute outlet pressure [Pa] and, for a 3-D
    map, the dynamic viscosity [Pa s]; the variables are those of ``_VARIABLES`` (units in
    their ``attrs``), the attributes the pump's name, the inlet pressure [Pa], the angular
    step [rad], the wall time [s] and the number of points [-].

    Parameters
    ----------
    dataset : xarray.Dataset
        The map (see :meth:`build`).
    """

    @classmethod
    def build(cls, pump, speeds_rpm, outlet_pressures, viscosities, points, wall_time):
        """Assemble the map from its points, speed-major.

        Parameters
        ----------
        pump : PumpInput
            The validated pump (its name, inlet pressure and angular step go to ``attrs``).
        speeds_rpm : ndarray
            Speeds (ns,) [rpm].
        outlet_pressures : ndarray
            Absolute outlet pressures (np,) [Pa].
        viscosities : ndarray or None
            Dynamic viscosities (nv,) [Pa s] of a 3-D map; None for a 2-D map.
        points : list of dict
            One dict per point, speed-major (then pressure, then viscosity), with every key
            of ``_VARIABLES`` (SI values in the units listed there: [-], [N m], [m^3/s]).
        wall_time : float
            Wall time of the whole map [s].

        Returns
        -------
        EfficiencyMapResult
            The map on (speed, outlet_pressure[, viscosity]).
        """
        dims = ("speed", "outlet_pressure") + (() if viscosities is None else ("viscosity",))
        shape = (len(speeds_rpm), len(outlet_pressures)) + (
            () if viscosities is None else (len(viscosities),))
        data = {name: (dims, np.array([p[name] for p in points], dtype=float).reshape(shape),
                       {"units": units, "long_name": text})
                for name, (units, text) in _VARIABLES.items()}
        coords = {"speed": ("speed", speeds_rpm, {"units": "rpm"}),
                  "outlet_pressure": ("outlet_pressure", outlet_pressures,
                                      {"units": "Pa", "long_name": "absolute outlet pressure"})}
        if viscosities is not None:
            coords["viscosity"] = ("viscosity", viscosities, {"units": "Pa s"})
        attrs = {"pump": pump.pump.name, "inlet_pressure_pa": pump.operating.inlet_pressure,
                 "angular_step_rad": pump.kinematics.angular_step, "wall_time_s": float(wall_time),
                 "points": int(len(points))}
        return cls(xr.Dataset(data, coords=coords, attrs=attrs))

    def _summary(self) -> dict:
        ds = self.dataset
        out = {"speeds_rpm": [float(v) for v in ds["speed"].values],
               "outlet_pressures_pa": [float(v) for v in ds["outlet_pressure"].values]}
        for key in MAP_JSON_KEYS[2:-1]:
            out[key] = ds[key].values.tolist()
        out["wall_time_s"] = float(ds.attrs["wall_time_s"])
        if "viscosity" in ds.coords:
            out["viscosities_pa_s"] = [float(v) for v in ds["viscosity"].values]
        out["inlet_pressure_pa"] = float(ds.attrs["inlet_pressure_pa"])
        out["torque_budget_nm"] = {k[len("torque_"):-len("_nm")]: ds[k].values.tolist()
                                   for k in _VARIABLES if k.startswith("torque_")}
        return out

    def _grid(self, name):
        """(speed, pressure) values of ``name``, at the first viscosity of a 3-D map."""
        values = self.dataset[name].values
        return values if values.ndim == 2 else values[..., 0]

    def _draw(self, ax, **kw) -> None:
        """Contours of the overall efficiency over speed x pressure difference (catalogue)."""
        ds = self.dataset
        speeds = ds["speed"].values
        dp_bar = (ds["outlet_pressure"].values - ds.attrs["inlet_pressure_pa"]) / 1e5
        eta = self._grid("overall_efficiency")
        if len(speeds) >= 2 and len(dp_bar) >= 2:
            cs = ax.contourf(speeds, dp_bar, eta.T, levels=12, cmap="viridis", **kw)
            ax.contour(speeds, dp_bar, eta.T, levels=cs.levels, colors="k", linewidths=0.4)
            ax.figure.colorbar(cs, ax=ax, label="overall efficiency η_t [-]")
        else:
            ax.scatter(np.repeat(speeds, len(dp_bar)), np.tile(dp_bar, len(speeds)), c=eta.ravel())
        ax.set_xlabel("speed [rpm]")
        ax.set_ylabel("pressure difference [bar]")
        ax.set_title(f"{ds.attrs['pump']}: overall efficiency")

    def _figure(self, **kw):
        """η_t contours, η_v against pressure per speed, and η_hm against pressure."""
        from gearpump.plotting import new_figure

        ds = self.dataset
        fig, axes = new_figure(1, 3, figsize=(15, 4.6))
        self._draw(axes[0], **kw)
        dp_bar = (ds["outlet_pressure"].values - ds.attrs["inlet_pressure_pa"]) / 1e5
        for ax, name, label in ((axes[1], "volumetric_efficiency", "volumetric efficiency η_v [-]"),
                                (axes[2], "hydromechanical_efficiency",
                                 "hydro-mechanical efficiency η_hm [-]")):
            grid = self._grid(name)
            for i, n in enumerate(ds["speed"].values):
                ax.plot(dp_bar, grid[i], "o-", ms=3, label=f"{n:.0f} rpm")
            ax.set_xlabel("pressure difference [bar]")
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7, ncol=2)
        fig.tight_layout()
        return fig

    def plot_files(self, path) -> list:
        """Write :meth:`plot`'s figure to ``path`` (atomically).

        Parameters
        ----------
        path : str or Path
            The image file; its suffix picks the format.

        Returns
        -------
        list of Path
            ``[path]``, the file written.
        """
        from gearpump.plotting import save_figure

        return [save_figure(self.plot(), path)]


__all__ = ["MAP_JSON_KEYS", "EfficiencyMapResult"]
