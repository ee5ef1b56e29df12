"""The report's dense-gas part: the shipped numbers are the stored tables,
and the figure and caption are drawn from them without runs."""
import os
import pathlib

import numpy as np
import pytest

from expwave.report import _main, dense as D
from expwave.report._captions import dense_caption
from helpers import run_report_part

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_shipped_numbers_are_the_stored_tables():
    parsed = D.parse_results(str(ROOT))
    shipped = D.shipped()
    assert set(parsed) | {"source"} == set(shipped)
    for k, v in parsed.items():
        assert np.array_equal(shipped[k], v), k
    assert "dense_table.md" in shipped["source"] and "dense_particles.md" in shipped["source"]
    # every closure has its dilute row (phi0 = 0) and E_inf grows with phi0 in the model
    for key in {tuple(k) for k in parsed["model_e_beta"]}:
        m = np.all(parsed["model_e_beta"] == key, axis=1)
        assert parsed["model_phi"][m][0] == 0.0
        assert np.all(np.diff(parsed["E_inf"][m]) > 0)
        # h_m = M_inf^2 / (2 E_inf), (56), to the tables' 4-5 digits
        np.testing.assert_allclose(parsed["h_m"][m],
                                   parsed["M_inf"][m] ** 2 / (2 * parsed["E_inf"][m]), rtol=2e-4)


def test_shipped_rejects_another_file(tmp_path):
    p = tmp_path / "x.npz"
    np.savez(p, meta='{"format": "something else"}')
    with pytest.raises(ValueError, match="not an expwave table of format .expwave.dense_answer"):
        D.shipped(str(p))


def test_dense_part_writes_figure_and_caption(tmp_path):
    files, text = run_report_part(_main._dense_part, tmp_path)
    assert [os.path.basename(f) for f in files] == ["dense_answer.png"]
    assert os.path.getsize(files[0]) > 1000
    assert "## The dense gas against the solid fraction" in text
    assert "![dense_answer.png](dense_answer.png)" in text
    # the caption's numbers are those of the shipped data
    d = D.shipped()
    facts = D.report_facts(d)
    assert dense_caption(facts) in text
    smooth = np.all(d["model_e_beta"] == (0.9, -1.0), axis=1)
    gain = d["E_inf"][smooth][-1] / d["E_inf"][smooth][0] - 1
    f = next(f for f in facts["closures"] if f["beta"] == -1.0)
    assert f["E_gain"] == pytest.approx(gain, rel=1e-12)
    p = np.all(d["particles_e_beta"] == (0.9, -1.0), axis=1)
    r = d["KE_particles"][p] / d["KE_model"][p]
    assert (f["ratio_lo"], f["ratio_hi"]) == (pytest.approx(r.min()), pytest.approx(r.max()))
    assert f"E_inf {100 * gain:+.0f} %" in text
