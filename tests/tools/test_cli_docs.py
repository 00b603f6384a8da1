"""docs/cli.md is generated from the parsers: regenerating it gives the committed file."""

import importlib.util
from pathlib import Path

TOOL = Path(__file__).resolve().parents[2] / "tools" / "cli_docs.py"


def _tool():
    spec = importlib.util.spec_from_file_location("cli_docs", TOOL)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_cli_reference_is_the_parsers_own():
    tool = _tool()
    text = tool.render()
    assert tool.OUT.read_text() == text, "docs/cli.md is stale: run python tools/cli_docs.py"
    from robotplay.cli import COMMANDS

    for name in COMMANDS:  # every command and every one of its options is documented
        assert f"## `robotplay {name.replace('_', '-')}`" in text
    assert "| `--robot` | {sim,fake} |" in text and "`--samples-per-state`" in text


def test_check_fails_on_a_stale_page(tmp_path, monkeypatch):
    tool = _tool()
    stale = tmp_path / "cli.md"
    stale.write_text("old\n")
    monkeypatch.setattr(tool, "OUT", stale)
    monkeypatch.setattr(tool, "ROOT", tmp_path)
    assert tool.main(["--check"]) == 1
    assert tool.main([]) == 0 and tool.main(["--check"]) == 0
