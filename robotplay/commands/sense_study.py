"""``robotplay sense-study``: haptic database, MMR cross-validation, grasp per state."""

import argparse
import json
from pathlib import Path

from robotplay.cli import UserError


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("sense-study", help="haptic database + classifier + grasp study")
    p.add_argument("--samples-per-state", type=int,
                   help="books (one sample per sensing action and state each); required "
                        "unless --database")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--mode", choices=["robot", "supervisor"], default="robot",
                   help="who prepares the states: the robot's rotate_90 or a supervisor")
    p.add_argument("--grasp-per-state", type=int, default=None,
                   help="book_grasp trials per state (default: samples-per-state)")
    p.add_argument("--database", metavar="NPZ",
                   help="re-analyse the haptic_database.npz of an earlier study instead of "
                        "simulating one")
    p.add_argument("--out", required=True)
    return p


def run(args) -> int:
    from robotplay.sense_study import run_sense_study

    if args.database is None and args.samples_per_state is None:
        raise UserError("give --samples-per-state N (or --database NPZ to re-analyse one)")
    if args.samples_per_state is not None and not 2 <= args.samples_per_state <= 500:
        raise UserError(f"--samples-per-state {args.samples_per_state} not in [2, 500]")
    if not 1 <= args.workers <= 64:
        raise UserError(f"--workers {args.workers} not in [1, 64]")
    try:
        study = run_sense_study(args.samples_per_state, args.seed, args.workers,
                                Path(args.out), args.mode, args.grasp_per_state,
                                database=None if args.database is None else Path(args.database))
    except (FileNotFoundError, ValueError) as e:
        raise UserError(str(e)) from None
    print(json.dumps({k: study[k] for k in ("sensing", "grasp_success_by_state",
                                            "rotation_error_deg", "wall_seconds")}, indent=1))
    print(f"wrote {Path(args.out) / 'study.json'}")
    return 0
