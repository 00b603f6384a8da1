"""Write docs/cli.md, the command reference, from the argparse parsers of ``robotplay``
(so it cannot drift from the code; tests/tools/test_cli_docs.py regenerates and compares).

    python tools/cli_docs.py            # writes docs/cli.md
    python tools/cli_docs.py --check    # exit 1 if docs/cli.md differs
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "cli.md"
HEADER = """# Command reference

Generated from the command line's own parsers by `python tools/cli_docs.py` (a test fails
when this page and the code differ). Every command takes `-h` for the same text. User errors
(a bad option, file, task field or store) end with one line on standard error and exit code 2.
"""


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _help_of(parser: argparse.ArgumentParser, name: str) -> str:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for choice in action._choices_actions:
                if choice.dest == name:
                    return choice.help or ""
    return ""


def _arg(action: argparse.Action) -> str:
    if action.nargs == 0:
        return ""
    if action.choices:
        return "{" + ",".join(str(c) for c in action.choices) + "}"
    meta = action.metavar or action.dest.upper()
    return meta if action.nargs in (None, 1) else f"{meta} ..."


def _cell(text: str) -> str:
    return " ".join(text.split()).replace("|", "\\|")


def command_section(name: str, parser: argparse.ArgumentParser, summary: str) -> str:
    lines = [f"## `robotplay {name}`", "", _cell(summary) + ".", ""]
    if parser.description:
        lines += [_cell(parser.description), ""]
    usage = parser.format_usage().replace("usage: ", "").strip()
    lines += ["```", " ".join(usage.split()), "```", "",
              "| option | argument | meaning |", "|---|---|---|"]
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction):
            continue
        flags = ", ".join(f"`{o}`" for o in action.option_strings) or f"`{action.dest}`"
        req = " (required)" if action.required and action.option_strings else ""
        lines.append(f"| {flags} | {_cell(_arg(action))} | "
                     f"{_cell((action.help or '') % {'default': action.default})}{req} |")
    return "\n".join(lines) + "\n"


def render() -> str:
    from robotplay.cli import build_parser

    parser = build_parser()
    parser.prog = "robotplay"
    subs = _subparsers(parser)
    index = "\n".join(f"- [`robotplay {n}`](#robotplay-{n.replace('_', '-')}): "
                      f"{_cell(_help_of(parser, n))}" for n in subs)
    body = "\n".join(command_section(n, p, _help_of(parser, n)) for n, p in subs.items())
    return f"{HEADER}\n{index}\n\n{body}"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="compare, do not write")
    args = ap.parse_args(argv)
    text = render()
    if args.check:
        if not OUT.is_file() or OUT.read_text() != text:
            print(f"{OUT.relative_to(ROOT)} is out of date: run python tools/cli_docs.py",
                  file=sys.stderr)
            return 1
        return 0
    OUT.write_text(text)
    print(f"wrote {OUT.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
