"""The report's MD profiles (md_profiles.png): drawn from the shipped file
expwave/data/md_profiles.npz without runs, whose L1 distances are those of
its own profiles (docs/md.md, "Profiles against the Enskog DSMC")."""
import json
import os

import numpy as np
import pytest

from expwave.report import _main, md as RM
from expwave.solver import _u_l1_distance
from helpers import run_report_part


def _cases(d):
    return [k[:-len("_hmax")] for k in d if k.endswith("_hmax")]


def test_shipped_distances_are_those_of_the_shipped_profiles():
    d = RM.shipped_profiles()
    cases = _cases(d)
    assert sorted(cases) == ["rough_0.1", "rough_0.3", "smooth_0.1", "smooth_0.3"]
    for key in cases:
        m = d[f"{key}_md_dh"]
        assert np.sum(m[:-1]) < d[f"{key}_hmax"] <= np.sum(m)     # the bins up to h_max
        fields = ("u", "rho", "T_tr") + (("theta",) if key.startswith("rough") else ())
        for f in fields:
            for src in ("enskog", "model"):
                if f"{key}_l1_{f}_{src}" not in d:
                    continue
                stored = d[f"{key}_l1_{f}_{src}"]
                a = {"dh": d[f"{key}_{src}_dh"].astype(float),
                     "u": np.nan_to_num(d[f"{key}_{src}_{f}"].astype(float))}
                b = {"dh": m.astype(float), "u": np.nan_to_num(d[f"{key}_md_{f}"].astype(float))}
                assert _u_l1_distance(a, b) == pytest.approx(stored[0], rel=2e-3), (key, f, src)
                assert stored[1] > 0                                  # a bootstrap error
            err = d[f"{key}_md_{f}_err"]
            assert np.all(err[np.isfinite(err)] >= 0)
        # the models' and the particles' u fall toward the vacuum (u < 0 at the front)
        for src in ("md", "enskog", "model"):
            assert d[f"{key}_{src}_u"][0] < 0


def test_shipped_profiles_rejects_another_file(tmp_path):
    p = tmp_path / "x.npz"
    np.savez(p, meta=json.dumps({"format": "something else"}))
    with pytest.raises(ValueError, match="not an expwave table of format .expwave.md_profiles"):
        RM.shipped_profiles(str(p))


def test_md_profiles_part_writes_figure_and_caption(tmp_path):
    files, text = run_report_part(_main._md_profiles_part, tmp_path)
    assert [os.path.basename(f) for f in files] == ["md_profiles.png"]
    assert os.path.getsize(files[0]) > 10_000
    d = RM.shipped_profiles()
    assert "![md_profiles.png](md_profiles.png)" in text
    assert RM.md_profiles_caption(d) in text
    assert "expwave/data/md_profiles.npz" in text and d["meta"]["source"] in text
    u = d["smooth_0.3_l1_u_enskog"]
    assert f"{u[0]:.3f} +- {u[1]:.3f}" in text
