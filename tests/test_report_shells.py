"""The report's shell figure (gravity_shells.png): the still floor's
particles drawn beside the model from the shipped file
expwave/data/still_floor_particles.npz, which holds the rows of
benchmarks/results/still_floor_shells.md (benchmarks/still_floor_shells.py;
a table rewritten without ``--ship`` fails here)."""
import json

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

from expwave.report import gravity as RG  # noqa: E402
from helpers import load_script  # noqa: E402


def _script():
    return load_script("benchmarks/still_floor_shells.py")


def test_shipped_file_is_the_results_table():
    d = RG.shipped_shells()
    mod = _script()
    fresh = mod.collect()
    assert sorted(k for k in d if k != "meta") == sorted(fresh)
    for k, v in fresh.items():
        np.testing.assert_array_equal(d[k], v, err_msg=k)
    assert d["meta"]["source"] == mod.meta()["source"]


def test_shipped_shells_are_a_released_layer():
    d = RG.shipped_shells()
    L, shells = float(d["layer"]), d["shells"]
    for i, g in enumerate(d["gravity"]):
        t = d[f"t_{i}"]
        assert t[-1] == pytest.approx(d["collapse"][i], rel=1e-5)     # to the model's end
        y = np.array([d[f"shell_{j}_{i}"] for j in range(len(shells))])
        assert np.all(np.diff(y, axis=0) < 0), g         # a lighter shell stands higher
        assert np.all(d[f"top_{i}"] > y[0])
        assert np.all(y[-1] > 0)                         # above the floor
        # near the start the layer is the uniform one: height L - h
        assert np.all(np.abs(y[:, 0] - (L - shells)) < 0.15), (g, y[:, 0])
        assert abs(d[f"z_cm_{i}"][0] - L / 2) < 0.1
        for key in ["top", "z_cm"] + [f"shell_{j}" for j in range(len(shells))]:
            assert np.all(d[f"{key}_err_{i}"] > 0), key


def _markers(fig):
    return sum(len(a.containers) for a in fig.axes)


def test_figure_draws_the_shipped_particles_at_their_setting():
    d = RG.shipped_shells()
    fig, sols = RG.shell_figure(cells=20)
    # every shell, the top and the centre of mass, in each panel
    assert _markers(fig) == len(d["gravity"]) * (len(d["shells"]) + 2)
    assert sorted(sols) == sorted(d["gravity"].tolist())
    other, _ = RG.shell_figure(cells=20, e=0.8)
    assert _markers(other) == 0


def test_shipped_shells_rejects_another_file(tmp_path):
    p = tmp_path / "x.npz"
    np.savez(p, meta=json.dumps({"format": "something else"}))
    with pytest.raises(ValueError, match="not an expwave table of format"):
        RG.shipped_shells(str(p))
