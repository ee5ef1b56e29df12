"""The report's vibrated layer (vibrated_answer.png): drawn from the shipped
file expwave/data/vibrated_answer.npz without runs, which holds the rows of
the benchmark tables it came from (benchmarks/vibrated_answer.py; a table
rewritten without ``--ship`` fails here)."""
import json
import os

import numpy as np
import pytest

from expwave.report import _main, vibrated as RV
from helpers import load_script


def _script():
    return load_script("benchmarks/vibrated_answer.py")


def test_shipped_file_is_the_results_tables():
    d = RV.shipped_answer()
    fresh = _script().collect()
    assert sorted(k for k in d if k != "meta") == sorted(fresh)
    for k, v in fresh.items():
        if v.dtype.kind == "U":
            assert d[k].tolist() == v.tolist(), k
        else:
            np.testing.assert_array_equal(d[k], v, err_msg=k)


def test_shipped_rows_are_consistent():
    d = RV.shipped_answer()
    assert d["gamma"].tolist() == [2, 5, 10, 20] and d["freq"].tolist() == [0.5, 1]
    # a model that collapses or packs has no state to count, and one that
    # reaches a state has no end
    for key in ("dense_ns", "dense_ns_torquato"):
        ended = np.isfinite(d[f"{key}_end"])
        assert np.all(ended == (d[f"{key}_state"] == "packed")), key
        assert np.all(np.isnan(d[f"{key}_fluid"][ended]))
        assert np.all(np.isfinite(d[f"{key}_fluid"][~ended]))
    assert np.all(np.isfinite(d["euler_end"])) and np.all(np.isfinite(d["dense_euler_end"]))
    # the fluidized mass is within the layer, the period-mean count at least the stricter
    for key in ("dsmc", "enskog", "enskog_1600", "md", "dense_ns"):
        f = d[f"{key}_fluid"]
        assert np.all((f[np.isfinite(f)] >= 0) & (f[np.isfinite(f)] <= 10)), key
    for pre in ("enskog_", "layer_"):
        f, m = d[f"{pre}fluid"], d[f"{pre}fluid_mean"]
        ok = np.isfinite(f)
        assert np.all(m[ok] >= f[ok]), pre
    assert np.all(d["layer_fluid_mean"] <= d["layers"][:, None])
    # the phase-resolved count is at least the stricter one (exact), within the layer
    for pre in ("enskog_", "enskog_1600_", "md_", "nseries_"):
        f, p = d[f"{pre}fluid"], d[f"{pre}fluid_phase"]
        ok = np.isfinite(p)
        assert np.any(ok) and np.all(p[ok] >= f[ok]) and np.all(p[ok] <= 10), pre
    # the counts against the particle number hold the 400 and 1600 rows
    j = [list(d["gamma"]).index(g) for g in d["nseries_gamma"]]
    n = list(d["nseries_particles"])
    for q in ("fluid", "fluid_phase", "fluid_mean"):
        np.testing.assert_array_equal(d[f"nseries_{q}"][n.index(400)], d[f"enskog_{q}"][0, j])
        np.testing.assert_array_equal(d[f"nseries_{q}"][n.index(1600)],
                                      d[f"enskog_1600_{q}"][0, j])
    # layer 10 of the layers panel is the Enskog row of the Gamma panels
    j = [list(d["gamma"]).index(g) for g in d["layer_gamma"]]
    np.testing.assert_array_equal(d["layer_fluid"][0], d["enskog_fluid"][0, j])


def test_shipped_answer_rejects_another_file(tmp_path):
    p = tmp_path / "x.npz"
    np.savez(p, meta=json.dumps({"format": "something else"}))
    with pytest.raises(ValueError, match="not an expwave table of format .expwave.vibrated"):
        RV.shipped_answer(str(p))


def test_vibrated_text_writes_figure_and_paragraph(tmp_path):
    written = []
    text = "\n".join(_main._vibrated_text(str(tmp_path), written))
    assert [os.path.basename(f) for f in written] == ["vibrated_answer.png"]
    assert os.path.getsize(written[0]) > 10_000
    d = RV.shipped_answer()
    assert "![vibrated_answer.png](vibrated_answer.png)" in text
    assert RV.vibrated_caption(d) in text
    assert d["meta"]["source"] in text
    e, err = d["enskog_fluid"][0, 3], d["enskog_fluid_err"][0, 3]
    assert f"{e:.3g} +- {err:.2g}" in text
    assert "rho < 3.2" in text and "rho < 6.4" in text      # both definitions stated


def test_caption_follows_the_data():
    d = dict(RV.shipped_answer())
    for key in ("enskog_1600_fluid", "dense_ns_torquato_fluid"):
        d[key] = np.minimum(d[key], 5.0)
    text = RV.vibrated_caption(d)
    assert "no method reaches 6 monolayers by the stricter count" in text
    assert "the particles reach 6-12 monolayers only at Gamma = 20, f = 0.5" in \
        RV.vibrated_caption(RV.shipped_answer())
    for key in ("enskog_fluid_phase", "enskog_1600_fluid_phase", "md_fluid_phase"):
        d[key] = np.minimum(d[key], 5.0)
    assert "no particle method reaches 6 monolayers by the phase-resolved count" in \
        RV.vibrated_caption(d)
