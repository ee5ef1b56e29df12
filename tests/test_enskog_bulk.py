"""The Enskog DSMC's bulk against Enskog's Haff law (docs/dsmc.md, "The
Enskog expansion", "The bulk against Haff's law";
benchmarks/enskog_bulk.py).

The homogeneous Enskog box follows Haff's law with g_0 and the a_2
correction to the column's tau = 10; in the column the bulk is hotter
than that law because the gas near the wall expands as it cools, and
Haff's law along the bulk's own measured volume history accounts for it.
"""
import numpy as np
import pytest

import expwave as ew
from helpers import load_script

B = load_script("benchmarks/enskog_bulk.py", "enskog_bulk_bench")


def test_box_follows_enskog_haff_with_a2_to_tau_10():
    t10 = float(B._times([10.0])[0])
    r = ew.dsmc_homogeneous(0.9, t=[0.0, 0.5 * t10, t10], particles=20000,
                            solid_fraction=0.3, replicas=3, seed=26, threads=1)
    T = np.asarray(r.samples["T_tr"])[:, 1:] * r.params["gamma"]
    a2 = float(np.mean(r.a2[1:]))
    assert -0.03 < a2 < 0.0
    ratio = T / B._haff(0.3, r.t[1:], a2)
    err = np.std(ratio, axis=0, ddof=1) / np.sqrt(len(ratio))
    assert np.all(np.abs(np.mean(ratio, axis=0) - 1.0) < 0.003 + 4.0 * err)
    assert np.all(err < 0.004)
    # the law without g_0 is far off: the test can tell the rates apart
    assert np.all(np.mean(T, axis=0) < 0.5 * B._haff(0.0, r.t[1:], a2))


def test_haff_along_a_constant_volume_is_haff():
    t = B._times(B.COLUMN_TAUS)
    a2 = B.a2_sonine(0.9)
    got = B._haff_volume(t, np.ones_like(t), a2, sub=40)
    np.testing.assert_allclose(got, B._haff(B.PHI0, t, a2), rtol=1e-8)


def test_haff_along_an_expanding_volume_is_the_adiabat_without_cooling():
    # with the cooling switched off the parcel follows dT/T = -(2/3) Z dV/V
    t = np.linspace(0.1, 2.0, 8)
    V = 1.0 + 0.05 * t
    T = B._haff_volume(t, V, -16.0 / 3.0, sub=40)     # 1 + 3 a_2/16 = 0: no cooling
    Vf = np.linspace(1.0, V[-1], 20001)
    zf = np.array([B._z_factor(B.PHI0 / v) for v in Vf])
    expect = np.exp(-(2.0 / 3.0) * np.trapezoid(zf / Vf, Vf))
    assert T[-1] == pytest.approx(expect, rel=1e-6)
    assert np.all(np.diff(T) < 0.0)


@pytest.mark.verify
def test_verify_column_bulk_follows_its_own_volume(tmp_path, monkeypatch):
    monkeypatch.setattr(B, "CACHE", str(tmp_path))
    rows, _, _ = B.column_case("default", 4)
    by_tau = {r[0]: r for r in rows}
    for tau in (5.0, 10.0):
        _, V, _, at_rest, own, _ = by_tau[tau]
        err = lambda x: np.std(x, ddof=1) / np.sqrt(len(x))     # noqa: E731
        # the bulk has expanded, and is hotter than Haff at density 1 ...
        assert np.mean(V) > 1.0
        # ... but follows Haff along its own volume within 1 % + 3 errors
        assert abs(np.mean(own) - 1.0) < 0.01 + 3.0 * err(own)
        assert np.mean(at_rest) - np.mean(own) > 0.005
