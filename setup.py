"""Build of expwave._core: the C core in csrc/ plus its CPython binding.

GSL is found through ``gsl-config`` and, failing that, ``pkg-config gsl``.
Without it the build stops with one line saying how to install it.
"""
import glob
import os
import shlex
import shutil
import subprocess
import sys

from setuptools import Extension, setup


def _run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.split()


def gsl_flags():
    """(cflags, libs) for GSL, or exit with an install hint."""
    if shutil.which("gsl-config"):
        try:
            return _run(["gsl-config", "--cflags"]), _run(["gsl-config", "--libs"])
        except (OSError, subprocess.CalledProcessError):
            pass
    if shutil.which("pkg-config"):
        try:
            return _run(["pkg-config", "--cflags", "gsl"]), _run(["pkg-config", "--libs", "gsl"])
        except (OSError, subprocess.CalledProcessError):
            pass
    sys.exit("expwave: GSL was not found (no gsl-config, no pkg-config gsl). "
             "Install it with 'apt-get install libgsl-dev' (Debian/Ubuntu), "
             "'dnf install gsl-devel' or 'brew install gsl', or run 'make test'.")


class _NumpyInclude:
    """Resolve numpy's include directory only when the build needs it."""

    def __str__(self):
        import numpy
        return numpy.get_include()


def extension():
    cflags, libs = gsl_flags()
    extra = shlex.split(os.environ.get("EW_EXTRA_CFLAGS", ""))
    sources = sorted(glob.glob("csrc/*.c")) + sorted(glob.glob("csrc/dsmc/*.c")) + sorted(glob.glob("csrc/py/*.c"))
    return Extension(
        "expwave._core",
        sources=sources,
        include_dirs=["csrc", _NumpyInclude()],
        extra_compile_args=cflags + ["-std=c11", "-O2", "-fno-math-errno",
                                     "-Wall", "-Wextra", "-Wno-unused-parameter"] + extra,
        extra_link_args=libs + shlex.split(os.environ.get("EW_EXTRA_LDFLAGS", "")),
        depends=sorted(glob.glob("csrc/*.h")) + sorted(glob.glob("csrc/py/*.h")),
    )


setup(ext_modules=[extension()])
