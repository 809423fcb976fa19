"""The adapter between the pump file and the core (gearpump.studies.inputs) and the domain
errors (gearpump.errors): SI inputs in, neutral fields out, pump-file keys at the edge.

The refusal lines below were printed by the code before the core raised domain errors
(commit ac359d5, the same command lines): the user-visible line must not change.
"""

import inspect
import pickle
import re
from pathlib import Path

import pytest

import gearpump as gp
from gearpump.cli.main import main
from gearpump.config import load_pump_file
from gearpump.errors import (
    BudgetError,
    ConvergenceError,
    DomainError,
    GeometryError,
    InputError,
    KinematicsError,
    ModelError,
    field_name,
)
from gearpump.geometry.gear_pair import build_gear_pair
from gearpump.studies.inputs import (
    CLI_FLAGS,
    GEAR_FIELDS,
    PUMP_KEYS,
    dynamic_model,
    dynamics_inputs,
    edge_keys,
    gear_pair_arguments,
    table_inputs,
)

ROOT = Path(__file__).resolve().parents[2]
CH2 = str(ROOT / "examples" / "ch2_table1.toml")
STIFF = ["--set", 'dynamics.mesh_stiffness="1e11 N/m"', "--set",
         'dynamics.inertias=["1e-10 kg*m^2", "1e-10 kg*m^2"]']
PACKAGE = ROOT / "src" / "gearpump"

#: (command line, the line the code before this change printed)
GOLDEN = [
    (["check", CH2, "--set", 'gears.center_distance="30 mm"', "--set", 'gears.backlash="0 um"'],
     'gears.center_distance = "30 mm": smaller than the tight-mesh centre distance 39.200000 mm '
     "for these profile shifts: the teeth would interfere"),
    (["check", CH2, "--set", 'gears.center_distance="40 mm"', "--set", 'gears.backlash="1 um"'],
     'gears.backlash = "1 um": impossible at center_distance = 40 mm: that distance alone gives '
     "706.3975 um with these profile shifts; give one of the two, or a larger backlash"),
    (["check", CH2, "--set", "gears.teeth=[8, 8]", "--set", 'gears.normal_module="1 mm"',
      "--set", 'gears.backlash="30 um"'],
     "gears.profile_shift[0] = 0.0: undercut: gear 1 (z = 8) loses so much involute that the "
     "contact ratio drops from 1.2025 to 0.9544 < 1; needs x >= 0.3624 for no undercut"),
    (["check", CH2, "--set", "gears.profile_shift=[1.2, 0.0]"],
     'gears.addendum_coefficient = "51.52 mm (gear 1)": pointed teeth: the tooth thickness at '
     "the tip would be -0.9384 mm; lower the tip circle or the profile shift"),
    (["check", CH2, "--set", "gears.root_fillet_coefficient=0.5"],
     "gears.root_fillet_coefficient = 0.5: the cutter tip roundings overlap; must be <= 0.3179"),
    (["check", CH2, "--set", 'gears.tip_diameter=["36 mm", "36 mm"]'],
     'gears = "transverse contact ratio -1.3695": must be >= 1, otherwise the mesh cannot seal '
     "the outlet from the inlet"),
    (["check", CH2, "--set", 'gears.tip_diameter=["46 mm", "46 mm"]', "--set",
      "gears.dedendum_coefficient=1.0"],
     'gears.tip_diameter = "46 mm (gear 1)": the tip circle of gear 1 cuts the root circle of '
     "gear 2: tip-to-root clearance = -529.31 um must be > 0"),
    (["geometry", CH2, "--set", "gears.teeth=[13, 13]", "--set", 'gears.normal_module="1 mm"',
      "--set", 'gears.facewidth="10 mm"', "--set", "gears.profile_shift=[-0.1, -0.1]",
      "--set", 'gears.backlash="30 um"', "--set", 'gears.normal_pressure_angle="20 deg"',
      "--set", 'kinematics.angular_step="1 deg"', "--set", "gears.root_fillet_coefficient=0.38"],
     'kinematics.angular_step = "1 deg": too coarse for this pair: two teeth share the load for '
     "only 1.06 deg per mesh cycle (contact ratio 1.0384); use a step of at most half of that, "
     "0.532 deg"),
    (["dynamics", CH2, "--speeds", "3000", "--pressures", "20bar", *STIFF],
     'dynamics.mesh_stiffness = "1e+11 N/m": the fastest mode (1.265e+08 Hz, from the mesh '
     "stiffness and the gear masses/inertias) needs 2270092 RK4 steps per mesh period (limit "
     "400000) at 3000 rpm; check dynamics.mesh_stiffness, dynamics.masses, dynamics.inertias "
     "and dynamics.density"),
    (["dynamics", CH2, "--speeds", "1:3:3"],
     '--speeds = "1 rpm": too slow for the explicit integrator: the bearing damping (pattern x '
     "k_xx / omega) on gear masses of 0.564, 0.414 kg makes an over-damped rate of 1.475e+09 "
     "1/s that needs 2528848762 RK4 steps per mesh period (limit 400000); use higher speeds, or "
     "check dynamics.masses, dynamics.bearing_stiffness_ratio and "
     "dynamics.bearing_damping_pattern"),
    (["modal", CH2, "--set", 'casing.outlet_port_angle="5 deg"'],
     'casing.outlet_port_angle = "5 deg": the outlet port edge must lie outside the mesh zone '
     "(> 28.768 deg)"),
    (["modal", CH2, "--set", 'dynamics.pressurizing_zone_angle="170 deg"'],
     'dynamics.pressurizing_zone_angle = "170 deg": outlet zone plus pressurizing zone must be '
     "< 180 deg"),
]


@pytest.mark.parametrize(("argv", "line"), GOLDEN, ids=[g[1].split(" =")[0] + f"-{i}"
                                                       for i, g in enumerate(GOLDEN)])
def test_the_refusal_line_the_user_sees_is_unchanged(capsys, argv, line):
    assert main(argv) == 2
    assert capsys.readouterr().err == f"error: {line}\n"


def test_the_facade_shows_the_same_keys():
    pump = gp.load_pump(CH2, ['gears.center_distance="40 mm"', 'gears.backlash="1 um"'])
    with pytest.raises(GeometryError) as err:
        gp.check_pump(pump)
    assert err.value.key == "gears.backlash" and err.value.field == "backlash"
    assert err.value.one_line() == GOLDEN[1][1]


# ----------------------------------------------------------------------------- the errors

@pytest.mark.parametrize("cls", [DomainError, GeometryError, KinematicsError, ModelError,
                                 ConvergenceError, BudgetError])
def test_domain_errors_pickle_with_their_field_and_names(cls):
    bare = cls("max_cycles", 5, "raise {max_cycles} or {periodic_tolerance}")
    named = bare.named(PUMP_KEYS)
    for exc in (bare, named):
        back = pickle.loads(pickle.dumps(exc))
        assert type(back) is cls and isinstance(back, InputError)
        assert (back.field, back.key, back.value, back.rule, back.template, str(back)) == (
            exc.field, exc.key, exc.value, exc.rule, exc.template, str(exc))
    assert bare.one_line() == "max_cycles = 5: raise max_cycles or periodic_tolerance"
    assert named.one_line() == "lp.max_cycles = 5: raise lp.max_cycles or lp.periodic_tolerance"


def test_names_of_indexed_fields_and_inner_names_win():
    assert field_name("profile_shift[1]", PUMP_KEYS) == "gears.profile_shift[1]"
    assert field_name("profile_shift", PUMP_KEYS) == "gears.profile_shift"
    assert field_name("no_such_field", PUMP_KEYS) == "no_such_field"
    exc = ModelError("speed", "1 rpm", "too slow; check {masses}")
    inner = exc.named({"speed": "--speeds"})
    outer = inner.named(PUMP_KEYS)                       # the CLI's names come later
    assert outer.one_line() == '--speeds = "1 rpm": too slow; check dynamics.masses'
    assert exc.named({}) is exc


def test_edge_keys_reraises_the_same_class_and_leaves_other_errors():
    with pytest.raises(ConvergenceError) as err, edge_keys(PUMP_KEYS):
        raise ConvergenceError("angular_step", "1 deg", "use a finer {angular_step}")
    assert err.value.key == "kinematics.angular_step"
    assert err.value.rule == "use a finer kinematics.angular_step"
    plain = InputError("--speeds", "x", "rule")
    with pytest.raises(InputError) as err, edge_keys(PUMP_KEYS):
        raise plain
    assert err.value is plain
    with pytest.raises(BudgetError) as err, edge_keys({**PUMP_KEYS, **CLI_FLAGS}):
        raise BudgetError("max_time", "1 s", "allow more time")
    assert err.value.key == "--max-time"


def test_every_key_of_the_mapping_is_a_pump_file_key():
    from test_import_layers import _schema_keys

    keys = _schema_keys()
    sections = {k.split(".")[0] for k in keys}
    for field, key in PUMP_KEYS.items():
        assert key in keys or key in sections, (field, key)


def _core_fields() -> set[str]:
    """Every field the core's domain errors name: the first argument of each
    ``GeometryError(...)``-like call (constant, or an f-string's constant head, or a
    constant assigned to a name in the same module) and every ``{ref}`` in their rules."""
    import ast

    classes = {"DomainError", "GeometryError", "KinematicsError", "ModelError",
               "ConvergenceError", "BudgetError"}
    core = ["budget.py", "numerics", "geometry", "kinematics", "fluid", "bearings", "loads",
            "dynamics", "lp"]
    found = set()
    for part in core:
        for path in ([PACKAGE / part] if part.endswith(".py") else sorted((PACKAGE / part).rglob("*.py"))):
            tree = ast.parse(path.read_text(encoding="utf-8"))
            constants = [(t.id, n.value.value) for n in ast.walk(tree) if isinstance(n, ast.Assign)
                         for t in n.targets if isinstance(t, ast.Name)
                         and isinstance(n.value, ast.Constant) and isinstance(n.value.value, str)]
            for node in ast.walk(tree):
                if not (isinstance(node, ast.Call) and getattr(node.func, "id", "") in classes):
                    continue
                first = node.args[0]
                if isinstance(first, ast.Constant):
                    found.add(first.value)
                elif isinstance(first, ast.JoinedStr):
                    found.add(first.values[0].value.rstrip("["))
                elif isinstance(first, ast.IfExp):
                    found.update(c.value for c in (first.body, first.orelse))
                elif isinstance(first, ast.Name):
                    found.update(v for k, v in constants if k == first.id)
                for sub in ast.walk(node):
                    if isinstance(sub, ast.Constant) and isinstance(sub.value, str):
                        found.update(re.findall(r"\{([a-z_][a-z0-9_]*)\}", sub.value))
    return found


def test_every_field_the_core_names_has_a_name_at_the_edge():
    fields = _core_fields()
    assert {"backlash", "tip_diameter", "addendum_coefficient", "profile_shift", "pair",
            "angular_step", "max_cycles", "periodic_tolerance", "max_time",
            "masses"} <= fields                                   # the scan sees them
    from gearpump.studies.study_points import STUDY_KEYS

    # the designs, indices and optimiser of studies (numerics) are named by study-file keys
    assert fields - set(PUMP_KEYS) - set(CLI_FLAGS) - set(STUDY_KEYS) == set()


# ----------------------------------------------------------------------------- the inputs

def test_the_gear_pair_arguments_are_the_builders_keywords():
    pump = load_pump_file(CH2)
    args = gear_pair_arguments(pump.gears)
    params = inspect.signature(build_gear_pair).parameters
    assert set(args) == set(params) == set(GEAR_FIELDS)
    assert args["teeth"] == (14, 14) and args["backlash"] == pytest.approx(60e-6, rel=1e-12)
    assert args["normal_module"] == pytest.approx(2.8e-3, rel=1e-12)


def test_dynamics_and_table_inputs_carry_the_pump_file_in_si():
    pump = load_pump_file(CH2, ['dynamics.mesh_damping_ratio=0.15', 'dynamics.drag_a3="3e4 N*s/m"'])
    d = dynamics_inputs(pump)
    # the file's numbers, converted here by hand: 0.564 kg, 45 deg, 60 deg, 1 bar + ...
    assert d.masses == pytest.approx((0.564, 0.414), rel=1e-12)
    assert d.mesh_damping_ratio == 0.15 and d.drag[2] == pytest.approx(3e4, rel=1e-12)
    assert d.outlet_port_angle == pytest.approx(45 * 3.141592653589793 / 180, rel=1e-12)
    assert d.inlet_pressure == pump.operating.inlet_pressure
    t = table_inputs(pump)
    assert t.inlet_port_angle == pytest.approx(60 * 3.141592653589793 / 180, rel=1e-12)
    assert (t.angular_step, t.flank_points) == (pump.kinematics.angular_step,
                                                pump.kinematics.flank_points)
    model = dynamic_model(pump, n_table=64)
    p = model.params
    # thesis Eqn 8 with the equivalent mass m_e = 1 / (r1^2/J1 + r2^2/J2), by hand
    (r1, r2), (j1, j2) = p.base_radii, p.inertias
    me = 1.0 / (r1 * r1 / j1 + r2 * r2 / j2)
    assert p.mesh_damping == pytest.approx(2 * 0.15 * (p.mesh_stiffness * me) ** 0.5, rel=1e-12)
