"""Gear-pair geometry against published worked examples and independent computations.

Published numbers carry 4-6 significant digits, so they are checked to half a unit of their
last digit. Agreement to 1e-6 relative and better is checked against independent routes:
scipy root finding instead of the package's Newton inverse, backlash measured on the polygon
outlines, base pitch measured between two generated flanks.
"""

import math

import numpy as np
import pytest
import shapely
from scipy.optimize import brentq
from shapely.geometry import LineString

from gearpump.errors import GeometryError, InputError
from gearpump.geometry import build_gear_pair
from gearpump.geometry.generation import generate_from_rack, rack_half_outline
from gearpump.geometry.outline import involute_flank, trochoid_fillet
from gearpump.studies.inputs import PUMP_KEYS

d2r = math.radians


def _inv(a):
    return math.tan(a) - a


# --------------------------------------------------------------------------- KHK spur example
# bolsover.com copy of the KHK "profile shifted spur gears" example (see docs/geometry.md)
KHK_SPUR = dict(teeth=(12, 24), normal_module=3e-3, normal_pressure_angle=d2r(20),
                facewidth=0.02, profile_shift=(0.6, 0.36), tip_diameter=(44.84e-3, 79.40e-3))


def test_khk_spur_published_values():
    g = build_gear_pair(**KHK_SPUR)
    assert math.degrees(g.operating_pressure_angle) == pytest.approx(26.0886, abs=5e-5)
    assert g.center_distance * 1e3 == pytest.approx(56.4999, abs=5e-5)
    assert [2e3 * r for r in g.pitch_radius] == pytest.approx([36.0, 72.0], abs=5e-4)
    assert [2e3 * r for r in g.base_radius] == pytest.approx([33.8289, 67.6579], abs=5e-5)
    assert [2e3 * r for r in g.operating_pitch_radius] == pytest.approx([37.6666, 75.3333], abs=5e-4)
    assert [2e3 * r for r in g.root_radius] == pytest.approx([32.100, 66.660], abs=5e-4)
    assert g.transverse_contact_ratio == pytest.approx(1.202, abs=5e-4)
    # centre-distance modification coefficient y = (a - a_ref)/m
    y = (g.center_distance - (g.pitch_radius[0] + g.pitch_radius[1])) / g.normal_module
    assert y == pytest.approx(0.83329, abs=5e-6)


def test_khk_spur_independent_root_finding():
    g = build_gear_pair(**KHK_SPUR)
    target = _inv(d2r(20)) + 2 * math.tan(d2r(20)) * (0.6 + 0.36) / 36
    aw = brentq(lambda a: _inv(a) - target, 0.1, 1.2, xtol=1e-15)
    a = 3e-3 * 36 / 2 * math.cos(d2r(20)) / math.cos(aw)
    assert g.operating_pressure_angle == pytest.approx(aw, rel=1e-12)
    assert g.center_distance == pytest.approx(a, rel=1e-12)
    # contact ratio from its definition with independently computed lengths
    rb = [r * math.cos(d2r(20)) for r in (18e-3, 36e-3)]
    ra = [22.42e-3, 39.70e-3]
    g_alpha = (math.sqrt(ra[0] ** 2 - rb[0] ** 2) + math.sqrt(ra[1] ** 2 - rb[1] ** 2)
               - a * math.sin(aw))
    assert g.transverse_contact_ratio == pytest.approx(g_alpha / (math.pi * 3e-3 * math.cos(d2r(20))),
                                                       rel=1e-12)


# ------------------------------------------------------------------------ KHK helical example
KHK_HELICAL = dict(teeth=(12, 60), normal_module=3e-3, normal_pressure_angle=d2r(20),
                   helix_angle=d2r(30), facewidth=20e-3, profile_shift=(0.09809, 0.0),
                   tip_diameter=(48.154e-3, 213.842e-3), center_distance=None)


def test_khk_helical_published_values():
    g = build_gear_pair(**KHK_HELICAL)
    assert g.transverse_module * 1e3 == pytest.approx(3.46410, abs=5e-6)
    assert math.degrees(g.transverse_pressure_angle) == pytest.approx(22.79588, abs=5e-6)
    assert math.degrees(g.operating_pressure_angle) == pytest.approx(23.1126, abs=5e-5)
    assert g.center_distance * 1e3 == pytest.approx(125.0, abs=5e-4)  # x rounded in source
    assert [2e3 * r for r in g.base_radius] == pytest.approx([38.322, 191.611], abs=5e-4)
    assert [2e3 * r for r in g.operating_pitch_radius] == pytest.approx([41.667, 208.333], abs=5e-4)
    assert g.overlap_ratio == pytest.approx(1.061, abs=5e-4)
    assert g.transverse_contact_ratio == pytest.approx(1.294, abs=5e-4)


def test_helical_transverse_relations_independent():
    g = build_gear_pair(**KHK_HELICAL)
    at = math.atan(math.tan(d2r(20)) / math.cos(d2r(30)))
    assert g.transverse_pressure_angle == pytest.approx(at, rel=1e-14)
    # sin(beta_b) = sin(beta) cos(alpha_n)
    assert math.sin(g.base_helix_angle) == pytest.approx(math.sin(d2r(30)) * math.cos(d2r(20)),
                                                         rel=1e-13)
    assert g.base_pitch == pytest.approx(math.pi * 3e-3 / math.cos(d2r(30)) * math.cos(at), rel=1e-14)


# -------------------------------------------------------------- machinecalcs.com examples
def test_contact_ratio_standard_pair():
    g = build_gear_pair(teeth=(20, 40), normal_module=2e-3, normal_pressure_angle=d2r(20),
                        facewidth=0.01)
    assert g.center_distance == pytest.approx(0.06, rel=1e-12)
    assert g.transverse_contact_ratio == pytest.approx(1.635, abs=5e-4)
    assert g.path_of_contact["length"] * 1e3 == pytest.approx(9.655, abs=5e-4)
    assert g.base_pitch * 1e3 == pytest.approx(5.904, abs=5e-4)


def test_shifted_pinion_thickness_and_centre_distance():
    g = build_gear_pair(teeth=(12, 36), normal_module=2e-3, normal_pressure_angle=d2r(20),
                        facewidth=0.01, profile_shift=(0.3, 0.0))
    assert g.reference_thickness[0] * 1e3 == pytest.approx(3.578, abs=5e-4)
    assert g.tip_thickness[0] * 1e3 == pytest.approx(0.871, abs=5e-4)
    assert math.degrees(g.operating_pressure_angle) == pytest.approx(21.787, abs=5e-4)
    assert g.center_distance * 1e3 == pytest.approx(48.575, abs=5e-4)


def test_undercut_limit_matches_published_minimum_shift():  # undercut flagged, not refused
    # x_min = 0.298 for z = 12 (straight rack flank ending at 1.0 m: h_f* = 1.25, rho* = 0.38)
    kw = dict(teeth=(12, 36), normal_module=2e-3, normal_pressure_angle=d2r(20), facewidth=0.01,
              root_fillet_coefficient=0.25 / (1 - math.sin(d2r(20))))
    assert not build_gear_pair(profile_shift=(0.299, 0.0), **kw).undercut[0]
    g = build_gear_pair(profile_shift=(0.297, 0.0), **kw)
    assert g.undercut == (True, False)
    assert g.undercut_free_profile_shift[0] == pytest.approx(0.29813, abs=5e-6)
    assert "x >= 0.2981" in g.undercut_warnings()[0]


# ------------------------------------------------------------------ thesis Table 1 (SEED-NOTES)
def test_table1_base_radius_from_geometry():
    g = build_gear_pair(teeth=(14, 14), normal_module=2.8e-3, normal_pressure_angle=d2r(25),
                        facewidth=0.04, root_fillet_coefficient=0.3)
    assert g.base_radius[0] * 1e3 == pytest.approx(17.76, abs=5e-3)


# ----------------------------------------------------------- generation: rack envelope
@pytest.mark.parametrize("beta", [0.0, 20.0])
def test_rack_generates_the_analytic_involute(beta):
    g = build_gear_pair(teeth=(13, 19), normal_module=2e-3, normal_pressure_angle=d2r(20),
                        helix_angle=d2r(beta), facewidth=0.02, profile_shift=(0.4, 0.1))
    xi, eta, nx, ny = rack_half_outline(g.normal_module, g.normal_pressure_angle, g.helix_angle,
                                        g.dedendum_coefficient, g.root_fillet_coefficient,
                                        flank_height=2.5e-3, n_flank=40)
    pts = generate_from_rack(g.pitch_radius[0], g.generating_profile_shift[0], g.normal_module,
                             xi, eta, nx, ny)
    rot = math.pi / 13 - math.pi / 2
    c, s = math.cos(rot), math.sin(rot)
    pts = pts @ np.array([[c, s], [-s, c]])
    flank = pts[-39:]
    r = np.hypot(flank[:, 0], flank[:, 1])
    ang = np.arctan2(flank[:, 1], flank[:, 0])
    np.testing.assert_allclose(ang, g.half_thickness_angle(0, r), atol=1e-13)


def test_trochoid_joins_involute_at_form_radius():
    g = build_gear_pair(teeth=(14, 14), normal_module=2.8e-3, normal_pressure_angle=d2r(25),
                        facewidth=0.04, root_fillet_coefficient=0.3)
    fillet = trochoid_fillet(g, 0)
    start = involute_flank(g, 0, [g.form_radius[0]])[0]
    assert np.hypot(*(fillet[0] - start)) < 1e-12
    assert np.hypot(*fillet[-1]) == pytest.approx(g.root_radius[0], rel=1e-12)
    assert math.atan2(fillet[-1][1], fillet[-1][0]) == pytest.approx(math.pi / 14, abs=1e-12)


def test_base_pitch_measured_between_generated_flanks():
    g = build_gear_pair(teeth=(17, 23), normal_module=1.5e-3, normal_pressure_angle=d2r(22),
                        facewidth=0.01, profile_shift=(0.2, 0.0))
    rb, ra, rf = g.base_radius[0], g.tip_radius[0], g.form_radius[0]
    radii = np.linspace(rf, ra, 4000)
    flank = involute_flank(g, 0, radii)
    pitch = 2 * math.pi / 17
    c, s = math.cos(-pitch), math.sin(-pitch)
    flanks = [LineString(flank), LineString(flank @ np.array([[c, s], [-s, c]]))]
    # the tangent to the base circle that meets tooth 0 near its tip meets tooth -1 one base
    # pitch closer to the tangency point (involute property, measured on the point sets)
    length0 = math.sqrt(ra ** 2 - rb ** 2) - 0.1 * g.base_pitch
    rho0 = math.hypot(rb, length0)
    phi = float(g.half_thickness_angle(0, rho0)) - math.atan(length0 / rb)
    t = np.array([rb * math.cos(phi), rb * math.sin(phi)])
    u = np.array([-math.sin(phi), math.cos(phi)])
    tangent = LineString([t, t + 2 * length0 * u])
    p0 = shapely.intersection(tangent, flanks[0])
    p1 = shapely.intersection(tangent, flanks[1])
    assert p0.geom_type == "Point" and p1.geom_type == "Point"
    assert p0.distance(p1) == pytest.approx(g.base_pitch, rel=1e-6)


# ------------------------------------------------------------- backlash and centre distance
def test_backlash_closed_form_inverts():
    kw = dict(teeth=(13, 21), normal_module=2e-3, normal_pressure_angle=d2r(20),
              helix_angle=d2r(12), facewidth=0.02, profile_shift=(0.3, -0.1))
    g = build_gear_pair(backlash=80e-6, **kw)
    assert g.normal_backlash == pytest.approx(80e-6, rel=1e-10)
    h = build_gear_pair(center_distance=g.center_distance, **kw)
    assert h.normal_backlash == pytest.approx(80e-6, rel=1e-8)
    # both given: teeth thinned, ISO j_bn = 2 * (2 delta m_n tan a_n) cos a_n
    t = build_gear_pair(center_distance=g.center_distance, backlash=120e-6, **kw)
    delta = 0.3 - t.generating_profile_shift[0]
    assert t.normal_backlash == pytest.approx(120e-6, rel=1e-10)
    assert 4 * delta * 2e-3 * math.sin(d2r(20)) == pytest.approx(40e-6, rel=1e-10)


def test_tight_mesh_is_default_and_smaller_distance_is_refused():
    kw = dict(teeth=(14, 14), normal_module=2.8e-3, normal_pressure_angle=d2r(25),
              facewidth=0.04, root_fillet_coefficient=0.3)
    g = build_gear_pair(**kw)
    assert g.normal_backlash == pytest.approx(0.0, abs=1e-15)
    assert g.center_distance == pytest.approx(g.tight_mesh_center_distance, rel=1e-15)
    with pytest.raises(InputError, match="tight-mesh"):
        build_gear_pair(center_distance=g.center_distance - 1e-6, **kw)
    with pytest.raises(GeometryError, match="^backlash = ") as err:
        build_gear_pair(center_distance=g.center_distance + 1e-4, backlash=1e-6, **kw)
    assert err.value.field == "backlash"
    with pytest.raises(InputError, match="more than a module"):
        build_gear_pair(backlash=20e-3, **kw)


# ---------------------------------------------------------------------- bad-geometry rules
BASE = dict(teeth=(14, 14), normal_module=2.8e-3, normal_pressure_angle=d2r(25), facewidth=0.04,
            root_fillet_coefficient=0.3, backlash=50e-6)


@pytest.mark.parametrize("change, key, text", [
    (dict(center_distance=0.05), "gears.center_distance", "contact ratio|interfere"),
    (dict(teeth=(9, 9), normal_pressure_angle=d2r(20), root_fillet_coefficient=0.38),
     "gears.profile_shift[0]", "undercut: gear 1 .* contact ratio drops from 1.31.* to 0.69"),
    (dict(teeth=(8, 8), normal_module=1e-3, backlash=3e-5), "gears.profile_shift[0]",
     "undercut: gear 1 .* contact ratio drops from 1.20.* < 1"),
    (dict(profile_shift=(1.2, 0.0)), "gears.addendum_coefficient", "pointed"),
    (dict(tip_diameter=(46e-3, 46e-3), dedendum_coefficient=1.0), "gears.tip_diameter",
     "cuts the root"),
    (dict(root_fillet_coefficient=0.5), "gears.root_fillet_coefficient", "overlap"),
    (dict(tip_diameter=(36e-3, 36e-3)), "gears", "contact ratio"),
    (dict(teeth=(12, 40), normal_module=2e-3, normal_pressure_angle=d2r(20),
          profile_shift=(0.3, 0.0), root_fillet_coefficient=0.38, backlash=None,
          tip_diameter=(29.2e-3, 84.8e-3)), "gears.tip_diameter", "below the base circle"),
    (dict(teeth=(12, 40), normal_module=2e-3, normal_pressure_angle=d2r(20),
          profile_shift=(0.3, 0.0), root_fillet_coefficient=0.38, backlash=None,
          tip_diameter=(29.2e-3, 84.6e-3)), "gears.tip_diameter", "form diameter"),
])
def test_each_geometry_rule(change, key, text):
    kw = {**BASE, **change}
    if "center_distance" in change:
        kw["backlash"] = None
    with pytest.raises(GeometryError) as err:
        build_gear_pair(**kw)
    # the core names its own argument; the adapter shows the pump-file key
    assert err.value.key == err.value.field and "gears" not in err.value.field
    assert err.value.named(PUMP_KEYS).key == key
    assert err.value.rule
    import re
    assert re.search(text, str(err.value))
