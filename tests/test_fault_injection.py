"""Allocation failures through Python: MemoryError, nothing kept.

The extension is rebuilt with EW_FAULT_INJECTION=1 (setup.py), which routes
the core's malloc, calloc, realloc and free, and GSL's workspace and solver
allocators, through the counting wrappers of csrc/tests/fault/ew_fault.c.
``tests/fault_sweep.py`` then fails every allocation of every allocating
public function in turn, in a subprocess that imports that build. A build
given in EXPWAVE_FAULT_BUILD is used as it is; otherwise the test builds it
at -O1 (the optimisation of the C harness; the allocations are those of the
-O2 build, call for call) into build/fault-test of the checkout and reuses
it while the key of its inputs (the C sources and headers, setup.py, the
interpreter, NumPy, the compiler, GSL, EW_EXTRA_CFLAGS) is unchanged; the Python files are copied
afresh on every run. The C-level sweep of every entry point is
csrc/tests/fault/test_alloc_fail.c.
"""
import hashlib
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent

pytestmark = pytest.mark.skipif(
    bool(os.environ.get("EXPWAVE_SANITIZED")),
    reason="the fault-injection build is not sanitized; make check-memory runs it on its own")


def _clean_env():
    env = dict(os.environ)
    env.pop("LD_PRELOAD", None)
    env.pop("PYTHONPATH", None)
    return env


#: Added to EW_EXTRA_CFLAGS: the C harness's -O1 (Makefile), no debug
#: information; the allocation calls are the same as at -O2.
FAULT_CFLAGS = "-O1 -g0"


def _toolchain():
    """The versions of the C compiler and of GSL the build uses, best effort."""
    import sysconfig
    cc = (os.environ.get("CC") or sysconfig.get_config_var("CC") or "cc").split()[0]
    out = []
    for cmd in ([cc, "--version"], ["gsl-config", "--version"]):
        try:
            out.append(subprocess.run(cmd, capture_output=True, text=True, timeout=60).stdout)
        except (OSError, subprocess.SubprocessError):
            out.append("")
    return "\0".join(out)


def _build_key(env):
    """Hash of everything the fault-injection build is made from."""
    h = hashlib.sha256()
    files = [ROOT / "setup.py", ROOT / "csrc" / "flags.mk"]
    files += [f for f in sorted((ROOT / "csrc").rglob("*")) if f.suffix in (".c", ".h")
              and (f.parent.name == "fault" or "tests" not in f.relative_to(ROOT).parts)]
    for f in files:
        h.update(str(f.relative_to(ROOT)).encode() + b"\0" + f.read_bytes() + b"\0")
    h.update(f"{sys.executable}\0{sys.version}\0{np.__version__}\0"
             f"{env['EW_EXTRA_CFLAGS']}\0{_toolchain()}".encode())
    return h.hexdigest()


def _build_into(out, env):
    """setup.py build_ext of the fault-injection extension into out."""
    proc = subprocess.run(
        [sys.executable, "setup.py", "-q", "build_ext", "--build-lib", str(out),
         "--build-temp", str(out / "tmp")],
        cwd=ROOT, env=env, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]


def _copy_package(out):
    """The package's Python files (subpackages included), none left over."""
    for f in (out / "expwave").rglob("*.py"):
        f.unlink()
    for f in (ROOT / "expwave").rglob("*.py"):
        target = out / "expwave" / f.relative_to(ROOT / "expwave")
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(f, target)


@pytest.fixture(scope="module")
def fault_build(tmp_path_factory):
    given = os.environ.get("EXPWAVE_FAULT_BUILD")
    if given:
        return Path(given)
    env = _clean_env()
    env["EW_FAULT_INJECTION"] = "1"
    env["EW_EXTRA_CFLAGS"] = (env.get("EW_EXTRA_CFLAGS", "") + " " + FAULT_CFLAGS).strip()
    key = _build_key(env)
    out = ROOT / "build" / "fault-test"
    stamp = out / "build-key"
    try:
        fresh = not (stamp.is_file() and stamp.read_text() == key
                     and any((out / "expwave").glob("_core*.so")))
        if fresh:
            shutil.rmtree(out, ignore_errors=True)
            out.mkdir(parents=True)
    except OSError:                   # a read-only checkout: build for this run only
        out, fresh = tmp_path_factory.mktemp("fault"), True
        stamp = out / "build-key"
    if fresh:
        _build_into(out, env)
        stamp.write_text(key)
    _copy_package(out)
    return out


@pytest.fixture(scope="module")
def sweep(fault_build):
    env = _clean_env()
    env["PYTHONPATH"] = str(fault_build)
    proc = subprocess.run([sys.executable, str(ROOT / "tests" / "fault_sweep.py")],
                          cwd=fault_build, env=env, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout)


def test_the_build_is_the_fault_injection_build(sweep):
    # the wrappers took: each allocating function made allocations
    allocs = {k: v["allocations"] for k, v in sweep["entries"].items()}
    for name in ("beta_min", "x_max", "escape", "composite_energy",
                 "composite_momentum", "simulate"):
        assert allocs[name] > 0, allocs
    assert allocs["coefficients"] == 0


def test_every_failed_allocation_raises_memoryerror_and_frees(sweep):
    problems = {k: v["problems"] for k, v in sweep["entries"].items() if v["problems"]}
    assert not problems
    assert sweep["live_blocks"] == 0


def test_no_reference_leaks_on_the_error_paths(sweep):
    assert sweep["arg_refcount_growth"] == [0, 0]
    # a leaked object per failing call would be 1; measured between -0.0002
    # and +0.002 (a few objects over the 2460 failing calls of 30 sweeps)
    assert sweep["gc_objects_per_failing_call"] < 0.01, sweep
    # one leaked float is 24 bytes, a kept exception with its traceback
    # hundreds: measured about 2 bytes per failing call (dict and free-list
    # growth that levels off)
    assert sweep["traced_bytes_per_failing_call"] < 8.0, sweep
