"""Stored solver runs (tests/data/reference_runs.npz) against fresh ones.

On the build that made the archive (same compiler, C library and machine,
recorded in it) every field, diagnostic and counter must be identical bit
for bit: a refactoring of the solver must not change a single rounding.
On another build the compiler may contract or reorder floating-point
operations and the C library's pow/log1p/expm1 may differ by an ulp; the
comparison then allows a relative difference of REL_OTHER_BUILD of each
quantity's largest magnitude and equal integer counters except the
Riemann fallbacks (a face next to a switching threshold may go either
way).  That tolerance is an assumption about how far rounding differences
grow over a few hundred steps, not a measured bound.
"""
import json
import os
import platform
import sys

import numpy as np
import pytest

import expwave

HERE = os.path.dirname(__file__)
sys.path.insert(0, os.path.join(HERE, "data"))
import make_reference_runs as ref  # noqa: E402

PATH = os.path.join(HERE, "data", "reference_runs.npz")
REL_OTHER_BUILD = 1e-6


@pytest.fixture(scope="module")
def stored():
    with np.load(PATH, allow_pickle=False) as z:
        data = {k: z[k].copy() for k in z.files}
    meta = json.loads(str(data.pop("meta")))
    return meta, data


@pytest.fixture(scope="module")
def fresh():
    return ref.compute()


def same_build(meta):
    b = meta["build"]
    return (b["compiler"] == expwave._core.compiler
            and b["libc"] == " ".join(platform.libc_ver())
            and b["machine"] == platform.machine())


def test_archive_is_small_and_complete(stored):
    meta, data = stored
    assert os.path.getsize(PATH) < 1_000_000
    assert [n for n, _ in meta["runs"]] == [n for n, _ in ref.RUNS]
    for name, _ in ref.RUNS:
        for q in ref.FIELDS + ref.SCALARS + ("info",):
            assert f"{name}/{q}" in data


@pytest.mark.parametrize("name", [n for n, _ in ref.RUNS])
def test_reference_run(name, stored, fresh):
    meta, data = stored
    exact = same_build(meta)
    for q in ref.FIELDS + ref.SCALARS + ("info",):
        key = f"{name}/{q}"
        a, b = fresh[key], data[key]
        assert a.shape == b.shape, f"{key}: {a.shape} != {b.shape}"
        if exact:
            # bit for bit, NaN patterns included
            assert np.array_equal(a.view(np.uint64) if a.dtype == np.float64 else a,
                                  b.view(np.uint64) if b.dtype == np.float64 else b), (
                f"{key}: differs from the stored run, largest difference "
                f"{np.max(np.abs(a.astype(float) - b.astype(float)))}")
        elif q == "info":
            keep = [i for i, c in enumerate(meta["counters"])
                    if c not in ("fallbacks", "dt_min", "dt_max")]
            assert np.array_equal(a[keep], b[keep]), key
        else:
            scale = np.max(np.abs(b)) if b.size else 0.0
            assert np.allclose(a, b, rtol=0, atol=REL_OTHER_BUILD * scale), key
