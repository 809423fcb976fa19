"""Hypothesis strategies for the CLI fuzz campaign: command lines of ``gearpump``.

Each strategy draws a :class:`Case`: the argv of one ``gearpump`` run plus what the harness
needs to judge the answer (the operating point asked for, the bearing inputs). Two families:

* **designs**: in-range pumps drawn over the documented ranges (docs/pump-file.md) as
  ``--set`` overrides of the two example pump files, so that every reproduction is one
  command line on a file in ``examples/``;
* **malformed**: one hostile value (wrong or missing unit, NaN, inf, huge, tiny, negative,
  empty, nested, wrong type, very long list, unicode) for one key or flag of an otherwise
  valid command, and damaged pump files.

Values are written as the user would type them after ``--set KEY=``: a TOML literal
(``'"40 mm"'``, ``'[14, 14]'``) or a bare word (``30mm``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = {"ch2": "examples/ch2_table1.toml", "ch3": "examples/ch3_table6.toml"}

#: coarsest angular step the schema allows: the LP runs of the campaign use it
COARSE_STEP = '"2 deg"'

#: ``--max-time`` given to every run, per subcommand [s]
MAX_TIME = {"check": 30, "geometry": 30, "modal": 30, "bearing": 30, "dynamics": 30, "lp": 40}


@dataclass(frozen=True)
class Case:
    """One ``gearpump`` run: ``argv`` (without the program name) and what was asked.

    ``asked`` holds SI values the harness checks the result against (``outlet_pressure``,
    ``inlet_pressure`` [Pa]; bearing ``load`` [N], ``viscosity`` [Pa s], ``speed`` [rad/s],
    ``diameter``, ``length``, ``radial_clearance`` [m]) when they are known.
    ``family`` names the kind of draw ("design", "malformed:nan", ...); ``fault`` the key or
    flag that was given the hostile value; ``must_refuse`` is true when no result is a right
    answer (a NaN, a missing unit, an empty item: the value is malformed, not just extreme).
    """

    command: str
    argv: tuple[str, ...]
    family: str
    asked: dict = field(default_factory=dict)
    fault: str | None = None
    must_refuse: bool = False


# ----------------------------------------------------------------------------- designs


def _fmt(value: float, digits: int = 4) -> str:
    return f"{value:.{digits}g}"


def _undercut_free_shift(teeth: int, alpha_n: float, beta: float, dedendum: float,
                         fillet: float) -> float:
    """Smallest profile shift without undercut [-] for a rack with a rounded tip:
    x_min = h_f* - rho_f* (1 - sin alpha_n) - z sin^2(alpha_t) / (2 cos beta)."""
    alpha_t = math.atan(math.tan(alpha_n) / math.cos(beta))
    tool_addendum = dedendum - fillet * (1.0 - math.sin(alpha_n))
    return tool_addendum - teeth * math.sin(alpha_t) ** 2 / (2.0 * math.cos(beta))


def _largest_fillet(alpha_n: float, dedendum: float) -> float:
    """rho*_max = (pi/4 - h_f* tan alpha_n) / (1/cos alpha_n - tan alpha_n) (docs/pump-file.md)."""
    return (math.pi / 4 - dedendum * math.tan(alpha_n)) / (1 / math.cos(alpha_n) - math.tan(alpha_n))


@st.composite
def design(draw, max_teeth: int = 40, helical: bool = True, wild_shift: bool = True):
    """An in-range pump as (base file, --set list, asked operating point)."""
    base = draw(st.sampled_from(sorted(EXAMPLES)))
    z1 = draw(st.integers(9, max_teeth))
    z2 = draw(st.one_of(st.just(z1), st.integers(9, max_teeth)))
    module_mm = draw(st.floats(0.5, 6.0))
    alpha_deg = draw(st.floats(15.0, 30.0))
    beta_deg = draw(st.one_of(st.just(0.0), st.floats(5.0, 30.0))) if helical else 0.0
    dedendum = draw(st.sampled_from([1.25, 1.25, 1.2, 1.3, 1.35]))
    alpha, beta = math.radians(alpha_deg), math.radians(beta_deg)
    fillet = round(draw(st.floats(0.2, 0.9)) * max(_largest_fillet(alpha, dedendum), 0.0), 3)
    if wild_shift and draw(st.sampled_from([False, False, False, False, True])):
        shifts = [round(draw(st.floats(-0.5, 1.0)), 3) for _ in range(2)]
    else:
        shifts = [round(max(_undercut_free_shift(z, alpha, beta, dedendum, fillet), -0.5) + 0.01
                        + draw(st.floats(0.0, 0.4)), 3) for z in (z1, z2)]
    facewidth_mm = module_mm * draw(st.floats(3.0, 25.0))
    rpm = _fmt(draw(st.floats(500.0, 5000.0)))
    inlet_bar = draw(st.floats(0.7, 3.0))
    outlet_bar = inlet_bar + draw(st.floats(1.0, 250.0))
    sets = [
        f"gears.teeth=[{z1}, {z2}]",
        f'gears.normal_module="{_fmt(module_mm)} mm"',
        f'gears.normal_pressure_angle="{_fmt(alpha_deg)} deg"',
        f'gears.helix_angle="{_fmt(beta_deg)} deg"',
        f"gears.profile_shift=[{shifts[0]}, {shifts[1]}]",
        f"gears.dedendum_coefficient={dedendum}",
        f"gears.root_fillet_coefficient={fillet}",
        f'gears.facewidth="{_fmt(facewidth_mm)} mm"',
        f'gears.backlash="{_fmt(draw(st.floats(0.0, 100.0)))} um"',
        f'casing.radial_clearance=["{_fmt(draw(st.floats(5.0, 80.0)))} um", '
        f'"{_fmt(draw(st.floats(5.0, 80.0)))} um"]',
        f'casing.lateral_clearance="{_fmt(draw(st.floats(3.0, 40.0)))} um"',
        f'casing.inlet_port_angle="{_fmt(draw(st.floats(30.0, 90.0)))} deg"',
        f'casing.outlet_port_angle="{_fmt(draw(st.floats(20.0, 70.0)))} deg"',
        f'oil.density="{_fmt(draw(st.floats(780.0, 920.0)))} kg/m^3"',
        f'oil.viscosity="{_fmt(draw(st.floats(3.0, 80.0)))} mPa*s"',
        f'oil.bulk_modulus="{_fmt(draw(st.floats(0.8, 2.0)))} GPa"',
        f'operating.speed="{rpm} rpm"',
        f'operating.inlet_pressure="{_fmt(inlet_bar, 6)} bar"',
        f'operating.outlet_pressure="{_fmt(outlet_bar, 6)} bar"',
    ]
    if base == "ch3":   # rectangular relief grooves: keep the bridge near one base pitch
        bridge = math.pi * module_mm * math.cos(alpha) * draw(st.floats(0.6, 1.1))
        sets.append(f'casing.relief_grooves.bridge_width="{_fmt(bridge)} mm"')
        sets.append(f'casing.relief_grooves.depth="{_fmt(module_mm * draw(st.floats(0.3, 1.5)))} mm"')
    asked = {"outlet_pressure": float(_fmt(outlet_bar, 6)) * 1e5,
             "inlet_pressure": float(_fmt(inlet_bar, 6)) * 1e5, "speed": float(rpm) * math.pi / 30}
    return EXAMPLES[base], sets, asked


def _set_args(sets) -> list[str]:
    return [arg for item in sets for arg in ("--set", item)]


def _max_time(command: str) -> list[str]:
    return ["--max-time", str(MAX_TIME[command])]


@st.composite
def design_case(draw, command: str):
    """An in-range design run through ``command`` (check, geometry, lp, dynamics, modal)."""
    if command == "lp":
        path, sets, asked = draw(design(max_teeth=30))
        sets.append(f"kinematics.angular_step={COARSE_STEP}")
        sets.append(f"lp.axial_slices={draw(st.integers(1, 4))}")
        extra = []
    elif command == "dynamics":
        path, sets, asked = draw(design(max_teeth=60, helical=False))
        rpm = _fmt(draw(st.floats(500.0, 5000.0)))
        bar = _fmt(asked["inlet_pressure"] / 1e5 + draw(st.floats(1.0, 250.0)), 6)
        asked = {**asked, "outlet_pressure": float(bar) * 1e5}
        extra = ["--speeds", f"{rpm}:{rpm}:1", "--pressures", f"{bar}bar"]
        sets.append(f'dynamics.shaft_diameter="{_fmt(draw(st.floats(8.0, 40.0)))} mm"')
    else:
        path, sets, asked = draw(design(max_teeth=150 if command in ("check", "modal") else 60))
        step = draw(st.sampled_from(['"0.5 deg"', '"1 deg"', COARSE_STEP]))
        if command == "geometry":
            sets.append(f"kinematics.angular_step={step}")
        if command == "modal":
            sets.append(f'dynamics.shaft_diameter="{_fmt(draw(st.floats(8.0, 40.0)))} mm"')
        extra = []
    argv = (command, path, "--json", *_set_args(sets), *extra, *_max_time(command))
    return Case(command, argv, "design", asked)


@st.composite
def bearing_case(draw):
    """``gearpump bearing`` with every flag drawn in range."""
    d_mm = draw(st.floats(5.0, 60.0))
    length_mm = d_mm * draw(st.floats(0.2, 1.5))
    c_um = d_mm * draw(st.floats(0.5, 3.0))      # C/R of 1e-3 .. 6e-3 (1 um per mm of D)
    mu_mpas = draw(st.floats(1.0, 200.0))
    rpm = draw(st.floats(100.0, 10000.0))
    # the load from a Sommerfeld number S = mu N L D / W (R/C)^2 in [0.01, 10], mostly
    # inside the range where the film carries it (eccentricity below ~0.95)
    sommerfeld = 10 ** draw(st.floats(-2.0, 1.0))
    load_n = (mu_mpas * 1e-3 * rpm / 60 * length_mm * d_mm * 1e-6 / sommerfeld
              * (d_mm * 1e3 / 2 / c_um) ** 2)
    flags = {"--diameter": f"{_fmt(d_mm)} mm", "--length": f"{_fmt(length_mm)} mm",
             "--radial-clearance": f"{_fmt(c_um)} um", "--viscosity": f"{_fmt(mu_mpas)} mPa*s",
             "--speed": f"{_fmt(rpm)} rpm", "--load": f"{_fmt(load_n)} N"}
    asked = {"diameter": float(_fmt(d_mm)) * 1e-3, "length": float(_fmt(length_mm)) * 1e-3,
             "radial_clearance": float(_fmt(c_um)) * 1e-6,
             "viscosity": float(_fmt(mu_mpas)) * 1e-3,
             "speed": float(_fmt(rpm)) * math.pi / 30, "load": float(_fmt(load_n))}
    return flags, asked


@st.composite
def bearing_design_case(draw):
    flags, asked = draw(bearing_case())
    argv = ("bearing", *[a for kv in flags.items() for a in kv], "--json", *_max_time("bearing"))
    return Case("bearing", argv, "design", asked)


# ----------------------------------------------------------------------------- malformed values

#: kind of each fuzzed key: its SI-like unit, a typical magnitude in that unit, a wrong unit
KINDS = {
    "length": ("mm", 20.0, "kg"), "small_length": ("um", 20.0, "bar"),
    "angle": ("deg", 20.0, "mm"), "speed": ("rpm", 3000.0, "Hz"),
    "pressure": ("bar", 20.0, "m"), "temperature": ("degC", 50.0, "Pa"),
    "density": ("kg/m^3", 850.0, "kg"), "viscosity": ("mPa*s", 20.0, "mm^2/s"),
    "stiffness": ("N/m", 6e8, "N"), "mass": ("kg", 0.5, "N"), "volume": ("cm^3", 5.0, "cm^3/rev"),
    "count": (None, 14, None), "number": (None, 0.3, None),
}

#: (dotted key, kind, per-gear pair?) of the keys the campaign attacks
KEYS = [
    ("gears.teeth", "count", True), ("gears.normal_module", "length", False),
    ("gears.normal_pressure_angle", "angle", False), ("gears.helix_angle", "angle", False),
    ("gears.facewidth", "length", False), ("gears.profile_shift", "number", True),
    ("gears.addendum_coefficient", "number", False), ("gears.dedendum_coefficient", "number", False),
    ("gears.root_fillet_coefficient", "number", False), ("gears.backlash", "small_length", False),
    ("gears.center_distance", "length", False), ("gears.tip_diameter", "length", True),
    ("casing.radial_clearance", "small_length", True),
    ("casing.lateral_clearance", "small_length", False),
    ("casing.inlet_port_angle", "angle", False), ("casing.outlet_port_angle", "angle", False),
    ("casing.relief_grooves.bridge_width", "length", False),
    ("casing.relief_grooves.depth", "length", False), ("casing.relief_grooves.offset", "length", False),
    ("oil.density", "density", False), ("oil.viscosity", "viscosity", False),
    ("oil.bulk_modulus", "pressure", False), ("oil.vapour_pressure", "pressure", False),
    ("operating.speed", "speed", False), ("operating.outlet_pressure", "pressure", False),
    ("operating.inlet_pressure", "pressure", False), ("operating.temperature", "temperature", False),
    ("kinematics.angular_step", "angle", False), ("kinematics.flank_points", "count", False),
    ("kinematics.axial_slices", "count", False),
    ("dynamics.mesh_stiffness", "stiffness", False), ("dynamics.masses", "mass", True),
    ("dynamics.density", "density", False), ("dynamics.steps_per_mesh_period", "count", False),
    ("dynamics.mesh_damping_ratio", "number", False), ("dynamics.max_mesh_periods", "count", False),
    ("dynamics.bearing_stiffness_ratio", "number", False),
    ("lp.newton_tolerance", "pressure", False), ("lp.periodic_tolerance", "number", False),
    ("lp.max_cycles", "count", False), ("lp.axial_slices", "count", False),
    ("lp.outlet_volume", "volume", False), ("lp.line_diameter", "length", False),
    ("lp.discharge_coefficients.port", "number", False), ("lp.transition_reynolds", "number", False),
    ("bearings.diameter", "length", False), ("bearings.radial_clearance", "small_length", False),
]

UNICODE_NUMBERS = ["４０", "٤٠", "40\u200b", "⁴⁰", "40\u00a0", "½", "Ⅳ", "😀"]
UNICODE_UNITS = ["㎜", "мм", "µm", "μm", "m\u0301", "°", "bär", ""]


def _text(value: str) -> str:
    """A TOML basic string holding ``value``."""
    return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'


@st.composite
def hostile_value(draw, kind: str, pair: bool, long_lists: bool = True):
    """(family, text after ``KEY=``, must it be refused?) for one malformed or extreme value of
    a key of ``kind``."""
    unit, typical, wrong = KINDS[kind]
    unit = unit or ""
    family = draw(st.sampled_from([
        "wrong_unit", "no_unit", "nan", "inf", "huge", "tiny", "negative", "zero", "empty",
        "nested", "wrong_type", "long_list", "unicode", "extreme"]))

    def q(number: str) -> str:                 # a quantity as the key expects it
        return _text(f"{number} {unit}".strip()) if unit else number

    malformed = family in ("wrong_unit", "nan", "inf", "empty", "nested", "wrong_type", "long_list")
    if family == "wrong_unit":
        text = _text(f"{typical} {wrong or 'mm'}")
    elif family == "no_unit":
        text = draw(st.sampled_from([f"{typical}", _text(f"{typical}"), f"{typical}{unit}x"]))
        malformed = bool(unit) or text != f"{typical}"
    elif family == "nan":
        text = draw(st.sampled_from(["nan", q("nan"), _text(f"NaN {unit}")]))
    elif family == "inf":
        text = draw(st.sampled_from(["inf", "-inf", q("inf"), q("-inf"), q("1e999"), q("-1e999")]))
    elif family == "huge":          # past 1e308 a float overflows to inf: must be refused
        exponent = draw(st.integers(6, 400))
        text, malformed = q(f"1e{exponent}"), exponent > 308
    elif family == "tiny":
        text = q(f"1e-{draw(st.integers(6, 320))}")
    elif family == "negative":
        text = q(f"-{typical}")
    elif family == "zero":
        text = draw(st.sampled_from([q("0"), q("-0"), q("0.0")]))
    elif family == "empty":
        text = draw(st.sampled_from(['""', '" "', "''", '"\\t"', "[]", "{}"]))
    elif family == "nested":
        depth = draw(st.integers(2, 2000))
        text = "[" * depth + (q(str(typical)) if depth < 50 else "1") + "]" * depth
    elif family == "wrong_type":
        text = draw(st.sampled_from([
            "true", "{a = 1}", "1979-05-27", "07:32:00", _text("fourteen"), "[1, 2, 3]",
            f"[{q(str(typical))}, {q(str(typical))}, {q(str(typical))}]", "14.0", "0x10"]))
        # a float for a plain number, a hex integer for a count or a number, are well-formed
        malformed = not ((text == "14.0" and kind == "number")
                         or (text == "0x10" and kind in ("count", "number")))
    elif family == "long_list":
        n = draw(st.integers(3, 100000 if long_lists else 300))
        text = "[" + ", ".join([q(str(typical))] * n) + "]"
    elif family == "unicode":
        number = draw(st.sampled_from(UNICODE_NUMBERS))
        text = _text(f"{number} {draw(st.sampled_from(UNICODE_UNITS)) or unit}")
    else:                                        # extreme but well-formed magnitudes
        factor = draw(st.sampled_from([1e-12, 1e-6, 1e-3, 1e3, 1e6, 1e12, 1e30]))
        number = _fmt(typical * factor)
        text = q(number) if kind != "count" else str(int(max(1, min(typical * factor, 1e18))))
    if pair and draw(st.booleans()) and family not in ("nested", "long_list", "empty"):
        good = q(str(typical)) if kind != "count" else str(int(typical))
        text = draw(st.sampled_from([f"[{text}, {good}]", f"[{good}, {text}]", f"[{text}]"]))
    return f"malformed:{family}", text, malformed


@st.composite
def malformed_case(draw, command: str, long_lists: bool = True):
    """A valid command with one hostile ``--set`` value (or one unknown key)."""
    path = draw(st.sampled_from(sorted(EXAMPLES.values())))
    if draw(st.sampled_from([False] * 12 + [True])):
        key = draw(st.sampled_from(["gears.teth", "gears.facewidth.x", "casing.radial_clearance.a",
                                    "", ".", "oil..density", "lp.newton_tolerance ", "ø.ü"]))
        family, value, malformed = "malformed:key", '"1 mm"', True
    else:
        key, kind, pair = draw(st.sampled_from(KEYS))
        family, value, malformed = draw(hostile_value(kind, pair, long_lists))
        if key.startswith(("casing.relief_grooves", "bearings")):
            path = EXAMPLES["ch3"]      # the file that has these tables
    sets = [f"{key}={value}"]
    if command in ("dynamics", "modal") and path == EXAMPLES["ch3"]:
        sets.insert(0, 'dynamics.shaft_diameter="22 mm"')   # ch3 has no input shaft
    extra: list[str] = []
    if command == "lp":       # before the hostile value, which may be one of these keys
        sets[:0] = [f"kinematics.angular_step={COARSE_STEP}", "lp.axial_slices=2"]
    if command == "dynamics":
        extra = ["--speeds", "2000:2000:1", "--pressures", "20bar"]
    argv = (command, path, "--json", *_set_args(sets), *extra, *_max_time(command))
    return Case(command, argv, family, fault=key.strip() or "--set", must_refuse=malformed)


#: values of --speeds / --pressures / --trap that no result answers rightly (a single speed,
#: "2000", is a valid --speeds since issue 9: CHANGELOG.md)
MUST_REFUSE = {"", " ", "2000:3000", "a:b:c", "3000:2000:3", "2000:3000:0", "2000:3000:-1",
               "0:1000:2", "-1000:1000:2", "nan:nan:1", "inf:inf:1", "2000:2000:1.5",
               "2000:3000:1", "2000:2000:1:1", ",", "10,,20bar", "20bar,", "nan bar", "inf bar",
               "-5bar", "0bar", "20", "20,30", "20m", "20bar;30bar", "X", "w", "😀", "none,W"}
SPEEDS = ["", " ", "2000", "2000:3000", "a:b:c", "3000:2000:3", "2000:3000:0", "2000:3000:-1",
          "0:1000:2", "-1000:1000:2", "nan:nan:1", "inf:inf:1", "2000:2000:1.5", "2000:3000:1",
          "2000rpm:3000rpm:2", "1e308:1e308:1", "1e-300:1e-300:1", "２０００:２０００:1",
          "2000:2000:1:1", "1000:2000:3", "2000:2000:1rpm", "1000:2000:100"]
PRESSURES = ["", ",", "10,,20bar", "20", "20bar,", "nan bar", "inf bar", "-5bar", "0bar",
             "1e9bar", "1e-9bar", "20 bar", "20psi", "20,30", "20 bar, 30 bar", "20m", "２０bar",
             "20bar;30bar", "0.5bar", "1e300 bar", ",".join(["20"] * 5000) + "bar"]
TRAPS = ["", "X", "none", "W", "M", "T", "w", "😀", "none,W"]


@st.composite
def dynamics_flag_case(draw):
    """``dynamics`` with one hostile --speeds, --pressures or --trap value."""
    path = draw(st.sampled_from(sorted(EXAMPLES.values())))
    flag = draw(st.sampled_from(["--speeds", "--pressures", "--trap"]))
    flags = {"--speeds": "2000:2000:1", "--pressures": "20bar"}
    flags[flag] = draw(st.sampled_from({"--speeds": SPEEDS, "--pressures": PRESSURES,
                                        "--trap": TRAPS}[flag]))
    shaft = ("--set", 'dynamics.shaft_diameter="22 mm"') if path == EXAMPLES["ch3"] else ()
    argv = ("dynamics", path, "--json", *shaft, *[a for kv in flags.items() for a in kv],
            *_max_time("dynamics"))
    return Case("dynamics", argv, f"malformed:flag{flag}", fault=flag,
                must_refuse=flags[flag] in MUST_REFUSE)


BEARING_UNITS = {"--diameter": ("mm", 12.0), "--length": ("mm", 10.0),
                 "--radial-clearance": ("um", 12.0), "--viscosity": ("mPa*s", 18.0),
                 "--speed": ("rpm", 3000.0), "--load": ("N", 2000.0)}


@st.composite
def bearing_flag_case(draw):
    """``bearing`` with one hostile flag value (or one flag missing)."""
    flags, _ = draw(bearing_case())
    flag = draw(st.sampled_from(sorted(flags)))
    unit, typical = BEARING_UNITS[flag]
    family = draw(st.sampled_from(["wrong_unit", "no_unit", "nan", "inf", "huge", "tiny",
                                   "negative", "zero", "empty", "unicode", "missing", "extreme"]))
    value = {
        "wrong_unit": f"{typical} kg", "no_unit": f"{typical}", "nan": f"nan {unit}",
        "inf": f"inf {unit}", "huge": f"1e{draw(st.integers(6, 308))} {unit}",
        "tiny": f"1e-{draw(st.integers(6, 320))} {unit}", "negative": f"-{typical} {unit}",
        "zero": f"0 {unit}", "empty": draw(st.sampled_from(["", " "])),
        "unicode": f"{draw(st.sampled_from(UNICODE_NUMBERS))} {unit}", "missing": None,
        "extreme": f"{_fmt(typical * draw(st.sampled_from([1e-9, 1e-4, 1e4, 1e9])))} {unit}",
    }[family]
    if value is None:
        del flags[flag]
    else:
        flags[flag] = value
    argv = ("bearing", *[a for kv in flags.items() for a in kv], "--json", *_max_time("bearing"))
    must_refuse = family in ("wrong_unit", "no_unit", "nan", "inf", "negative", "zero", "empty",
                             "missing")
    return Case("bearing", argv, f"malformed:{family}", fault=flag, must_refuse=must_refuse)


#: damaged pump files the harness writes under its scratch folder (name -> bytes)
DAMAGED_FILES = {
    "empty.toml": b"",
    "garbage.toml": bytes(range(256)),
    "latin1.toml": "name = \"Pumpe f\u00fcr \u00d6l\"\n".encode("latin-1"),
    "bom.toml": b"\xef\xbb\xbf[pump]\nname = \"x\"\n",
    "no_gears.toml": b"[pump]\nname = \"x\"\n",
    "array_root.toml": b"gears = [1, 2, 3]\n",
    "deep.toml": b"a = " + b"[" * 5000 + b"]" * 5000 + b"\n",
}


@st.composite
def file_case(draw, command: str, scratch: str):
    """``command`` on a damaged pump file: missing, a folder, empty, truncated, not UTF-8."""
    choice = draw(st.sampled_from(["missing", "folder", "truncated", *sorted(DAMAGED_FILES)]))
    if choice == "missing":
        path = f"{scratch}/does-not-exist.toml"
    elif choice == "folder":
        path = scratch
    elif choice == "truncated":
        base = draw(st.sampled_from(sorted(EXAMPLES.values())))
        size = len((ROOT / base).read_bytes())
        cut = draw(st.integers(0, size - 1))
        path = f"{scratch}/truncated-{Path(base).stem}-{cut}.toml"
        Path(path).write_bytes((ROOT / base).read_bytes()[:cut])
    else:
        path = f"{scratch}/{choice}"
        Path(path).write_bytes(DAMAGED_FILES[choice])
    extra = ["--speeds", "2000:2000:1"] if command == "dynamics" else []
    argv = (command, path, "--json", *extra, *_max_time(command))
    # a file cut inside its last comment is still a whole pump file: only (a) or (b) is asked
    return Case(command, argv, f"malformed:file:{choice}", fault="FILE",
                must_refuse=choice != "truncated")


PUMP_COMMANDS = ("check", "geometry", "lp", "dynamics", "modal")


def any_case(command: str, scratch: str, long_lists: bool = True):
    """Every family of draws for ``command``, designs weighted most."""
    if command == "bearing":
        return st.one_of(bearing_design_case(), bearing_design_case(), bearing_flag_case())
    options = [design_case(command), design_case(command), malformed_case(command, long_lists),
               file_case(command, scratch)]
    if command == "dynamics":
        options.append(dynamics_flag_case())
    return st.one_of(options)


# ----------------------------------------------------------------------------- issue 9 cases

_CH2, _CH3 = EXAMPLES["ch2"], EXAMPLES["ch3"]
_DYN_POINT = ("--speeds", "2000:2000:1", "--pressures", "20bar")


def _known(command: str, path: str, *sets: str, extra: tuple[str, ...] = (),
           fault: str | None = None) -> Case:
    """An issue-9 reproduction; with ``fault`` it is malformed there and must be refused."""
    step = (f"kinematics.angular_step={COARSE_STEP}",) if command == "lp" else ()
    argv = (command, path, "--json", *_set_args((*sets, *step)), *extra, *_max_time(command))
    return Case(command, argv, "issue-9", fault=fault, must_refuse=fault is not None)


#: the reproductions listed in issue 9 that fit the campaign (and one hand-picked overflow),
#: run before the random draws
ISSUE_9_CASES = {
    "check": [
        _known("check", _CH2, 'gears.normal_pressure_angle="15 deg"', "gears.profile_shift=[-0.26, -0.26]"),
        _known("check", _CH2, 'casing.radial_clearance="1e30 um"'),
        _known("check", _CH2, 'gears.normal_module="1 um"', 'gears.facewidth="10 um"',
               "gears.teeth=[12, 12]"),
        _known("check", _CH3, "gears.teeth=[12, 12]", 'gears.normal_pressure_angle="25 deg"'),
        _known("check", _CH2, "gears.teeth=" + "[" * 1000 + "14" + "]" * 1000),
        # not in the issue: a float overflow on a key with no upper bound
        _known("check", _CH2, 'gears.facewidth="1e999 mm"', fault="gears.facewidth"),
    ],
    "geometry": [
        _known("geometry", _CH2, 'casing.radial_clearance="1 km"'),
        _known("geometry", _CH2, 'gears.normal_module="1 um"', 'gears.facewidth="10 um"',
               "gears.teeth=[12, 12]"),
    ],
    "lp": [
        _known("lp", _CH3, 'casing.lateral_clearance="10 m"'),
        _known("lp", _CH3, 'casing.radial_clearance="1e30 um"'),
        _known("lp", _CH3, 'oil.bulk_modulus="1 Pa"'),
        _known("lp", _CH3, 'lp.newton_tolerance="1e-30 Pa"'),
    ],
    "dynamics": [
        _known("dynamics", _CH2, 'dynamics.density="1e-9 kg/m^3"', extra=_DYN_POINT),
        _known("dynamics", _CH2, 'dynamics.mesh_stiffness="1e20 N/m"', extra=_DYN_POINT),
        _known("dynamics", _CH2, 'dynamics.masses=["1e-12 kg", "1e-12 kg"]', extra=_DYN_POINT),
        _known("dynamics", _CH2, "dynamics.steps_per_mesh_period=100000000", extra=_DYN_POINT),
        _known("dynamics", _CH2, "dynamics.bearing_damping_pattern=[[[nan, 0.2], [0.2, 0.08]], "
                                 "[[1.0, -0.2], [-0.2, 0.08]]]", extra=_DYN_POINT,
               fault="dynamics.bearing_damping_pattern"),
        _known("dynamics", _CH2, extra=("--speeds", "2000:2000:1", "--pressures", "10,,20bar"),
               fault="--pressures"),
        _known("dynamics", _CH2, extra=("--speeds", "", "--pressures", "20bar"), fault="--speeds"),
    ],
    "modal": [
        _known("modal", _CH2, 'dynamics.density="1e-9 kg/m^3"'),
        _known("modal", _CH2, 'dynamics.mesh_stiffness="1e20 N/m"'),
        _known("modal", _CH2, "dynamics.bearing_damping_pattern=[[[nan, 0.2], [0.2, 0.08]], "
                              "[[1.0, -0.2], [-0.2, 0.08]]]",
               fault="dynamics.bearing_damping_pattern"),
    ],
    "bearing": [],
}
