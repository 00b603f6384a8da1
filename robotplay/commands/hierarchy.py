"""``robotplay hierarchy``: learn placements whose preparatory skills are learned grasps
(the paper's Fig. 6). Every task a goal needs is learned in order, the grasps first, one
experiment store per task under ``DIR/<task>`` (a killed run continues when run again; a
finished task is reused); a learned grasp joins each goal's ECM, gated by weighing.
Writes ``DIR/hierarchy.json`` and ``DIR/hierarchy.png``."""

from __future__ import annotations

import argparse
import os

from robotplay.cli import UserError


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("hierarchy", help="learn placements on top of learned grasps (Fig. 6)",
                       description=__doc__.splitlines()[0])
    p.add_argument("--goal", action="append", required=True, metavar="TASK",
                   help="a task that requires a grasp (repeatable), e.g. lean_against_wall")
    p.add_argument("--samples-per-state", type=int, default=None, metavar="N")
    p.add_argument("--rollouts", type=int, default=None, metavar="R")
    p.add_argument("--seed", type=int, default=None, metavar="S")
    p.add_argument("--batch", type=int, default=None, metavar="K",
                   help="roll-outs per ECM snapshot, run in parallel (see play)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, metavar="W")
    p.add_argument("--robot", choices=["sim", "fake"], default="sim")
    p.add_argument("--database-from", action="append", default=[], metavar="TASK=DIR",
                   help="start TASK (if new in --out) with the haptic database of the session "
                        "in DIR (see play --database-from; repeatable)")
    p.add_argument("--no-record", action="store_true", help="skip the MeshCat recordings")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.add_argument("--out", required=True, metavar="DIR")
    return p


def run(args) -> int:
    from learning.config import PlayError
    from robotplay.hierarchy import run_hierarchy
    from robotplay.store import StoreError

    if not 1 <= args.workers <= 64:
        raise UserError(f"--workers {args.workers} not in [1, 64]")
    sources = {}
    for spec in args.database_from:
        name, sep, path = spec.partition("=")
        if not sep or not name or not path:
            raise UserError(f"--database-from {spec!r}: expected TASK=DIR")
        sources[name] = path
    args.database_sources = sources
    try:
        doc = run_hierarchy(args)
    except (PlayError, StoreError) as e:
        raise UserError(str(e)) from None
    for name, t in doc["tasks"].items():
        if "skipped" in t:
            print(f"{name:20s} skipped: {t['skipped']}")
            continue
        print(f"{name:20s} success over the last 20 {t['success_last_20']:.2f}, "
              f"{'learned' if t['learned'] else 'not learned'}; mapping {t['learned_mapping']}")
    print(f"wrote {args.out}/hierarchy.json and hierarchy.png")
    print(f"report:     {args.out}/report.html  (open it in a browser)")
    return 0
