"""The spheres' state out of md_homogeneous (state=True): the frame's
energy and momentum, the box, no overlaps, and the same trajectories."""
import numpy as np
import pytest

import expwave

RUN = dict(solid_fraction=0.3, particles=400, seed=7, t=[0.5, 1.0])


@pytest.fixture(scope="module")
def runs():
    """A rough cooling run with and without the state (same seed)."""
    with_state = expwave.md_homogeneous(0.9, 0.5, state=True, **RUN)
    without = expwave.md_homogeneous(0.9, 0.5, **RUN)
    return with_state, without


def test_state_matches_frame(runs):
    sol, _ = runs
    n, kappa = RUN["particles"], sol.params["kappa"]
    r, v, W = sol.state["r"], sol.state["v"], sol.state["W"]
    assert r.shape == v.shape == W.shape == (n, 3)
    energy = 0.5 * np.sum(v * v) + 0.5 * kappa * np.sum(W * W)
    assert energy == pytest.approx(sol.energy[-1], rel=1e-12)
    assert 0.5 * np.sum(v * v) / (1.5 * n) == pytest.approx(sol.T_tr[-1], rel=1e-12)
    assert np.all(np.abs(v.sum(axis=0)) < 1e-11 * n * np.abs(v).max())
    assert np.all((r >= 0.0) & (r < sol.box))


def test_state_no_overlap(runs):
    sol, _ = runs
    r, L = sol.state["r"], sol.box
    d = r[:, None, :] - r[None, :, :]
    d -= L * np.round(d / L)
    d2 = np.sum(d * d, axis=-1)
    np.fill_diagonal(d2, np.inf)
    assert np.sqrt(d2.min()) > 1.0 - 1e-10


def test_state_leaves_trajectory(runs):
    a, b = runs
    assert b.state is None
    for name in ("T_tr", "T_rot", "energy", "pressure", "collisions", "events", "cluster"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)


@pytest.mark.parametrize("bad", [1, "yes", None, 0.0])
def test_state_keyword_checked(bad):
    with pytest.raises(TypeError, match="state"):
        expwave.md_homogeneous(1.0, solid_fraction=0.1, particles=200, t=[0.1], state=bad)
