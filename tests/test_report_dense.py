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
    # and the particles' terminal gain, from their dilute row to their largest phi0
    t = np.all(d["terminal_e_beta"] == (0.9, -1.0), axis=1)
    phi, E = d["terminal_phi"][t], d["E_inf_particles"][t]
    pg = E[np.argmax(phi)] / E[phi == 0.0][0] - 1
    assert f["E_gain_particles"] == pytest.approx(pg, rel=1e-12)
    assert f"particles' E_inf {100 * pg:+.0f} +- " in text


def test_shipped_particle_terminal_values():
    """The particles' E_inf, M_inf and h_m (tau = 100 plus the remainder)
    are shipped for both closures with their dilute rows, h_m is
    M_inf^2/(2 E_inf) to the printed digits, and E_inf lies above the
    particles' own KE at tau = 10 (the independent runs of the first table)."""
    d = D.shipped()
    keys = {tuple(k) for k in d["terminal_e_beta"]}
    assert keys == {(0.9, -1.0), (0.9, 0.5)}
    for key in keys:
        t = np.all(d["terminal_e_beta"] == key, axis=1)
        assert 0.0 in d["terminal_phi"][t]
        E, M, h = (d[q + "_particles"][t] for q in ("E_inf", "M_inf", "h_m"))
        np.testing.assert_allclose(h, M ** 2 / (2 * E), rtol=3e-3)
        for q in ("E_inf", "M_inf", "h_m"):
            err = d[q + "_particles_err"][t]
            assert np.all(np.isfinite(err)) and np.all(err > 0)
            assert np.all(err < 0.2 * d[q + "_particles"][t])
        p = np.all(d["particles_e_beta"] == key, axis=1)
        for phi, e in zip(d["terminal_phi"][t], E):
            ke = d["KE_particles"][p][d["particles_phi"][p] == phi]
            assert len(ke) == 1 and e > ke[0]


def test_parse_without_the_particle_terminal_section(tmp_path):
    """A results file without the section "At tau = 100" gives empty
    terminal arrays, and the figure and its facts still draw."""
    res = tmp_path / "benchmarks" / "results"
    res.mkdir(parents=True)
    src = ROOT / "benchmarks" / "results"
    (res / "dense_table.md").write_text((src / "dense_table.md").read_text())
    text = (src / "dense_particles.md").read_text().split("\n## At tau = 100")[0]
    (res / "dense_particles.md").write_text(text)
    d = D.parse_results(str(tmp_path))
    assert d["terminal_phi"].shape == (0,) and d["E_inf_particles"].shape == (0,)
    assert set(d) == set(D.parse_results(str(ROOT)))
    d["source"] = "test"
    _, facts = D.report_figure(None, d)
    assert all("E_gain_particles" not in f for f in facts["closures"])
