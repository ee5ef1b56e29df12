"""The solver at the vacuum edge, at extreme end times, and the small
things of its Python interface (docs/solver.md)."""
import numpy as np
import pytest

import expwave
from test_solver import classical_means

G53, G43 = 5.0 / 3.0, 4.0 / 3.0


def _faces(sol, k=-1):
    return np.concatenate([[0.0], np.cumsum(sol.dh[k])])


# ------------------------------------------------------------ the vacuum edge
@pytest.mark.parametrize("g,d,t", [(G53, 0.0, 100.0), (G53, 1.0, 99.0), (G43, 0.3, 50.0),
                                   (G53, 1.0, 1e6)])
@pytest.mark.parametrize("N", [200, 800])
def test_front_moves_at_the_escape_speed(g, d, t, N):
    """The particle h = 0 keeps u = -2/(gamma-1) for every delta and t, so
    X(0, t) = -2 t/(gamma-1) (docs/solver.md); before the exact front law
    the front was 2-4 % too fast at every N."""
    s = expwave.simulate(g, d, t, cells=N)
    assert s.front[-1] / t == pytest.approx(-2.0 / (g - 1.0), rel=1e-12)
    Xf = s.front[-1] + np.concatenate([[0.0], np.cumsum(s.dh[-1] / s.rho[-1])])
    np.testing.assert_allclose(s.X[-1], 0.5 * (Xf[1:] + Xf[:-1]), rtol=0,
                               atol=1e-12 * t)


@pytest.mark.parametrize("N", [200, 800])
def test_eulerian_faces_against_13(N):
    """delta = 0: the Eulerian face positions against X = -U t + 4 t z^(1/4)
    of (13) (gamma = 5/3, z = h/t).  Measured: at most 7.8e-3 t (N = 200)
    and 1.1e-2 t (800), in faces 1-2; before: 0.13 t and 0.12 t."""
    t = 1.0
    s = expwave.simulate(G53, 0.0, t, cells=N)
    hf = _faces(s)
    Xf = s.front[-1] + np.concatenate([[0.0], np.cumsum(s.dh[-1] / s.rho[-1])])
    z = np.minimum(hf / t, 1.0)
    Xe = -3.0 * t + 4.0 * t * z ** 0.25 + np.maximum(hf - t, 0.0)
    assert np.max(np.abs(Xf - Xe)) / t < 1.5e-2


def _edge_mean(s, m):
    """Mass average of u over the first m cells."""
    return np.sum(s.u[-1][:m] * s.dh[-1][:m]) / np.sum(s.dh[-1][:m])


def test_edge_velocity_converges_delta0():
    """The velocity of the gas next to the vacuum (mass average over the
    first 4 cells at N = 200, the same mass at every N: the graded meshes
    are nested) against (13): within 1e-4 relative at N = 200 (measured
    7e-5; before 4.7e-3) and observed order >= 1 from N = 800 on
    (measured 1.38, 1.64)."""
    t, errs = 1.0, []
    for N in (200, 800, 1600, 3200):
        s = expwave.simulate(G53, 0.0, t, cells=N)
        m = 4 * N // 200
        hf = _faces(s)[:m + 1]
        ue = classical_means(G53, t, hf)[1]
        ex = np.sum(ue * s.dh[-1][:m]) / np.sum(s.dh[-1][:m])
        errs.append(abs(_edge_mean(s, m) - ex) / abs(ex))
    print("edge velocity errors", errs)
    assert errs[0] < 1e-4
    p = np.log2(np.array(errs[1:-1]) / np.array(errs[2:]))
    assert np.all(p >= 1.0), p


def test_edge_velocity_converges_delta1():
    """The same at delta = 1, tau = 100 by successive differences: they
    fall with order >= 1 (measured 1.14) and the N = 200 value is within
    0.1 % of the N = 3200 one (measured 7.6e-4; before the vacuum-edge
    profile 4.8e-3)."""
    vals = []
    for N in (200, 800, 1600, 3200):
        s = expwave.simulate(G53, 1.0, 99.0, cells=N)
        vals.append(_edge_mean(s, 4 * N // 200))
    d1, d2 = abs(vals[2] - vals[1]), abs(vals[3] - vals[2])
    print("edge velocity", vals)
    assert np.log2(d1 / d2) >= 1.0
    assert abs(vals[0] - vals[3]) / abs(vals[3]) < 1e-3


def test_first_cell_velocity_bound():
    """Cell 0 itself: the graded mesh shows it the same piece of the
    self-similar start at every N, so its own error does not fall with N
    (measured +0.012, +0.014, +0.011, +0.006 for N = 200 ... 12800;
    before the vacuum-edge profile -0.074 ... -0.106, beyond the escape
    speed).  It stays below 1 % of U and inside the escape speed."""
    for N in (200, 800):
        s = expwave.simulate(G53, 0.0, 1.0, cells=N)
        ue = classical_means(G53, 1.0, _faces(s)[:2])[1][0]
        assert abs(s.u[-1][0] - ue) < 0.01 * 3.0
        assert s.u[-1][0] > -3.0
