"""``robotplay report DIR``: write DIR/report.html for a finished play session, sense study
or hierarchy (from the files it wrote; nothing is simulated)."""

import argparse

from robotplay.cli import UserError


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("report", help="write DIR/report.html for a play, sense-study or "
                                      "hierarchy session")
    p.add_argument("dir", metavar="DIR", help="the session's --out folder")
    p.add_argument("--no-frames", action="store_true",
                   help="no still frames of the recordings (they need headless Chromium)")
    return p


def run(args) -> int:
    from robotplay.report_page import ReportError, write_report_page

    try:
        path = write_report_page(args.dir, frames=not args.no_frames)
    except ReportError as e:
        raise UserError(str(e)) from None
    print(f"report:     {path}")
    return 0
