"""The ``robotplay`` command line: one sub-command per module in ``robotplay.commands``.

Each command module defines ``add_parser(subparsers) -> argparse.ArgumentParser`` and
``run(args) -> int``. Errors that a user can fix (bad file, unknown skill, bad value) are
raised as :class:`UserError` and printed as one line, exit code 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

COMMANDS = ("tasks", "station", "skill", "sense_study", "converge", "play", "hierarchy",
            "execute", "demo", "report")


class UserError(Exception):
    """A problem with the user's input, reported without a traceback."""


def print_report(out: dict, as_json: bool) -> None:
    """A command's result: one JSON line, or one aligned ``key: value`` line per field."""
    if as_json:
        import json

        print(json.dumps(out))
        return
    width = max((len(k) for k in out), default=0)
    for k, v in out.items():
        print(f"{k:>{width}}: {v}")


class Parser(argparse.ArgumentParser):
    """argparse with a one-line error (the usage is one ``-h`` away)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} -h)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="robotplay",
        description="Robotic playing for hierarchical complex skill learning (simulated).",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name in COMMANDS:
        module = importlib.import_module(f"robotplay.commands.{name}")
        p = module.add_parser(sub)
        p.set_defaults(_run=module.run)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from robotplay.folder_lock import release_all

    try:
        return int(args._run(args) or 0)
    except UserError as e:
        print(f"robotplay {args.command}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    finally:
        release_all()  # the experiment folders this command took


if __name__ == "__main__":
    # Run through the package module so UserError is the same class commands raise.
    from robotplay.cli import main as _main

    sys.exit(_main())
