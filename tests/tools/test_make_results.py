"""docs/results.md is generated from the committed results: regenerating it gives the
committed page, every folder has its section, and a figure that does not resolve is an
error, not a blank."""

import importlib.util
import json
import shutil
from pathlib import Path

TOOL = Path(__file__).resolve().parents[2] / "tools" / "make_results.py"


def _tool():
    spec = importlib.util.spec_from_file_location("make_results", TOOL)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_results_page_is_generated_from_the_committed_results():
    tool = _tool()
    text = tool.render()
    assert tool.OUT.read_text() == text, "docs/results.md is stale: run make results"
    for run in sorted(tool.RESULTS.glob("*/run.json")):
        doc = json.loads(run.read_text())
        assert f"benchmarks/results/{run.parent.name}/" in text
        for key in ("command", "commit", "machine", "date", "wall_seconds"):
            assert doc.get(key) not in (None, "", []), (run, key)
        assert "/work/" not in run.read_text() and "/root/" not in run.read_text()


def test_every_listed_folder_exists_and_every_folder_is_listed():
    tool = _tool()
    present = {p.parent.name for p in tool.RESULTS.glob("*/run.json")}
    assert {f for f, _ in tool.SECTIONS} == present
    assert {p.name for p in tool.RESULTS.iterdir() if p.is_dir()} == present


def test_a_figure_that_does_not_resolve_is_an_error(tmp_path, monkeypatch):
    tool = _tool()
    d = tmp_path / "results" / "x"
    d.mkdir(parents=True)
    (d / "r.json").write_text(json.dumps({"a": {"b": [1, 2, 3]}, "k.x": {"y": 0.25}}))
    run = {"command": "c", "commit": "abc", "machine": "m", "date": "2026-12-25",
           "wall_seconds": 1.0,
           "headline": [{"label": "second", "file": "r.json", "path": "a.b[1]"},
                        {"label": "sum", "file": "r.json", "path": "a.b", "reduce": "sum"},
                        {"label": "dotted", "file": "r.json", "path": '["k.x"].y'}]}
    (d / "run.json").write_text(json.dumps(run))
    monkeypatch.setattr(tool, "RESULTS", tmp_path / "results")
    monkeypatch.setattr(tool, "OUT", tmp_path / "results.md")
    monkeypatch.setattr(tool, "ROOT", tmp_path)
    text = tool.render()
    assert "| second | 2 |" in text and "| sum | 6 |" in text and "| dotted | 0.25 |" in text
    run["headline"].append({"label": "gone", "file": "r.json", "path": "a.c"})
    (d / "run.json").write_text(json.dumps(run))
    assert tool.main([]) == 2
    shutil.rmtree(d)
    assert tool.main(["--check"]) == 1
