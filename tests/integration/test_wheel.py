"""The wheel is what users get (issue 10, item 7): it is built from a copy of the sources,
installed NOT editable into a fresh virtual environment, and run from a folder outside the
source tree; its package data are real files, equal byte for byte to ``examples/``.

The fresh environment reuses the third-party packages of the interpreter running the tests
through a ``.pth`` line (nothing is downloaded). A path added by a ``.pth`` line is not itself a
site folder, so the editable-install hook of the development environment is not processed
there: the ``gearpump`` imported is the installed wheel, which the test checks.

``gearpump demo`` itself is not run: a fresh install compiles the numba kernels and builds the
LP tables, 63 s from this wheel on two shared cores (56 s even at a 1 deg step; 49 s in the
development tree with warm numba caches), more than this test's budget. The same shipped
files and the same lookup (:func:`gearpump.cli.demo.example_path`) are exercised instead by
``geometry`` on the shipped Table 6 pump, ``fit-drag`` on the shipped CSV and Table 1 pump, and a
short Python session; their outputs must equal the source tree's for the same inputs.
"""

import email
import json
import os
import shutil
import stat
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from gearpump._version import __version__
from gearpump.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
PACKAGE_DATA = ROOT / "src" / "gearpump" / "data"
SHIPPED_SUFFIXES = (".toml", ".csv")   # what examples/ ships; its generator scripts stay out
SHIPPED_FOLDERS = ("flow_maps",)       # sub-folders of examples/ whose data files ship too


def shipped_names() -> list[str]:
    names = [p.name for p in EXAMPLES.iterdir() if p.suffix in SHIPPED_SUFFIXES]
    for sub in SHIPPED_FOLDERS:
        names += [f"{sub}/{p.name}" for p in (EXAMPLES / sub).iterdir()
                  if p.suffix in SHIPPED_SUFFIXES]
    return sorted(names)


def test_package_copy_of_the_examples_equals_examples_folder():
    """examples/ is the source; src/gearpump/data/examples/ is its shipped copy, a real folder."""
    copy = PACKAGE_DATA / "examples"
    assert not copy.is_symlink() and copy.is_dir()
    assert sorted(p.relative_to(copy).as_posix() for p in copy.rglob("*") if p.is_file()) \
        == shipped_names(), ("refresh it: cp examples/*.toml examples/*.csv "
                             "src/gearpump/data/examples/; cp examples/flow_maps/*.csv "
                             "src/gearpump/data/examples/flow_maps/")
    for name in shipped_names():
        assert (copy / name).read_bytes() == (EXAMPLES / name).read_bytes(), \
            f"{name} differs: cp examples/{name} src/gearpump/data/examples/"


def _setuptools_for_pep639() -> bool:
    try:
        import setuptools
    except ImportError:
        return False
    return int(setuptools.__version__.split(".")[0]) >= 77


def _third_party_dirs() -> list[str]:
    """The site folders this interpreter imports numpy & co. from, none holding a gearpump."""
    dirs = []
    for entry in sys.path:
        path = Path(entry)
        if path.name in ("site-packages", "dist-packages") and path.is_dir() \
                and not (path / "gearpump" / "__init__.py").exists() and entry not in dirs:
            dirs.append(entry)
    return dirs


def _run(argv, cwd, env, timeout=120):
    proc = subprocess.run([str(a) for a in argv], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout)
    assert proc.returncode == 0, f"{argv}\n{proc.stdout}\n{proc.stderr}"
    return proc.stdout


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    """(wheel path, python of a fresh venv with the wheel installed, clean env, outside cwd)."""
    work = tmp_path_factory.mktemp("wheel")
    src = work / "src-copy"                   # an in-tree build would leave build/ behind
    src.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE"):
        (src / name).write_bytes((ROOT / name).read_bytes())
    shutil.copytree(ROOT / "src", src / "src", symlinks=True,
                    ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    env["GEARPUMP_CACHE"] = str(work / "gpcache")
    dist = work / "dist"
    # with setuptools >= 77 here (the test extra) the build needs no network; else pip fetches it
    no_isolation = ["--no-build-isolation"] if _setuptools_for_pep639() else []
    _run([sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", *no_isolation,
          "-w", dist, src], cwd=work, env=env, timeout=300)
    (wheel,) = dist.glob("gearpump-*.whl")
    venv = work / "venv"
    _run([sys.executable, "-m", "venv", "--without-pip", venv], cwd=work, env=env)
    python = venv / "bin" / "python"
    purelib = _run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                   cwd=work, env=env).strip()
    Path(purelib, "_dev_env_site_packages.pth").write_text("\n".join(_third_party_dirs()) + "\n")
    _run([sys.executable, "-m", "pip", "--python", python, "install", "-q", "--no-deps",
          "--no-index", wheel], cwd=work, env=env)
    outside = work / "elsewhere"
    outside.mkdir()
    return wheel, venv, env, outside


def test_wheel_holds_real_data_files_license_and_the_version(built):
    wheel, *_ = built
    with zipfile.ZipFile(wheel) as zf:
        infos = {i.filename: i for i in zf.infolist()}
        for name in shipped_names():
            info = infos[f"gearpump/data/examples/{name}"]
            assert not stat.S_ISLNK(info.external_attr >> 16), f"{name} is a symlink in the wheel"
            assert zf.read(info) == (EXAMPLES / name).read_bytes()
        assert zf.read("gearpump/data/bearing_corrections.json") == \
            (PACKAGE_DATA / "bearing_corrections.json").read_bytes()
        assert "gearpump/py.typed" in infos
        dist_info = f"gearpump-{__version__}.dist-info"
        meta = email.message_from_bytes(zf.read(f"{dist_info}/METADATA"))
        assert zf.read(f"{dist_info}/licenses/LICENSE") == (ROOT / "LICENSE").read_bytes()
    assert meta["Version"] == __version__
    assert meta["License-Expression"] == "MIT"           # PEP 639
    assert meta["License-File"] == "LICENSE"


def test_installed_wheel_runs_outside_the_source_tree(built, capsys):
    _wheel, venv, env, outside = built
    python, gearpump = venv / "bin" / "python", venv / "bin" / "gearpump"
    assert _run([gearpump, "--version"], outside, env).strip() == f"gearpump {__version__}"
    session = _run([python, "-c", (
        "import importlib.metadata, json, gearpump\n"
        "from gearpump.bearings.analytic import corrected_force\n"
        "from gearpump.cli.demo import example_path\n"
        "from gearpump.config import load_pump_file\n"
        "from gearpump.studies.geometry import run_geometry\n"
        "pump = load_pump_file(example_path('ch3_table6.toml'))\n"
        "geo = run_geometry(pump).to_dict()\n"
        "print(json.dumps({'file': gearpump.__file__, 'example': str(example_path('x')),\n"
        "  'version': importlib.metadata.version('gearpump'), 'name': pump.pump.name,\n"
        "  'displacement': geo['displacement_m3_per_rev'],\n"
        "  'force': [float(f) for f in corrected_force(0.5, 1.0)]}))\n")], outside, env)
    got = json.loads(session)
    site = Path(got["file"]).resolve()
    assert site.is_relative_to(venv.resolve()), f"imported {site}, not the installed wheel"
    assert Path(got["example"]).resolve().is_relative_to(venv.resolve())
    assert got["version"] == __version__

    from gearpump.bearings.analytic import corrected_force
    from gearpump.config import load_pump_file
    from gearpump.studies.geometry import run_geometry

    pump = load_pump_file(EXAMPLES / "ch3_table6.toml")
    assert got["name"] == pump.pump.name
    assert got["displacement"] == run_geometry(pump).to_dict()["displacement_m3_per_rev"]
    assert got["force"] == [float(f) for f in corrected_force(0.5, 1.0)]

    shipped = Path(got["example"]).parent
    _the_facade_example_equals_the_cli(python, gearpump, shipped, outside, env)
    for argv in (["geometry", "{}/ch3_table6.toml", "--json"],
                 ["fit-drag", "{}/drag_tests_synthetic.csv", "--pump", "{}/ch2_table1.toml", "--json"]):
        installed = json.loads(_run([gearpump, *(a.format(shipped) for a in argv)], outside, env))
        assert main([a.format(EXAMPLES) for a in argv]) == 0
        source = json.loads(capsys.readouterr().out)
        for d in (installed, source):
            d.pop("source", None)                       # the pump file's path
        assert installed == source, argv[0]


#: the issue-10 facade example on the shipped pump, at the coarsest LP step (CI time)
FACADE = """
import json, sys, time
import gearpump as gp
t0 = time.perf_counter()
pump = gp.load_pump(sys.argv[1])
pump2 = pump.replace({"operating.speed": "1500 rpm", "casing.radial_clearance": "30 um",
                      "kinematics.angular_step": "2 deg"})
geo = gp.run_geometry(pump)
lp = gp.run_lp(pump2)
loads = gp.run_loads(lp, method="CM")
brg = gp.run_bearing(diameter=0.02, length=0.02, radial_clearance=20e-6, viscosity=0.018,
                     speed_rpm=3020, load=2000.0)
fig = lp.plot()
print(json.dumps({"lp": lp.summary(), "loads": loads.summary(), "bearing": brg.summary(),
                  "figure": type(fig).__name__, "seconds": time.perf_counter() - t0}))
"""


def _the_facade_example_equals_the_cli(python, gearpump, shipped, outside, env):
    """The facade example runs from the installed wheel, and its summaries equal the
    installed CLI's --json for the same inputs (wall times aside)."""
    pump = str(shipped / "ch3_table6.toml")
    got = json.loads(_run([python, "-c", FACADE, pump], outside, env))
    assert got["figure"] == "Figure"
    sets = ["--set", 'operating.speed="1500 rpm"', "--set", 'casing.radial_clearance="30 um"',
            "--set", 'kinematics.angular_step="2 deg"']
    cli = {"lp": json.loads(_run([gearpump, "lp", pump, *sets, "--json"], outside, env)),
           "loads": json.loads(_run([gearpump, "loads", pump, *sets, "--json"], outside, env)),
           "bearing": json.loads(_run([gearpump, "bearing", "--diameter", "20 mm", "--length",
                                       "20 mm", "--radial-clearance", "20 um", "--viscosity",
                                       "18 mPa*s", "--speed", "3020 rpm", "--load", "2 kN",
                                       "--json"], outside, env))}
    for name, summary in cli.items():
        summary.pop("files", None)
        for d in (summary, got[name]):
            for key in [k for k in d if "time" in k]:
                d.pop(key)
        # the bearing's speed reaches SI by 3020 * 2 pi / 60 in the API and by pint in the
        # CLI: the last bit of a float may differ
        assert _close(got[name], summary), name


def _close(a, b, rel=1e-12) -> bool:
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_close(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(map(_close, a, b))
    if isinstance(a, float) and isinstance(b, (int, float)):
        return abs(a - b) <= rel * max(abs(a), abs(b), 1e-300)
    return a == b
