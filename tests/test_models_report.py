"""The report's figure of the continuum models against the particles
(expwave.report.transport) and its wiring into the report."""
import numpy as np

import expwave
from expwave.report import _main, transport
from helpers import run_report_part


def test_model_curves_are_the_solvers_runs_or_its_refusals():
    c = expwave.coefficients(0.9, 0.5)
    taus = np.array([2.0, 10.0])
    curves = transport.model_curves(c, taus, cells=24)
    assert list(curves) == list(transport.MODELS)
    for (tr, rot), v in curves.items():
        try:
            ref = expwave.simulate(c, (taus - 1.0) / c.delta, cells=24, transport=tr,
                                   rotation=rot).kinetic
        except ValueError as exc:
            assert v == str(exc)
            continue
        np.testing.assert_array_equal(v, ref)
    # every column runs for rough spheres; the relaxing rotation and the
    # Navier-Stokes terms each lower the rough gas's KE
    assert not any(isinstance(v, str) for v in curves.values())
    assert np.all(curves[("euler", "relaxing")] < curves[("euler", "locked")])
    assert np.all(curves[("navier-stokes", "locked")] < curves[("euler", "locked")])


def test_transport_part_writes_the_figure_and_its_caption(tmp_path, monkeypatch):
    facts = [{"e": 0.9, "beta": -1.0, "replicas": 2, "ke": np.array([1.0, 1.2]),
              "ke_err": np.array([0.01, 0.02]),
              "ratio_100": {("euler", "locked"): 1.09, ("navier-stokes", "relaxing"): None}}]

    def fake_figure(path):
        with open(path, "wb") as f:
            f.write(b"png")
        return path, facts
    monkeypatch.setattr(transport, "transport_figure", fake_figure)
    files, text = run_report_part(_main._transport_part, tmp_path)
    assert [f.rsplit("/", 1)[-1] for f in files] == ["transport.png"]
    assert "![transport.png](transport.png)" in text
    assert "euler/locked 1.090" in text and "navier-stokes/relaxing refused" in text
    assert "1.200 +- 0.040" in text          # two standard errors at tau = 100
