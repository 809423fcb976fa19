"""Undercut gears: the generated root against an independent trochoid, the involute start
against a root-find on the two curves, the contact ratio against the shortened active flank,
and geometry verdicts that do not depend on absolute size.

The reference curves are written here in closed form, independently of
:mod:`gearpump.geometry.generation` (which parametrises the envelope by the rack normal):
the centre :math:`C` of the cutter tip rounding, rolled with the rack (translation :math:`t`,
gear turned by :math:`t/r`), traces in the gear frame the trochoid

.. math:: \\mathbf Q(t) = R(t/r)\\,(\\xi_c + t,\\; y_c), \\qquad y_c = r + x m + \\eta_c

and the fillet is its offset by the tip radius :math:`\\rho` towards the gear centre,
:math:`\\mathbf F(t) = \\mathbf Q(t) - \\rho\\,R(t/r)\\,J\\mathbf q/|\\mathbf q|` with
:math:`\\mathbf q = (1 - y_c/r,\\; (\\xi_c + t)/r)` the unrotated tangent and :math:`J` the
quarter turn.
"""

import dataclasses
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar
from shapely.geometry import LineString, Point

from gearpump.cli.main import main
from gearpump.errors import InputError
from gearpump.geometry import build_gear_pair
from gearpump.geometry.outline import tooth_outline, trochoid_fillet
from gearpump.geometry.undercut import mesh_overlap_area
from gearpump.kinematics.analysis import with_minimum_backlash

d2r = math.radians

# z = 12 and 13 at 20 deg with the standard rack (x_min = 0.298, 0.240): clearly undercut
UNDERCUT = dict(teeth=(12, 13), normal_module=2e-3, normal_pressure_angle=d2r(20),
                facewidth=0.02, root_fillet_coefficient=0.38, backlash=40e-6)


def reference_fillet(pair, gear, t):
    """Independent fillet points F(t) [m] in the tooth-0 frame (spur gears)."""
    m, alpha = pair.normal_module, pair.normal_pressure_angle
    rho = pair.root_fillet_coefficient * m
    r, z = pair.pitch_radius[gear], pair.teeth[gear]
    eta_c = -pair.dedendum_coefficient * m + rho
    xi_c = math.pi * m / 4 + eta_c * math.tan(alpha) - rho / math.cos(alpha)
    y_c = r + pair.generating_profile_shift[gear] * m + eta_c
    t = np.asarray(t, dtype=float)
    q = np.stack([np.full_like(t, 1 - y_c / r), (xi_c + t) / r], axis=-1)
    q /= np.linalg.norm(q, axis=-1)[:, None]
    local = np.stack([xi_c + t, np.full_like(t, y_c)], axis=-1) - rho * np.stack(
        [-q[:, 1], q[:, 0]], axis=-1)
    ang = t / r + math.pi / z - math.pi / 2  # roll, then the space centre from +y to pi/z
    c, s = np.cos(ang), np.sin(ang)
    return np.stack([c * local[:, 0] - s * local[:, 1], s * local[:, 0] + c * local[:, 1]],
                    axis=-1)


def involute_angle(pair, gear, radius):
    """Polar angle of the upper involute flank of tooth 0 at ``radius`` (ISO 21771)."""
    rb, r = pair.base_radius[gear], pair.pitch_radius[gear]
    a_t = pair.transverse_pressure_angle
    a_y = math.acos(rb / radius)
    s = pair.reference_thickness[gear]
    return s / (2 * r) + (math.tan(a_t) - a_t) - (math.tan(a_y) - a_y)


def reference_involute_start(pair, gear):
    """Largest radius where F(t) crosses the involute: scan t, then Brent on the angle gap."""
    rb = pair.base_radius[gear]

    def gap(t):
        p = reference_fillet(pair, gear, [t])[0]
        radius = math.hypot(*p)
        return math.atan2(p[1], p[0]) - involute_angle(pair, gear, max(radius, rb))

    ts = np.linspace(-0.5 * pair.normal_module, 3.0 * pair.normal_module, 3001)
    pts = reference_fillet(pair, gear, ts)
    above = np.hypot(pts[:, 0], pts[:, 1]) > rb
    g = np.array([gap(t) if a else np.nan for t, a in zip(ts, above)])
    k = [i for i in range(len(ts) - 1) if g[i] < 0 <= g[i + 1]]
    assert k, "the reference fillet never cuts the involute"
    t_s = brentq(gap, ts[k[-1]], ts[k[-1] + 1], xtol=1e-16)
    return math.hypot(*reference_fillet(pair, gear, [t_s])[0])


@pytest.fixture(scope="module")
def pair():
    return build_gear_pair(**UNDERCUT)


def test_generated_root_lies_on_the_independent_trochoid_offset(pair):
    assert pair.undercut == (True, True)
    fillet = trochoid_fillet(pair, 0, n_fillet=60, n_root=1)[:-1]  # rounding part only
    m = pair.normal_module
    ref = LineString(reference_fillet(pair, 0, np.linspace(-m, 3 * m, 200001)))
    worst = max(ref.distance(Point(p)) for p in fillet)
    assert worst < 1e-9 * pair.normal_module / 1e-3


def test_involute_start_is_the_crossing_of_the_two_curves(pair):
    r_s = reference_involute_start(pair, 0)
    assert pair.form_radius[0] == pytest.approx(r_s, rel=1e-10)
    rb = pair.base_radius[0]
    assert pair.involute_start_roll_angle[0] == pytest.approx(
        math.sqrt(r_s ** 2 - rb ** 2) / rb, rel=1e-9)
    # undercut means the involute is cut above the base circle, by a visible amount
    assert r_s > rb * (1 + 1e-3)
    # just below the crossing the root lies inside the nominal involute (material removed)
    fillet = trochoid_fillet(pair, 0, n_fillet=4000)
    radius = np.hypot(fillet[:, 0], fillet[:, 1])
    near = (radius < r_s * (1 - 1e-9)) & (radius > rb)
    assert near.sum() > 3
    for p, rr in zip(fillet[near], radius[near]):
        assert math.atan2(p[1], p[0]) < involute_angle(pair, 0, rr)


def test_outline_is_continuous_at_the_involute_start(pair):
    for gear in (0, 1):  # the trimmed fillet starts on the involute, at the form radius
        start = trochoid_fillet(pair, gear)[0]
        radius = math.hypot(*start)
        assert radius == pytest.approx(pair.form_radius[gear], rel=1e-12)
        assert math.atan2(start[1], start[0]) == pytest.approx(
            involute_angle(pair, gear, radius), abs=1e-12)
    tooth = tooth_outline(pair, 0, flank_points=400, fillet_points=200)
    steps = np.hypot(*np.diff(tooth, axis=0).T)
    assert steps.max() < 0.05 * pair.normal_module
    assert np.all(np.hypot(tooth[:, 0], tooth[:, 1]) >= pair.root_radius[0] * (1 - 1e-12))


def test_contact_ratio_on_the_shortened_active_flank(pair):
    rb1, rb2 = pair.base_radius
    ra1, ra2 = pair.tip_radius
    g = pair.center_distance * math.sin(pair.operating_pressure_angle)
    r_s1, r_s2 = reference_involute_start(pair, 0), reference_involute_start(pair, 1)
    s_a = max(g - math.sqrt(ra2 ** 2 - rb2 ** 2), math.sqrt(r_s1 ** 2 - rb1 ** 2))
    s_d = min(math.sqrt(ra1 ** 2 - rb1 ** 2), g - math.sqrt(r_s2 ** 2 - rb2 ** 2))
    eps_nominal = (math.sqrt(ra1 ** 2 - rb1 ** 2) + math.sqrt(ra2 ** 2 - rb2 ** 2) - g) / (
        pair.base_pitch)
    assert pair.transverse_contact_ratio == pytest.approx((s_d - s_a) / pair.base_pitch,
                                                          rel=1e-9)
    assert pair.nominal_transverse_contact_ratio == pytest.approx(eps_nominal, rel=1e-12)
    assert 0.05 < pair.contact_ratio_undercut_loss < 0.5
    # contact starts on gear 1 exactly at its involute start
    assert pair.start_of_active_profile_radius[0] == pytest.approx(r_s1, rel=1e-9)
    assert pair.path_of_contact["s_C"] - pair.path_of_contact["s_A"] == pytest.approx(
        pair.base_pitch, rel=1e-12)


def test_less_undercut_loses_less_and_none_loses_nothing():
    losses = []
    for x in (0.0, 0.1, 0.2, 0.35):
        g = build_gear_pair(**{**UNDERCUT, "profile_shift": (x, x)})
        losses.append(g.contact_ratio_undercut_loss)
        assert g.undercut[0] == (x < g.undercut_free_profile_shift[0])
    assert all(a >= b for a, b in zip(losses, losses[1:]))
    assert losses[0] > 0.1 and losses[-1] == 0.0


def test_helical_undercut_shortens_the_flank_and_stays_on_the_involute():
    g = build_gear_pair(**{**UNDERCUT, "helix_angle": d2r(15)})
    assert g.undercut == (True, True)
    p = trochoid_fillet(g, 0)[0]
    radius = math.hypot(*p)
    assert radius == pytest.approx(g.form_radius[0], rel=1e-12)
    assert math.atan2(p[1], p[0]) == pytest.approx(involute_angle(g, 0, radius), abs=1e-12)


def test_too_negative_shift_sum_is_refused_not_a_crash():
    # issue 9: 15 deg with x = -0.26 on both gears raised a ValueError (exit 1)
    with pytest.raises(InputError) as err:
        build_gear_pair(teeth=(14, 14), normal_module=2.8e-3, normal_pressure_angle=d2r(15),
                        facewidth=0.04, profile_shift=(-0.26, -0.26), backlash=60e-6)
    assert err.value.field == "profile_shift"
    inv = math.tan(d2r(15)) - d2r(15)
    assert f"> {-inv * 28 / (2 * math.tan(d2r(15))):.4f}" in err.value.rule


def test_mating_tip_may_enter_the_undercut_recess():
    # z2 = 14: the tip of gear 2 passes the interference point of gear 1 (s_A < 0 from the
    # tip circles); the rack-cut recess takes it, contact starts at gear 1's involute start
    g = build_gear_pair(**{**UNDERCUT, "teeth": (12, 14)})
    rb1, rb2 = g.base_radius
    g_total = g.center_distance * math.sin(g.operating_pressure_angle)
    assert g_total - math.sqrt(g.tip_radius[1] ** 2 - rb2 ** 2) < 0
    assert g.path_of_contact["s_A"] == pytest.approx(math.sqrt(g.form_radius[0] ** 2 - rb1 ** 2),
                                                     rel=1e-12)
    assert mesh_overlap_area(g) == 0.0
    # the overlap detector sees a real interference: the same pair 0.05 m_n too close
    closer = dataclasses.replace(g, center_distance=g.center_distance - 0.05 * g.normal_module)
    assert mesh_overlap_area(closer) > 1e-4 * g.normal_module ** 2


def rack_disc_clearance(pair, gear, point):
    """Smallest signed distance [m] (normal section) from a gear point to the cutter's tip
    rounding disc over the whole rolling: 0 for a point of the envelope (touched once, never
    covered), < 0 when the cutter would cut it away."""
    m, alpha, c = pair.normal_module, pair.normal_pressure_angle, math.cos(pair.helix_angle)
    rho = pair.root_fillet_coefficient * m
    r, z = pair.pitch_radius[gear], pair.teeth[gear]
    eta_c = -pair.dedendum_coefficient * m + rho
    xi_c = math.pi * m / 4 + eta_c * math.tan(alpha) - rho / math.cos(alpha)
    back = math.pi / 2 - math.pi / z  # tooth frame -> frame with the cut space on +y
    px = math.cos(back) * point[0] - math.sin(back) * point[1]
    py = math.sin(back) * point[0] + math.cos(back) * point[1]

    def f(t):
        ca, sa = math.cos(t / r), math.sin(t / r)
        xi = ca * px + sa * py - t
        eta = -sa * px + ca * py - r - pair.generating_profile_shift[gear] * m
        return math.hypot(xi * c - xi_c, eta - eta_c) - rho

    ts = np.linspace(-2 * m, 4 * m, 6001)
    k = int(np.argmin([f(t) for t in ts]))
    best = minimize_scalar(f, bounds=(ts[max(k - 1, 0)], ts[min(k + 1, len(ts) - 1)]),
                           method="bounded", options={"xatol": 1e-16 * m})
    return best.fun


@pytest.mark.parametrize("beta", [0.0, 15.0])
def test_cutter_touches_every_fillet_point_and_never_covers_it(beta):
    g = build_gear_pair(**{**UNDERCUT, "helix_angle": d2r(beta)})
    fillet = trochoid_fillet(g, 0, n_fillet=25, n_root=1)[:-1]
    worst = max(abs(rack_disc_clearance(g, 0, p)) for p in fillet)
    assert worst < 1e-10 * g.normal_module


@pytest.mark.parametrize("design, text", [
    (dict(teeth=(8, 8), normal_pressure_angle=d2r(25)), "contact ratio drops.*x >= 0.36"),
    (dict(teeth=(5, 5), normal_pressure_angle=d2r(14.5), profile_shift=(-0.6, 0.5)),
     "root fillets of gear 1 .* cut the tooth off"),
])
def test_severe_undercut_is_refused_with_the_rule(design, text):
    with pytest.raises(InputError) as err:
        build_gear_pair(**{**dict(normal_module=1e-3, facewidth=0.01, backlash=3e-5), **design})
    assert err.value.field == "profile_shift[0]"
    assert re.search(text, err.value.rule)


@pytest.mark.parametrize("design", [
    dict(UNDERCUT),
    dict(UNDERCUT, teeth=(9, 9), normal_pressure_angle=d2r(25), root_fillet_coefficient=0.3),
    dict(UNDERCUT, teeth=(8, 8), normal_pressure_angle=d2r(25), root_fillet_coefficient=0.3),
    dict(UNDERCUT, teeth=(9, 9)),
    dict(UNDERCUT, teeth=(14, 14), normal_pressure_angle=d2r(15), profile_shift=(-0.26, -0.26)),
    dict(UNDERCUT, teeth=(17, 17), backlash=0.0),
])
def test_verdict_does_not_depend_on_absolute_size(design):
    def verdict(scale):
        kw = {k: (v * scale if k in ("normal_module", "facewidth", "backlash") else v)
              for k, v in design.items()}
        try:
            g = with_minimum_backlash(build_gear_pair(**kw))
        except InputError as exc:
            return ("refused", exc.key, exc.rule.split(":")[0])
        return ("ok", g.undercut, round(g.transverse_contact_ratio, 6),
                round(g.form_radius[0] / g.normal_module, 6))

    small, large = verdict(1e-6 / design["normal_module"]), verdict(1.0 / design["normal_module"])
    assert small == large


# ------------------------------------------------------------------ CLI: check and geometry
CH3 = Path(__file__).resolve().parents[2] / "examples" / "ch3_table6.toml"
Z12 = ["--set", "gears.teeth=[12,12]", "--set", "gears.profile_shift=[0.0,0.0]",
       "--set", 'kinematics.angular_step="1 deg"']
MICRO = ["--set", 'gears.normal_module="1 um"', "--set", 'gears.facewidth="7.4973 um"',
         "--set", 'gears.backlash="0.03 um"',
         # clearances and grooves scale with the gears (the pump file's relative rules)
         "--set", 'casing.radial_clearance="0.02 um"', "--set", 'casing.lateral_clearance="0.01 um"',
         "--set", 'casing.relief_grooves.bridge_width="2.7 nm"',
         "--set", 'casing.relief_grooves.depth="1 nm"']


def run_cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_check_and_geometry_report_the_undercut(capsys):
    code, out, err = run_cli(capsys, "check", CH3, *Z12)
    assert code == 0, err
    assert "undercut" in out and "involute starts at" in out
    code, out, err = run_cli(capsys, "geometry", CH3, *Z12, "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["undercut"] == [True, True]
    assert data["involute_start_radius_m"] == data["form_radius_m"]
    assert data["form_radius_m"][0] > data["base_radius_m"][0]
    assert data["transverse_contact_ratio"] == pytest.approx(
        data["transverse_contact_ratio_nominal"] - data["contact_ratio_undercut_loss"], rel=1e-12)
    assert 1.0 < data["transverse_contact_ratio"] < data["transverse_contact_ratio_nominal"]
    # the kinematics of the undercut outline agrees with the closed form
    assert data["displacement_m3_per_rev"] == pytest.approx(
        data["displacement_closed_form_m3_per_rev"], rel=1e-3)
    assert any("undercut" in w for w in data["warnings"])


@pytest.mark.parametrize("shift", ["[0.1,0.1]", "[0.0,0.0]"])
def test_check_and_geometry_agree_at_micrometre_module(capsys, shift):
    verdicts = []
    for command in ("check", "geometry"):
        code, out, err = run_cli(capsys, command, CH3, *MICRO, "--set",
                                 f"gears.profile_shift={shift}", "--set",
                                 'kinematics.angular_step="1 deg"', "--json")
        assert code == 0, err
        data = json.loads(out)
        verdicts.append((data["undercut"], round(data["transverse_contact_ratio"], 9)))
    assert verdicts[0] == verdicts[1]
