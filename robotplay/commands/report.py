"""``robotplay report DIR``: write DIR/report.html for a finished play session, sense study
or hierarchy. Where a play session's experiment store is there (for a hierarchy: each
task's), its summary.json and figures are first rebuilt from the store with the present
code; nothing is simulated."""

import argparse

from robotplay.cli import UserError


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("report", help="write DIR/report.html for a play, sense-study or "
                                      "hierarchy session")
    p.add_argument("dir", metavar="DIR", help="the session's --out folder")
    p.add_argument("--no-refresh", action="store_true",
                   help="use summary.json and the figures as they are (do not rebuild them "
                        "from the experiment store)")
    p.add_argument("--no-frames", action="store_true",
                   help="no still frames of the recordings (they need headless Chromium)")
    return p


def run(args) -> int:
    from pathlib import Path

    from robotplay.report_page import (
        ReportError,
        refresh_play_summary,
        session_kind,
        write_report_page,
    )

    d = Path(args.dir)
    try:
        if not args.no_refresh and d.is_dir():
            kind = session_kind(d)
            subs = [d] if kind == "play" else \
                [p.parent for p in sorted(d.glob("*/summary.json"))] if kind == "hierarchy" \
                else []
            for sub in subs:
                refresh_play_summary(sub)
        path = write_report_page(d, frames=not args.no_frames)
    except ReportError as e:
        raise UserError(str(e)) from None
    print(f"report:     {path}")
    return 0
