"""Geometry and kinematics of one pump file: the ``check`` and ``geometry`` analyses.

Chains config -> geometry -> kinematics and collects the warnings a user should see.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from gearpump.config.schema import GearsInput, PumpInput
from gearpump.geometry.gear_pair import GearPair
from gearpump.kinematics.analysis import analyse_kinematics
from gearpump.kinematics.closed_form import (
    displacement_closed_form,
    flow_irregularity_closed_form,
)
from gearpump.results.geometry import GeometryResult
from gearpump.studies.inputs import PUMP_KEYS, edge_keys, gear_pair

#: relative disagreement [-] above which a stated displacement is flagged
DISPLACEMENT_WARNING_TOLERANCE = 0.01


def gear_pair_from_input(gears: GearsInput) -> GearPair:
    """Build the :class:`GearPair` of a validated ``[gears]`` section.

    Refusals name ``gears.*`` (:func:`gearpump.studies.inputs.gear_pair`).

    Parameters
    ----------
    gears : GearsInput
        A validated ``[gears]`` section.

    Returns
    -------
    GearPair
        The derived, checked geometry.
    """
    return gear_pair(gears)


@dataclass(frozen=True)
class CheckReport:
    """What ``gearpump check`` reports: the pair, fast derived numbers and warnings.

    Attributes
    ----------
    pump : PumpInput
        The validated pump file.
    pair : GearPair
        Its gear pair.
    displacement_closed_form : float
        Displacement [m^3/rev] from the closed form.
    flow_irregularity_closed_form : float
        Flow irregularity [-] from the closed form.
    warnings : tuple of str
        Legal but suspicious values, one sentence each.
    """

    pump: PumpInput
    pair: GearPair
    displacement_closed_form: float
    flow_irregularity_closed_form: float
    warnings: tuple[str, ...] = field(default_factory=tuple)

    def to_dict(self) -> dict:
        """Return a plain-SI summary (the CLI JSON output).

        Returns
        -------
        dict
            The pump's name and source, :meth:`GearPair.to_dict`, the closed-form displacement
            [m^3/rev] and flow irregularity [-], the bore radii [m] and the warnings.
        """
        out = {"pump": self.pump.pump.name, "source": self.pump.source}
        out.update(self.pair.to_dict())
        out["displacement_closed_form_m3_per_rev"] = self.displacement_closed_form
        out["flow_irregularity_closed_form"] = self.flow_irregularity_closed_form
        out["bore_radius_m"] = [self.pair.tip_radius[i] + self.pump.casing.radial_clearance[i]
                                for i in range(2)]
        out["warnings"] = list(self.warnings)
        return out


def collect_warnings(pump: PumpInput, pair: GearPair, displacement: float) -> list[str]:
    """Return the legal but suspicious values of a pump, one sentence each.

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    pair : GearPair
        Its gear pair.
    displacement : float
        Displacement [m^3/rev] from the geometry.

    Returns
    -------
    list of str
        The warnings.
    """
    warnings = pair.undercut_warnings()
    stated = pump.pump.stated_displacement
    if stated is not None:
        rel = stated / displacement - 1.0
        if abs(rel) > DISPLACEMENT_WARNING_TOLERANCE:
            warnings.append(
                f"pump.stated_displacement = {stated * 1e6:.4g} cm^3/rev disagrees with the "
                f"displacement from the geometry, {displacement * 1e6:.4f} cm^3/rev "
                f"({rel * 100:+.1f} %); gearpump uses the geometry")
    for i in range(2):
        if pair.tip_thickness[i] < 0.2 * pair.normal_module:
            warnings.append(
                f"gear {i + 1}: tooth thickness at the tip {pair.tip_thickness[i] * 1e3:.3f} mm is "
                f"below 0.2 m_n ({0.2 * pair.normal_module * 1e3:.3f} mm): nearly pointed teeth")
    if pair.transverse_contact_ratio < 1.1:
        warnings.append(f"transverse contact ratio {pair.transverse_contact_ratio:.4f} is below "
                        f"1.1: little margin for the sealing of the mesh")
    if pair.normal_backlash == 0.0:
        warnings.append("zero backlash (tight mesh): the kinematics is taken as the limit of "
                        "vanishing backlash (single-flank contact)")
    if pair.helix_angle > 0 and pair.overlap_ratio < 1.0:
        warnings.append(f"helical pair with overlap ratio {pair.overlap_ratio:.3f} < 1")
    return warnings


@edge_keys(PUMP_KEYS)
def check_pump(pump: PumpInput) -> CheckReport:
    """Validate the geometry of a pump and report fast derived values.

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    Returns
    -------
    CheckReport
        The pair, the closed-form displacement and flow irregularity, and the warnings.

    Raises
    ------
    InputError
        When the geometry cannot work; the field is a pump-file key.
    """
    pair = gear_pair_from_input(pump.gears)
    disp = displacement_closed_form(pair)
    irr = flow_irregularity_closed_form(pair, axial_slices=pump.kinematics.axial_slices)
    return CheckReport(pump=pump, pair=pair, displacement_closed_form=disp,
                       flow_irregularity_closed_form=irr,
                       warnings=tuple(collect_warnings(pump, pair, disp)))


@edge_keys(PUMP_KEYS)
def run_geometry(pump: PumpInput, progress: bool = False) -> GeometryResult:
    """Run the full geometry and kinematics analysis of a pump at its ``[kinematics]`` settings.

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    progress : bool
        Show a progress bar.

    Returns
    -------
    GeometryResult
        The pair, the kinematics and the warnings.
    """
    report = check_pump(pump)
    ks = pump.kinematics
    kin = analyse_kinematics(report.pair, speed=pump.operating.speed,
                             angular_step=ks.angular_step, axial_slices=ks.axial_slices,
                             flank_points=ks.flank_points, progress=progress)
    rel = (kin.dataset.attrs["displacement_m3_per_rev"]
           / kin.dataset.attrs["displacement_closed_form_m3_per_rev"] - 1.0)
    warnings = list(report.warnings)
    if abs(rel) > 0.005:
        warnings.append(f"numerical and closed-form displacement differ by {rel * 100:.3f} %")
    return GeometryResult(pump=pump, pair=report.pair, kinematics=kin,
                          warnings=tuple(warnings))
