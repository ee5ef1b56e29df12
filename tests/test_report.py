"""The analyses and the report (quick mode: coarse solver runs)."""
import math
import os
import re
import subprocess
import sys

import numpy as np
import pytest

import expwave
from expwave.report.analyses import Study, terminal_from_series


def test_terminal_extrapolation_of_a_known_series():
    """A series E - A tau^-p with p = gamma - 1 is extrapolated to E."""
    gamma = 4.0 / 3.0
    tau = np.logspace(0.25, 8, 32)
    ke = 0.5 - 0.2 * tau ** -(gamma - 1)
    E, err, p = terminal_from_series(tau, ke, gamma)
    assert abs(E - 0.5) < 1e-10 and err < 1e-10
    assert p == pytest.approx(gamma - 1, rel=1e-9)
    # a slower true exponent than gamma - 1: the error bar covers the truth
    ke = 0.5 - 0.2 * tau ** -0.3
    E, err, _ = terminal_from_series(tau, ke, gamma)
    assert abs(E - 0.5) <= err + 1e-12


def test_terminal_energy_is_bracketed_and_below_the_bound():
    s = Study(cells=200, terminal_cells=400, terminal_tau=1e8)
    for g in (4.0 / 3.0, 5.0 / 3.0):
        T = s.terminal(g)
        assert T.E_lower <= T.E_upper
        assert T.E_lower <= T.E_inf + T.E_err
        assert T.E_inf - T.E_err <= T.E_upper
        assert T.E_upper <= 1.0 / (2 * g * (g - 1)) + 1e-12      # the energy bound of (8)
        assert T.M_solver == pytest.approx(1.0 / g, rel=1e-12)   # exact momentum
        # the composite formula's E_inf is far above the model's
        assert expwave.escape(g).E_inf > 3 * T.E_inf


def test_study_terminal_is_solve_terminal():
    """Study.terminal is the three-resolution method of solve_terminal at the
    study's settings (memoised runs), and agrees with the shipped table."""
    from expwave.tables import solve_terminal
    s = Study(cells=200, terminal_cells=400, terminal_tau=1e8)
    assert s.terminal_resolutions() == (200, 400, 800)
    for g in (4.0 / 3.0, 5.0 / 3.0):
        T = s.terminal(g)
        R = solve_terminal(g, cells=(200, 400, 800), tau_max=1e8)
        assert (T.E_inf, T.E_err, T.E_lower, T.E_upper) == (R.E_inf, R.E_err, R.E_lower, R.E_upper)
        assert T.solver["cells"] == (200, 400, 800)
        tab = expwave.terminal(g)
        assert abs(T.E_inf - tab.E_inf) <= T.E_err + tab.E_inf_err
    assert s.terminal(5.0 / 3.0) is s.terminal(5.0 / 3.0)      # computed once


@pytest.mark.parametrize("kw", [{"terminal_cells": 401}, {"terminal_cells": 2},
                                {"terminal_tau": 100.0}, {"terminal_tau": 1e50}])
def test_study_rejects_bad_terminal_settings(kw):
    with pytest.raises(ValueError, match=next(iter(kw))):
        Study(**kw)


def test_import_expwave_imports_no_matplotlib():
    """The library does not load the report (nor Matplotlib) on import."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([root, os.environ.get("PYTHONPATH", "")]))
    code = ("import sys, expwave; print(sorted(m for m in sys.modules if m == 'matplotlib' "
            "or m.startswith(('matplotlib.', 'expwave.report'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, cwd=root, check=True)
    assert out.stdout.strip() == "[]", out.stdout


def test_library_modules_do_not_import_the_report():
    """No module of the library (all but the command line) imports expwave.report."""
    import ast
    pkg = os.path.dirname(expwave.__file__)
    for name in sorted(os.listdir(pkg)):
        if not name.endswith(".py") or name in ("cli.py", "__main__.py"):
            continue
        tree = ast.parse(open(os.path.join(pkg, name)).read())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                mod = "." * node.level + (node.module or "")
                names = [a.name for a in node.names]
                assert not (mod in (".report", "expwave.report") or mod.startswith(
                    (".report.", "expwave.report.")) or (mod in (".", "expwave") and "report" in names)), \
                    f"{name} imports {mod}"
            elif isinstance(node, ast.Import):
                assert not any(a.name.startswith("expwave.report") for a in node.names), name


def _cell_counts(text):
    """The resolutions a text names: every "a/b/c cells" and "a/b/c below"."""
    return {m for m in re.findall(r"(\d+(?:/\d+)+) (?:cells|below)", text)}


def test_table_source_follows_the_table_metadata():
    from expwave.report._main import table_source
    from expwave.tables import terminal_table
    meta = terminal_table().meta
    cm = meta["cells"]
    want = {"/".join(map(str, cm[k])) for k in ("cells", "cells_below", "cells_coarsest") if k in cm}
    assert _cell_counts(table_source()) == want
    assert meta["tau_max_rule"] in table_source()
    other = {"cells": {"cells": [100, 200, 400]}, "tau_max_rule": "1e20"}
    assert _cell_counts(table_source(other)) == {"100/200/400"} and "1e20" in table_source(other)


#: The SI scene of the command line's report options: the paper's rough case
#: (e = 0.9, beta = 1), a free layer of 8 monolayers of 1 mm glass beads.
SCENE_ARGS = ["report", "--e", "0.9", "--beta", "1", "--monolayers", "8", "--bottom", "vacuum",
              "--diameter", "1e-3", "--particle-density", "2500", "--solid-fraction", "0.05",
              "--temperature", "0.01"]


@pytest.fixture(scope="module")
def rough_report(tmp_path_factory):
    """One quick report of the rough case with the scene options of
    SCENE_ARGS, shared by the tests of the whole report and of the options:
    (run_report's result, output folder, what it printed, the scene, its
    layer)."""
    import contextlib
    import io
    from expwave.cli import _parser, _report_scene
    from expwave.report import run_report
    args = _parser().parse_args(SCENE_ARGS)
    scene, layer = _report_scene(args)
    out = tmp_path_factory.mktemp("report")
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        res = run_report(e=args.e, beta=args.beta, out=str(out), quick=True, layer=layer,
                         bottom=args.bottom, scene_si=scene)
    return res, out, printed.getvalue(), scene, layer


def test_report_quick_rough_spheres(rough_report):
    """The paper's rough case (e = 0.9, beta = 1; gamma = 1.286, where finite
    layers do not converge to 1e-6 by tau = 1e16) writes the whole report."""
    from expwave.report._main import table_source
    out, tmp_path, printed = rough_report[:3]
    names = {os.path.basename(p) for p in out["files"]}
    for n in ("fig3_characteristics.png", "fig4_escape_velocity.png", "fig5_escape_coefficients.png",
              "fig6_escape_energy.png", "fig7_escape_mass.png", "fig8_energy.png",
              "profiles.png", "composite_error.png", "energy_budget.png", "tail_expansion.png",
              "layers_escape.png", "summary.md"):
        assert n in names
        assert os.path.getsize(tmp_path / n) > 1000
    assert names == set(os.listdir(tmp_path))
    text = (tmp_path / "summary.md").read_text()
    for needle in ("1.38326", "1.87113", "3.07", "about 6", "about 12", "## Finite layers"):
        assert needle in text
    rows = {r[0]: r for r in out["rows"]}
    assert rows["E_inf delta, smooth spheres (54a)"][2] == "1.38326"
    # provenance: the fresh runs' resolutions from the study, the curves' from the table
    res = "/".join(map(str, out["study"].terminal_resolutions()))
    assert f"({res} cells to tau" in text
    for name in ("fig5_escape_coefficients.png", "fig6_escape_energy.png", "fig7_escape_mass.png"):
        assert out["captions"][name].endswith(table_source())
    assert f"with {out['study'].cells} cells" in out["captions"]["fig3_characteristics.png"]
    named = set().union(*(_cell_counts(c) for c in out["captions"].values())) | _cell_counts(text)
    assert named <= _cell_counts(table_source()) | {res}
    # the time table lists every part, the layers' too, and the total
    timing = text[text.index("## Time per part"):]
    for part in ("solver: field run", "figures", "summary", "finite layers", "total"):
        assert f"| {part} |" in timing
    assert f"and {sum(n.endswith('.png') for n in names)} figures" in printed


def test_particle_part_counts_its_figures_on_a_rerun(tmp_path, monkeypatch):
    """The files of the particle part are those it writes, also when they exist."""
    from expwave.report import _main, particles

    def fake_study(out, budget, with_captions):
        for n in ("particles_a.png", "particles_b.png"):
            (tmp_path / n).write_bytes(b"png")
        return "table\n", {"particles_a.png": "A", "particles_b.png": "B"}
    monkeypatch.setattr(particles, "particle_study", fake_study)
    path = tmp_path / "summary.md"
    path.write_text("")
    log = _main._Log()
    for _ in range(2):
        files = _main._particle_part(str(tmp_path), str(path), log)
        assert sorted(os.path.basename(f) for f in files) == ["particles_a.png", "particles_b.png"]
    assert [p for p, _ in log.parts].count("particle simulation (DSMC) against the model") == 2


def test_cli_rejects_bad_scene(capsys):
    from expwave.cli import main
    assert main(["report", "--e", "1.5", "--out", os.devnull]) == 2
    assert "e must be" in capsys.readouterr().err


def test_report_scene_options_and_layers(rough_report):
    """The command line's scene options reach the report: the scene in SI
    units, the rows of the scene and of its free layer of 8 monolayers."""
    _, tmp_path, _, scene, layer = rough_report
    assert layer == 8.0 and scene.bottom == "vacuum"
    assert (scene.e, scene.beta) == (0.9, 1.0)
    text = (tmp_path / "summary.md").read_text()
    assert "h_m for the scene (e = 0.9, beta = 1)" in text
    assert "## The scene in SI units" in text and "## Finite layers: what escapes" in text
    assert scene.describe() in text
    assert "         8  vacuum" in text
    assert os.path.getsize(tmp_path / "layers_escape.png") > 10_000


def test_cli_report_scene_options_incomplete(capsys):
    from expwave.cli import main
    assert main(["report", "--diameter", "1e-3", "--out", os.devnull]) == 2
    assert "needs --diameter" in capsys.readouterr().err
    assert main(["report", "--bottom", "vacuum", "--out", os.devnull]) == 2
    assert "--bottom needs a finite layer" in capsys.readouterr().err


def test_rotation_ratios_say_what_they_weigh():
    """The rough-sphere table's two numbers: the ratio of the energies is
    weighted by the translational temperature, so a hot front of little
    mass dominates it; the median over the mass is the bulk's local ratio."""
    import math
    from types import SimpleNamespace
    from expwave.report.particles import _rotation_ratios
    n = 100
    dh = np.full(n, 0.01)
    T_tr = np.ones(n)
    T_tr[:10] = 100.0                     # the hot front: 10 % of the mass
    T_rot = T_tr * 0.9
    T_rot[:10] = T_tr[:10] * 1.5
    s = SimpleNamespace(h=np.cumsum(dh) - 0.005, dh=dh, T_tr=T_tr[None, :], T_rot=T_rot[None, :])
    r = {"sol": s, "taus": [math.e], "delta": 0.5}     # H = 2: every bin inside
    energy, median = _rotation_ratios(r)
    assert energy == pytest.approx((10 * 150 + 90 * 0.9) / (10 * 100 + 90 * 1.0), rel=1e-12)
    assert energy > 1.4 and median == pytest.approx(0.9, rel=1e-12)
