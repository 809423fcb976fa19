"""Results of the Chapter 2 dynamic model: modal analysis and speed x pressure sweeps.

Each saves itself (NetCDF/JSON, atomically), loads and draws its own figures.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from gearpump.results.io import write_text_atomic
from gearpump.results.protocol import DatasetResult, Result

DOF_LABELS = ("x1", "y1", "theta1", "x2", "y2", "theta2")


@dataclass(frozen=True)
class ModalResult(Result):
    """Natural frequencies, mode shapes and mesh participation (``gearpump modal``).

    The modes of the 6-DOF model linearised about drive-side contact (thesis §2.4.1, Eqns
    4-6, 20-21; :func:`gearpump.dynamics.linear.modal_analysis`) and its Campbell diagram.

    Parameters
    ----------
    pump_name : str
        Name of the pump.
    frequencies : ndarray, shape (6,)
        Natural frequencies [Hz], ascending.
    shapes : ndarray, shape (6, 6)
        Mode shapes, one per column [m, m, rad, m, m, rad], largest arc-length component 1.
    participation : ndarray, shape (6,)
        Share of mesh strain energy per mode [-].
    load_angles : tuple of float
        Static bearing-load angles [rad].
    speed : float
        Driving-gear speed of the analysis [rad/s].
    teeth : tuple of int
        Numbers of teeth [-].
    campbell_speeds_rpm : ndarray
        Speeds of the Campbell diagram [rpm].
    campbell_frequencies : ndarray, shape (n_speeds, 6)
        Natural frequencies at those speeds [Hz].
    base_radii : tuple of float
        Base radii [m], to draw rotations as arc lengths.
    flags : dict, optional
        ``{"complex": bool, "non_positive": bool}`` about the eigenvalues.
    """

    pump_name: str
    frequencies: np.ndarray      # [Hz], ascending
    shapes: np.ndarray           # (6 dof, 6 modes), max |.| = 1
    participation: np.ndarray    # mesh strain-energy share [-]
    load_angles: tuple           # [rad]
    speed: float                 # [rad/s]
    teeth: tuple
    campbell_speeds_rpm: np.ndarray
    campbell_frequencies: np.ndarray  # (n_speeds, 6) [Hz]
    base_radii: tuple = (1.0, 1.0)    # [m], to draw rotations as arc lengths
    flags: dict = None                # complex / non-positive eigenvalues

    def _summary(self) -> dict:
        return {
            "pump": self.pump_name,
            "natural_frequencies_hz": self.frequencies.tolist(),
            "mode_shapes": {"dof": list(DOF_LABELS), "dof_units": ["m", "m", "rad", "m", "m", "rad"],
                            "modes": self.shapes.T.tolist()},
            "mesh_participation": self.participation.tolist(),
            "bearing_load_angle_deg": [float(np.degrees(a)) for a in self.load_angles],
            "speed_rad_per_s": self.speed,
            "complex_eigenvalues": bool((self.flags or {}).get("complex", False)),
            "non_positive_eigenvalues": bool((self.flags or {}).get("non_positive", False)),
        }

    def save_json(self, path) -> Path:
        """Write the summary alone as JSON (the demo's ``ch2_modal.json``).

        Parameters
        ----------
        path : str or Path
            Target file.

        Returns
        -------
        Path
            ``path``.
        """
        return write_text_atomic(path, json.dumps(self.summary(), indent=2) + "\n")

    def _dataset(self) -> xr.Dataset:
        return xr.Dataset(
            {"natural_frequency": ("mode", self.frequencies, {"units": "Hz"}),
             "mode_shape": (("dof", "mode"), self.shapes, {"units": "1", "long_name": "normalised"}),
             "mesh_participation": ("mode", self.participation, {"units": "1"}),
             "campbell_frequency": (("speed", "mode"), self.campbell_frequencies, {"units": "Hz"})},
            coords={"mode": np.arange(1, 7), "dof": list(DOF_LABELS),
                    "speed": ("speed", self.campbell_speeds_rpm, {"units": "rpm"})},
            attrs={"pump": self.pump_name, "teeth": list(self.teeth),
                   "base_radius_m": list(self.base_radii),
                   "bearing_load_angle_rad": list(self.load_angles),
                   "speed_rad_per_s": self.speed,
                   "complex_eigenvalues": int((self.flags or {}).get("complex", False)),
                   "non_positive_eigenvalues": int((self.flags or {}).get("non_positive", False))})

    @classmethod
    def _from_dataset(cls, ds: xr.Dataset, path) -> ModalResult:
        """Rebuild the modal result from its saved dataset (files of this version on)."""
        a = ds.attrs
        if "teeth" not in a:
            return super()._from_dataset(ds, path)
        return cls(pump_name=str(a["pump"]), frequencies=ds["natural_frequency"].values,
                   shapes=ds["mode_shape"].values, participation=ds["mesh_participation"].values,
                   load_angles=tuple(float(v) for v in np.atleast_1d(a["bearing_load_angle_rad"])),
                   speed=float(a["speed_rad_per_s"]),
                   teeth=tuple(int(v) for v in np.atleast_1d(a["teeth"])),
                   campbell_speeds_rpm=ds["speed"].values,
                   campbell_frequencies=ds["campbell_frequency"].values,
                   base_radii=tuple(float(v) for v in np.atleast_1d(a["base_radius_m"])),
                   flags={"complex": bool(a["complex_eigenvalues"]),
                          "non_positive": bool(a["non_positive_eigenvalues"])})

    def _figure(self, **kw):
        return self.plot_modes()

    def _draw(self, ax, **kw) -> None:
        self.plot_campbell(ax=ax, **kw)

    def plot_modes(self):
        """Draw the mode shapes of both gears (x normal to, y along the line of action).

        Returns
        -------
        matplotlib.figure.Figure
            One panel per mode.
        """
        from gearpump.plotting import new_figure

        fig, axes = new_figure(2, 3, figsize=(12, 7))
        t = np.linspace(0, 2 * np.pi, 181)
        r1, r2 = self.base_radii
        for i, ax in enumerate(axes.flat):
            phi = self.shapes[:, i] * np.array([1, 1, r1, 1, 1, r2])  # rotations as arc lengths
            phi = phi / np.max(np.abs(phi))
            for g, cx in ((0, -1.1), (1, 1.1)):
                x, y, th = phi[3 * g: 3 * g + 3]
                s = 0.35
                ax.plot(cx + np.cos(t), np.sin(t), ":", color="grey", lw=0.8)
                ax.plot(cx + s * x + np.cos(t), s * y + np.sin(t), color=("tab:blue", "tab:orange")[g])
                ang = np.pi / 2 + s * th * (1 if g == 0 else -1)
                ax.plot([cx + s * x, cx + s * x + np.cos(ang)], [s * y, s * y + np.sin(ang)],
                        color=("tab:blue", "tab:orange")[g])
            ax.set_title(f"mode {i + 1}: {self.frequencies[i]:.0f} Hz, "
                         f"mesh share {self.participation[i]:.2f}", fontsize=9)
            ax.set_aspect("equal")
            ax.axis("off")
        fig.suptitle(f"{self.pump_name}: mode shapes (x normal to, y along the line of action)")
        fig.tight_layout()
        return fig

    def plot_campbell(self, harmonics=5, ax=None):
        """Draw the Campbell diagram: mesh harmonics 1..``harmonics`` against the natural frequencies.

        Parameters
        ----------
        harmonics : int
            Mesh-frequency harmonics drawn, :math:`h z_1 n / 60` [Hz] for :math:`h = 1..H`.
        ax : matplotlib.axes.Axes, optional
            Axes to draw on; a new figure when omitted.

        Returns
        -------
        matplotlib.figure.Figure
            The figure drawn on.
        """
        from gearpump.plotting import figure_for

        fig, ax = figure_for(ax, figsize=(8, 5.5))
        n = self.campbell_speeds_rpm
        for m in range(6):
            ax.plot(n, self.campbell_frequencies[:, m], color="k", lw=1)
            ax.annotate(f"mode {m + 1}", (n[-1], self.campbell_frequencies[-1, m]), fontsize=7)
        fmesh = self.teeth[0] * n / 60.0
        for h in range(1, harmonics + 1):
            ax.plot(n, h * fmesh, "--", lw=0.8, label=f"{h} x mesh")
            for m in range(6):
                diff = h * fmesh - self.campbell_frequencies[:, m]
                idx = np.nonzero(np.sign(diff[:-1]) != np.sign(diff[1:]))[0]
                for i in idx:
                    f0 = diff[i] / (diff[i] - diff[i + 1])
                    speed = n[i] + f0 * (n[i + 1] - n[i])
                    ax.plot(speed, h * self.teeth[0] * speed / 60, "o", color="crimson", ms=4)
        ax.set_yscale("log")
        ax.set_xlabel("driving-gear speed [rpm]")
        ax.set_ylabel("frequency [Hz]")
        ax.set_title("Campbell diagram: mesh harmonics crossing the natural frequencies")
        ax.legend(fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
        return fig


class SweepResult(DatasetResult):
    """Forced response over speed x outlet pressure (xarray Dataset, units in attrs).

    Variables on the (``outlet_pressure`` [Pa], ``speed`` [rpm]) grid: ``mesh_force_rms``
    (true RMS of harmonics 1-5, thesis Eqn 22 with the root) and ``mesh_force_mean`` [N],
    the dynamic transmission error RMS [m], bearing-force RMS and mean [N], the contact-loss
    and back-contact fractions [-], the convergence flag [-], natural frequencies [Hz].

    Parameters
    ----------
    dataset : xarray.Dataset
        The result's data (SI except the speed, in rpm; units in ``attrs``).
    """

    def __init__(self, dataset: xr.Dataset):
        self.dataset = dataset

    def _summary(self) -> dict:
        ds = self.dataset
        rpm = 2 * np.pi / 60
        return {
            "pump": ds.attrs["pump"],
            "trapped_pressure": ds.attrs["trapped_pressure"],
            "speeds_rpm": ds["speed"].values.tolist(),
            "speeds_rad_per_s": (ds["speed"].values * rpm).tolist(),
            "outlet_pressures_pa": ds["outlet_pressure"].values.tolist(),
            "mesh_force_rms_n": ds["mesh_force_rms"].values.tolist(),
            "bearing_force_rms_n": ds["bearing_force_rms"].values.tolist(),
            "bearing_force_rms_dims": ["outlet_pressure", "speed", "gear", "direction (LOA, OLOA)"],
            "dte_rms_m": ds["dte_rms"].values.tolist(),
            "contact_loss_points": int(np.sum(ds["contact_loss_fraction"].values > 0)),
            "converged_points": int(ds["converged"].values.sum()),
            "points": int(ds["converged"].size),
            "wall_time_s": float(ds.attrs["wall_time_s"]),
            "simulated_mesh_periods": int(ds["simulated_mesh_periods"].values.sum()),
        }

    def crossings(self, harmonics=5, pressure_index=0):
        """Return the speeds where harmonic h of the mesh frequency meets natural frequency m.

        Roots of :math:`h z_1 n/60 - f_m(n)` between grid speeds, by linear interpolation.

        Parameters
        ----------
        harmonics : int
            Mesh-frequency harmonics considered [-].
        pressure_index : int
            Index of the outlet pressure whose natural frequencies are used.

        Returns
        -------
        list of tuple
            ``(h, m, speed_rpm)`` for every crossing [-, -, rpm].
        """
        ds = self.dataset
        n = ds["speed"].values
        z1 = ds.attrs["teeth"][0]
        fn = ds["natural_frequencies"].values[pressure_index]
        out = []
        for h in range(1, harmonics + 1):
            diff = h * z1 * n[:, None] / 60.0 - fn
            for m in range(fn.shape[1]):
                idx = np.nonzero(np.sign(diff[:-1, m]) != np.sign(diff[1:, m]))[0]
                for i in idx:
                    f0 = diff[i, m] / (diff[i, m] - diff[i + 1, m])
                    out.append((h, m + 1, float(n[i] + f0 * (n[i + 1] - n[i]))))
        return out

    def _figure(self, **kw):
        return self.figures()[0]

    def _draw(self, ax, **kw) -> None:
        """Mesh-force RMS against speed, one line per outlet pressure (thesis Figs 9/13)."""
        ds = self.dataset
        n = ds["speed"].values
        for i, p in enumerate(ds["outlet_pressure"].values):
            ax.plot(n, ds["mesh_force_rms"].values[i], label=f"{p / 1e5:.3g} bar")
        ymax = float(np.nanmax(ds["mesh_force_rms"].values))
        for h, m, speed in self.crossings():
            ax.axvline(speed, color="grey", lw=0.5, ls=":")
            ax.annotate(f"{h}h/n{m}", (speed, ymax), rotation=90, fontsize=6, va="top")
        ax.set_xlabel("speed [rpm]")
        ax.set_ylabel("mesh force RMS (harmonics 1-5) [N]")
        ax.set_title(f"{ds.attrs['pump']}: trapped pressure {ds.attrs['trapped_pressure']}")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)

    def figures(self) -> list:
        """Draw figures like thesis Figs 9/13 (mesh force) and 10/14 (bearing forces).

        Returns
        -------
        list of matplotlib.figure.Figure
            Mesh-force and bearing-force RMS against speed, one line per outlet pressure.
        """
        from gearpump.plotting import new_figure

        ds = self.dataset
        n = ds["speed"].values
        fig, ax = new_figure(figsize=(8, 5))
        self._draw(ax)
        figs = [fig]
        fig, axes = new_figure(2, 2, figsize=(10, 7), sharex=True)
        for g in range(2):
            for d, name in enumerate(("LOA", "OLOA")):
                ax = axes[g, d]
                for i, p in enumerate(ds["outlet_pressure"].values):
                    ax.plot(n, ds["bearing_force_rms"].values[i, :, g, d], label=f"{p / 1e5:.3g} bar")
                ax.set_title(f"gear {g + 1}, {name}", fontsize=9)
                ax.grid(True, alpha=0.3)
        axes[1, 0].set_xlabel("speed [rpm]")
        axes[1, 1].set_xlabel("speed [rpm]")
        axes[0, 0].set_ylabel("bearing force RMS [N]")
        axes[1, 0].set_ylabel("bearing force RMS [N]")
        axes[0, 0].legend(fontsize=8)
        fig.tight_layout()
        figs.append(fig)
        return figs


def plot_trap_comparison(sweeps: dict, pressure_index: int = 0):
    """Draw mesh-force and LOA bearing-force RMS against speed for several trapped-pressure cases.

    Like thesis Figs 13-14.

    Parameters
    ----------
    sweeps : dict of SweepResult
        Case name -> sweep.
    pressure_index : int
        Index of the outlet pressure drawn.

    Returns
    -------
    matplotlib.figure.Figure
        Three panels: mesh force [N], bearing force of gear 1 and of gear 2 [N].
    """
    from gearpump.plotting import new_figure

    fig, axes = new_figure(1, 3, figsize=(13, 4.2))
    for name, sweep in sweeps.items():
        ds = sweep.dataset
        n = ds["speed"].values
        axes[0].plot(n, ds["mesh_force_rms"].values[pressure_index], label=name)
        for g in range(2):
            axes[1 + g].plot(n, ds["bearing_force_rms"].values[pressure_index, :, g, 0], label=name)
    p = next(iter(sweeps.values())).dataset["outlet_pressure"].values[pressure_index]
    axes[0].set_title(f"mesh force, P_out = {p / 1e5:.4g} bar (abs)", fontsize=9)
    axes[1].set_title("gear 1 bearing, LOA", fontsize=9)
    axes[2].set_title("gear 2 bearing, LOA", fontsize=9)
    for ax in axes:
        ax.set_xlabel("speed [rpm]")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("RMS of harmonics 1-5 [N]")
    axes[0].legend(title="trapped pressure", fontsize=8)
    fig.tight_layout()
    return fig
