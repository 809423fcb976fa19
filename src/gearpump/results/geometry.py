"""Result of the geometry analysis: the gear pair, its kinematics and the warnings.

Saves itself as NetCDF (the kinematics Dataset with the pair's scalars in ``attrs``) and as
JSON, and draws the two figures of ``gearpump geometry --plot``.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import xarray as xr

from gearpump.results.io import write_text_atomic
from gearpump.results.kinematics import KinematicsResult
from gearpump.results.protocol import Result

#: JSON keys that ``gearpump geometry --json`` always prints (public interface, issue #2)
REQUIRED_JSON_KEYS = (
    "pitch_radius_m", "base_radius_m", "tip_radius_m", "root_radius_m",
    "operating_pitch_radius_m", "center_distance_m", "operating_pressure_angle_deg",
    "transverse_contact_ratio", "overlap_ratio", "base_pitch_m", "displacement_m3_per_rev",
    "displacement_closed_form_m3_per_rev", "flow_irregularity", "trapped_volume_min_m3",
    "trapped_volume_max_m3",
)


@dataclass(frozen=True)
class GeometryResult(Result):
    """Gear pair, kinematics and warnings of one pump (``gearpump geometry``).

    Parameters
    ----------
    pump : PumpInput
        The validated pump (SI).
    pair : GearPair
        The gear pair built from it (lengths [m], angles [rad]).
    kinematics : KinematicsResult
        Volumes [m^3], flows [m^3/s] and trapped volume [m^3] over a revolution.
    warnings : tuple of str
        Legal but suspicious values, one sentence each (undercut, a stated displacement that
        disagrees, a low contact ratio, zero backlash, a low overlap ratio).
    """

    pump: object
    pair: object
    kinematics: KinematicsResult
    warnings: tuple[str, ...]

    def _summary(self) -> dict:
        out = {"pump": self.pump.pump.name, "source": self.pump.source}
        out.update(self.pair.to_dict())
        out.update(self.kinematics.summary())
        out["bore_radius_m"] = [self.pair.tip_radius[i] + self.pump.casing.radial_clearance[i]
                                for i in range(2)]
        out["warnings"] = list(self.warnings)
        return out

    def to_json(self) -> str:
        """Return the summary as indented JSON text.

        Returns
        -------
        str
            :meth:`summary` as JSON (SI units in the key names).
        """
        return json.dumps(self.summary(), indent=2)

    def _dataset(self) -> xr.Dataset:
        ds = self.kinematics.dataset.copy()
        for k, v in self.pair.to_dict().items():
            if isinstance(v, dict):
                continue
            if isinstance(v, list) and any(isinstance(b, bool) for b in v):
                v = [int(b) for b in v]  # NetCDF attributes hold no booleans
            ds.attrs[k] = v
        ds.attrs["pump"] = self.pump.pump.name
        return ds

    def save_json(self, path) -> Path:
        """Write the summary as JSON atomically.

        Parameters
        ----------
        path : str or Path
            Target file.

        Returns
        -------
        Path
            ``path``.
        """
        return write_text_atomic(path, self.to_json() + "\n")

    @staticmethod
    def load_dataset(path) -> xr.Dataset:
        """Read a saved NetCDF dataset into memory.

        Parameters
        ----------
        path : str or Path
            A NetCDF file written by :meth:`save`.

        Returns
        -------
        xarray.Dataset
            The data (SI, units in each variable's ``attrs``).
        """
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            return ds.load()

    def plot_files(self, path) -> list[Path]:
        """Write the gear-pair drawing to ``path`` and the kinematics figure beside it.

        The second file is ``<stem>_kinematics<suffix>``.

        Parameters
        ----------
        path : str or Path
            Target file; its suffix picks the format.

        Returns
        -------
        list of Path
            The files written.
        """
        from gearpump.plotting import save_figure

        path = Path(path)
        second = path.with_name(path.stem + "_kinematics" + path.suffix)
        return [save_figure(self._figure(), path), save_figure(self.kinematics.plot(), second)]

    def _draw(self, ax, theta1: float = 0.0, **kw) -> None:
        """Draw the gear pair at driving-gear angle ``theta1`` [rad].

        A loaded result draws the kinematic flow instead, since a file holds no gear outlines.
        """
        from gearpump.plotting.gear_pair import plot_gear_pair

        if self._stored_dataset is not None:
            KinematicsResult(self._stored_dataset)._draw(ax, **kw)
            return
        plot_gear_pair(self.pair, theta1=theta1, bore_clearance=self.pump.casing.radial_clearance,
                       ax=ax)

    def _figure(self, **kw):
        from gearpump.plotting import new_figure

        fig, ax = new_figure(figsize=(9, 6))
        self._draw(ax, **kw)
        return fig
