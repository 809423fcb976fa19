"""Environment faults (issue 9): unsafe or failing output targets, a full disk, signals, killed
parents, concurrent and unusable caches. Real processes where the fault is a process's."""

import os
import shutil
import signal
import stat
import subprocess
import sys
import time
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import pytest

from gearpump.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
CH2 = ROOT / "examples" / "ch2_table1.toml"
COARSE = ["--set", 'kinematics.angular_step="2 deg"']
PYTHON = sys.executable


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def env(tmp_path, **extra):
    e = dict(os.environ, PYTHONPATH=str(ROOT / "src"), GEARPUMP_CACHE=str(tmp_path / "cache"))
    e.pop("_GEARPUMP_CACHE_WARNED", None)
    e.update(extra)
    return e


def gearpump(tmp_path, *argv, pre="", **extra):
    """A real ``gearpump`` process; ``pre``: Python run before the CLI (fault injection)."""
    code = f"import sys\n{pre}\nfrom gearpump.cli.main import main\nsys.exit(main(sys.argv[1:]))"
    return subprocess.Popen([PYTHON, "-c", code, *map(str, argv)], cwd=tmp_path,
                            env=env(tmp_path, **extra), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def parts(folder):
    return [p.name for p in Path(folder).iterdir() if p.name.endswith(".part")]


# --- output targets --------------------------------------------------------------------------

@pytest.fixture(autouse=True)
def renames_stay_in_tmp_path(monkeypatch, tmp_path):
    """Safety belt: in this process, no file outside tmp_path may be renamed onto. A regression
    in the target checks then fails the test instead of replacing /dev/null (as root)."""
    def guard(real):
        def guarded(src, dst, *args, **kwargs):
            resolved = Path(os.path.realpath(dst))
            assert resolved.is_relative_to(Path(os.path.realpath(tmp_path))) or \
                resolved.is_relative_to(Path(os.path.realpath(os.environ.get(
                    "GEARPUMP_CACHE", tmp_path)))), f"rename onto {dst} outside the test folder"
            return real(src, dst, *args, **kwargs)
        return guarded

    monkeypatch.setattr(os, "replace", guard(os.replace))
    monkeypatch.setattr(os, "rename", guard(os.rename))


@pytest.mark.parametrize("target", ["/dev/null", "/dev/zero", "/proc/x.nc", "/proc/self/x.nc"])
def test_system_paths_are_refused_and_untouched(capsys, target):
    before = os.lstat(target) if os.path.lexists(target) else None
    code, out, err = run(capsys, "geometry", CH2, *COARSE, "--out", target)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert err.startswith(f'error: --out = "{target}"')
    if before is not None:     # still the same character device, even when run as root
        after = os.lstat(target)
        assert stat.S_ISCHR(after.st_mode) and after.st_rdev == before.st_rdev


def test_a_folder_that_takes_no_file_is_refused_before_computing(capsys, tmp_path,
                                                                 monkeypatch):
    """/proc passes the permission checks for root; the write probe finds it out before the
    LP run starts (nothing computed, so no cache entry either)."""
    monkeypatch.setenv("GEARPUMP_CACHE", str(tmp_path / "cache"))
    code, out, err = run(capsys, "lp", CH2, *COARSE, "--out", "/proc/x.nc")
    assert code == 2 and err.startswith('error: --out = "/proc/x.nc": cannot be written')
    assert not (tmp_path / "cache").exists()


@pytest.mark.parametrize("make, rule", [
    (lambda d: d / "folder", "is a directory"),
    (lambda d: os.mkfifo(d / "fifo.nc") or d / "fifo.nc", "not a regular file"),
    (lambda d: os.symlink("/dev/null", d / "null.nc") or d / "null.nc", "not a regular file"),
    (lambda d: os.symlink(d / "none.nc", d / "dangling.nc") or d / "dangling.nc", "missing file"),
])
def test_targets_that_are_not_regular_files_are_refused(capsys, tmp_path, make, rule):
    (tmp_path / "folder").mkdir()
    target = make(tmp_path)
    code, _, err = run(capsys, "geometry", CH2, *COARSE, "--out", target)
    assert code == 2 and err.startswith("error: --out") and rule in err
    assert parts(tmp_path) == []


def test_a_read_only_file_is_refused_and_kept(capsys, tmp_path):
    target = tmp_path / "old.nc"
    target.write_text("previous result")
    target.chmod(0o444)
    code, _, err = run(capsys, "geometry", CH2, *COARSE, "--out", target)
    assert code == 2 and "read-only" in err and err.startswith("error: --out")
    assert target.read_text() == "previous result"
    code, _, err = run(capsys, "geometry", CH2, *COARSE, "--plot", tmp_path / "fig.png",
                       "--out", tmp_path / "new.nc")
    assert code == 0, err


def test_a_symlink_to_a_regular_file_is_written_through(capsys, tmp_path):
    """The link stays a link; its target (in another folder) is replaced atomically there."""
    other = tmp_path / "elsewhere"
    other.mkdir()
    real = other / "result.nc"
    real.write_text("old")
    link = tmp_path / "link.nc"
    link.symlink_to(real)
    code, out, err = run(capsys, "geometry", CH2, *COARSE, "--out", link)
    assert code == 0, err
    assert link.is_symlink() and Path(os.readlink(link)) == real
    assert real.read_bytes()[:4] == b"\x89HDF"      # a NetCDF-4 file replaced the text
    assert parts(tmp_path) == [] and parts(other) == []


def test_stale_part_files_are_cleaned_and_fresh_ones_kept(capsys, tmp_path):
    target = tmp_path / "r.nc"
    stale, fresh = tmp_path / ".r.nc.abc123.part", tmp_path / ".r.nc.def456.part"
    stale.write_text("left by kill -9")
    fresh.write_text("a run in progress")
    two_hours_ago = time.time() - 7200
    os.utime(stale, (two_hours_ago, two_hours_ago))
    code, _, err = run(capsys, "geometry", CH2, *COARSE, "--out", target)
    assert code == 0, err
    assert not stale.exists() and fresh.exists() and target.exists()


# --- full disk --------------------------------------------------------------------------------

FULL_DISK_SCRIPT = """
set -e
mount -t tmpfs -o size=48k tmpfs "$DISK"
printf 'previous result' > "$DISK/old.nc"
set +e
"$PYTHON" -m gearpump.cli.main geometry "$PUMP" --set 'kinematics.angular_step="2 deg"' \
    --out "$DISK/old.nc" 2> "$REPORT/stderr"
echo $? > "$REPORT/rc"
cat "$DISK/old.nc" > "$REPORT/old"
ls -a "$DISK" > "$REPORT/listing"
"""


def _mount_namespace_available() -> bool:
    if shutil.which("unshare") is None:
        return False
    probe = subprocess.run(["unshare", "-rm", "true"], capture_output=True)
    return probe.returncode == 0


def test_a_full_disk_gives_one_line_and_keeps_the_previous_file(tmp_path):
    """Realistic where a private mount namespace is allowed (a 48 kB tmpfs that the 120 kB
    NetCDF does not fit: ENOSPC from the kernel); elsewhere a file-size limit (RLIMIT_FSIZE:
    EFBIG from the kernel at the same write)."""
    report = tmp_path / "report"
    report.mkdir()
    disk = tmp_path / "disk"
    disk.mkdir()
    if _mount_namespace_available():
        e = env(tmp_path, DISK=str(disk), REPORT=str(report), PYTHON=PYTHON, PUMP=str(CH2))
        subprocess.run(["unshare", "-rm", "sh", "-c", FULL_DISK_SCRIPT], env=e, check=True,
                       timeout=120)
        rc, err = int((report / "rc").read_text()), (report / "stderr").read_text()
        old, listing = (report / "old").read_text(), (report / "listing").read_text().split()
        reason = "No space left on device"
    else:
        import resource

        (disk / "old.nc").write_text("previous result")

        def limit_file_size():
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (48_000, 48_000))

        proc = subprocess.run([PYTHON, "-m", "gearpump.cli.main", "geometry", str(CH2), *COARSE,
                               "--out", str(disk / "old.nc")], env=env(tmp_path),
                              capture_output=True, text=True, preexec_fn=limit_file_size,
                              timeout=120)
        rc, err = proc.returncode, proc.stderr
        old, listing = (disk / "old.nc").read_text(), os.listdir(disk) + [".", ".."]
        reason = "File too large"
    assert rc == 2, err
    assert err.count("\n") == 1 and err.startswith("error: --out") and reason in err
    assert "previous file is unchanged" in err
    assert old == "previous result"
    assert sorted(listing) == [".", "..", "old.nc"]          # no .part left behind


# --- signals and killed parents ---------------------------------------------------------------

SLOW_FSYNC = "import os, time\nos.fsync = lambda fd: time.sleep(60)"


def wait_for(condition, timeout=60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        found = condition()
        if found:
            return found
        time.sleep(0.05)
    raise AssertionError("timed out waiting")


@pytest.mark.parametrize("signum, code", [(signal.SIGTERM, 128 + signal.SIGTERM),
                                          (signal.SIGINT, 130)])
def test_a_signal_while_writing_removes_the_part_file(tmp_path, signum, code):
    """The process is stopped while its .part file is on disk (fsync made slow)."""
    target = tmp_path / "r.nc"
    target.write_text("previous result")
    proc = gearpump(tmp_path, "geometry", CH2, *COARSE, "--out", target, pre=SLOW_FSYNC)
    try:
        wait_for(lambda: parts(tmp_path))
        proc.send_signal(signum)
        _, err = proc.communicate(timeout=30)
    finally:
        proc.kill()
    assert proc.returncode == code, err
    assert parts(tmp_path) == [] and target.read_text() == "previous result"
    assert "Traceback" not in err and err.count("\n") == 1


def children(pid):
    """Process ids whose parent is ``pid`` (Linux /proc)."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                found.append(int(entry.name))
    return found


def alive(pid):
    """Running (not gone, not a zombie waiting for a reaper)."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state not in ("Z", "X")


TWO_CORES = "import os\nos.cpu_count = lambda: 2"


LP_POOL = ["lp", CH2, "--no-cache", "--set", 'kinematics.angular_step="0.4 deg"']  # 64 frames
VALIDATE_POOL = ["validate", ROOT / "examples" / "ch3_table6.toml",
                 ROOT / "examples" / "lp_tests_synthetic.csv"]                     # a row a job


@pytest.mark.parametrize("argv, signum", [(LP_POOL, signal.SIGKILL),
                                          (VALIDATE_POOL, signal.SIGKILL),
                                          (VALIDATE_POOL, signal.SIGTERM)])
def test_workers_die_with_a_killed_parent(tmp_path, argv, signum):
    """SIGKILL: the workers notice (kernel death signal, watchdog); SIGTERM: the parent stops
    its pool on the way out."""
    proc = gearpump(tmp_path, *argv, pre=TWO_CORES)
    workers = []
    try:
        wait_for(lambda: children(proc.pid))
        time.sleep(0.5)
        workers = children(proc.pid)
        os.kill(proc.pid, signum)
        assert proc.wait(timeout=10) in (-signal.SIGKILL, 128 + signal.SIGTERM)
        deadline = time.monotonic() + 5.0
        while any(alive(w) for w in workers) and time.monotonic() < deadline:
            time.sleep(0.05)
        survivors = [w for w in workers if alive(w)]
    finally:
        proc.kill()
        for w in workers:            # never leave an orphan behind, even when the test fails
            if alive(w):
                os.kill(w, signal.SIGKILL)
        proc.communicate(timeout=30)
    assert workers and survivors == []


# --- caches -----------------------------------------------------------------------------------

def test_two_processes_building_the_same_cache_entry_both_succeed(tmp_path):
    argv = ["lp", CH2, *COARSE, "--json"]
    procs = [gearpump(tmp_path, *argv) for _ in range(2)]
    outs = [p.communicate(timeout=300) for p in procs]
    assert [p.returncode for p in procs] == [0, 0], [o[1] for o in outs]
    import json

    a, b = (json.loads(o[0]) for o in outs)
    for key in ("volumetric_efficiency", "mass_balance_error", "ripple_harmonics_pa"):
        assert a[key] == b[key]
    entries = list((tmp_path / "cache" / "lp-tables").iterdir())
    assert [e.suffix for e in entries] == [".npz"]            # one entry, no .part left
    from gearpump.lp.cache import _load

    _load(entries[0], entries[0].stem)                         # intact: no CacheEntryError


def test_an_unusable_cache_costs_one_warning_line(tmp_path):
    """A file where the cache folder should be (other unusable folders: the unit tests)."""
    cache = tmp_path / "not-a-folder"
    cache.write_text("x")
    proc = gearpump(tmp_path, "lp", CH2, *COARSE, "--json", GEARPUMP_CACHE=str(cache))
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert err.count("\n") == 1 and "warning" in err and "computing without it" in err


def test_no_writable_numba_cache_costs_one_warning_line(tmp_path):
    """numba's own failure ("cannot cache function ... no locator available") when no cache
    folder can be used: here only NUMBA_CACHE_DIR is allowed, and it is under /proc."""
    code = ("from gearpump.lp import integrator as h\n"
            "import gearpump.bearings.reynolds\n"
            "import numpy as np\n"
            "law = np.array([0.0, 850.0, 1e5, 1.5e9, 0.0, 1e3, 1e7])\n"
            "print(h.density(1e5, law)[0])")
    proc = subprocess.run([PYTHON, "-c", code], env=env(
        tmp_path, NUMBA_CACHE_DIR="/proc/numba-cache",
        NUMBA_CACHE_LOCATOR_CLASSES="UserProvidedCacheLocator"), capture_output=True,
        text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.count("\n") == 1 and "numba" in proc.stderr
    assert float(proc.stdout) == pytest.approx(850.0)


# --- the pool helper and the CLI's mapping of environment errors --------------------------------

def _job(x):
    import time as _time

    from gearpump.errors import ConvergenceError

    if x == 0:
        raise ConvergenceError("lp.newton_tolerance", "1e-30 Pa", "was not met")
    _time.sleep(30)
    return x


def test_a_failing_job_stops_the_pool_and_its_refusal_arrives_intact():
    from gearpump.errors import ConvergenceError
    from gearpump.parallel import map_in_processes

    start = time.monotonic()
    with pytest.raises(ConvergenceError) as info:
        map_in_processes(_job, [0, 1, 2, 3], workers=2)
    assert time.monotonic() - start < 15            # the sleeping jobs were killed, not awaited
    assert info.value.key == "lp.newton_tolerance" and info.value.value == "1e-30 Pa"
    assert children(os.getpid()) == [] or all(not alive(c) for c in children(os.getpid()))


def test_a_spent_time_budget_stops_the_pool():
    from gearpump.budget import time_budget
    from gearpump.errors import BudgetError
    from gearpump.parallel import map_in_processes

    start = time.monotonic()
    with pytest.raises(BudgetError, match="^max_time = "), time_budget(1.0):
        map_in_processes(_job, [1, 2, 3, 4], workers=2)     # each job would take 30 s
    assert time.monotonic() - start < 15


@pytest.mark.parametrize("exc, text", [
    (OSError(28, "No space left on device", "/data/run.nc"),
     "error: /data/run.nc: No space left on device"),
    (PermissionError(13, "Permission denied", "/etc/tests.csv"),
     "error: /etc/tests.csv: Permission denied"),
    (MemoryError(), "error: memory:"),
    (BrokenProcessPool("a child process terminated abruptly"),
     "error: worker process:"),
])
def test_environment_errors_are_one_line_exit_2(capsys, monkeypatch, exc, text):
    import gearpump.cli.check as check

    def fail(args):
        raise exc

    monkeypatch.setattr(check, "run", fail)
    code, out, err = run(capsys, "check", CH2)
    assert code == 2 and err.startswith(text) and err.count("\n") == 1


def test_the_numba_cache_check_covers_every_cached_jit_module():
    """jit_cache probes the __pycache__ of JIT_PACKAGES: every module compiled with
    cache=True must live in one of them."""
    import re

    from gearpump.jit_cache import JIT_PACKAGES

    package = ROOT / "src" / "gearpump"
    decorator = re.compile(r"^\s*@(numba\.)?n?jit\([^)]*cache=True", re.M)
    cached = {p.relative_to(package).parts[0] for p in package.rglob("*.py")
              if decorator.search(p.read_text())}
    assert cached and cached <= set(JIT_PACKAGES)
