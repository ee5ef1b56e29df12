"""scripts/requirements.py (what make installs) reads pyproject.toml correctly."""
import importlib.util
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _load():
    spec = importlib.util.spec_from_file_location("requirements", ROOT / "scripts" / "requirements.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.skipif(sys.version_info < (3, 11), reason="tomllib is new in Python 3.11")
def test_requirements_match_a_toml_parser():
    import tomllib
    text = (ROOT / "pyproject.toml").read_text()
    meta = tomllib.loads(text)
    build = [r for r in meta["build-system"]["requires"] if not r.startswith("wheel")]
    report = build + meta["project"]["dependencies"]
    test = report + meta["project"]["optional-dependencies"]["test"]
    req = _load().requirements
    assert req("report", text) == list(dict.fromkeys(report))
    assert req("test", text) == list(dict.fromkeys(test))
    assert not any(r.startswith("wheel") for r in req("test", text))
    assert not any(r.startswith(("pytest", "hypothesis")) for r in req("report", text))
