"""``benchmarks/plate_states.py --out FILE`` writes FILE in every mode, and
each mode's own file under benchmarks/results/ is left alone.  The tables
themselves are replaced by markers (the runs are the benchmark's, not a
test's): what is checked is where the text goes."""
import pytest

from helpers import load_script


@pytest.fixture()
def states(monkeypatch, tmp_path):
    mod = load_script("benchmarks/plate_states.py", "plate_states_cli")
    # the results folder of the script is redirected, so that a mode that
    # ignored --out would write there and be seen
    monkeypatch.setattr(mod, "HERE", tmp_path / "bench")
    (tmp_path / "bench" / "results").mkdir(parents=True)
    monkeypatch.setattr(mod, "transport_table", lambda transport, cells: "TRANSPORT-TABLE")
    monkeypatch.setattr(mod, "table",
                        lambda gammas, freqs, progress: progress([{"marker": "EULER-ROW"}]))
    monkeypatch.setattr(mod, "markdown", lambda rows: "| EULER-TABLE |")
    return mod


@pytest.mark.parametrize("argv,marker", [
    (["--transport", "navier-stokes"], "TRANSPORT-TABLE"),
    (["--transport", "navier-stokes", "--cells", "80"], "TRANSPORT-TABLE"),
    (["--quick"], "EULER-TABLE"),
    ([], "EULER-TABLE"),
])
def test_out_is_honoured(states, tmp_path, argv, marker):
    out = tmp_path / "mine.md"
    assert states.main(argv + ["--out", str(out)]) == 0
    assert marker in out.read_text()
    assert list((tmp_path / "bench" / "results").iterdir()) == []


def test_default_files(states, tmp_path):
    results = tmp_path / "bench" / "results"
    states.main(["--transport", "navier-stokes", "--cells", "80"])
    states.main(["--quick"])
    assert sorted(p.name for p in results.iterdir()) == [
        "plate_states_navier-stokes_80.md", "plate_states_quick.md"]
