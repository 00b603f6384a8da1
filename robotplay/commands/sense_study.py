"""``robotplay sense-study``: the task's haptic database and classifiers (the play
pipeline without roll-outs), the complex skill from every state, preparation statistics."""

import argparse
import json
from pathlib import Path

from robotplay.cli import UserError


def add_parser(sub) -> argparse.ArgumentParser:
    from robotplay.commands.play import add_session_flags

    p = sub.add_parser("sense-study", help="haptic database + classifiers + complex skill "
                                           "per state (no roll-outs)")
    add_session_flags(p)
    p.add_argument("--trials-per-state", type=int, default=None, metavar="N",
                   help="complex-skill trials per state (default: samples-per-state)")
    return p


def run(args) -> int:
    from learning.config import PlayError
    from robotplay.parallel import RayUnavailable, shutdown_ray
    from robotplay.sense_study import run_sense_study
    from robotplay.session import open_session
    from robotplay.store import StoreError

    if not 1 <= args.workers <= 64:
        raise UserError(f"--workers {args.workers} not in [1, 64]")
    if args.samples_per_state is not None and not 2 <= args.samples_per_state <= 500:
        raise UserError(f"--samples-per-state {args.samples_per_state} not in [2, 500]")
    if args.trials_per_state is not None and not 0 <= args.trials_per_state <= 500:
        raise UserError(f"--trials-per-state {args.trials_per_state} not in [0, 500]")
    args.rollouts, args.config = 0, None
    out = Path(args.out)
    try:
        if args.ray:
            from robotplay.parallel import init_ray

            init_ray(args.ray, args.workers)
        task, cfg, factory, store = open_session(args, out)
        n_trials = cfg.samples_per_state if args.trials_per_state is None \
            else args.trials_per_state
        with store:
            study = run_sense_study(task, cfg, factory, store, out, trials_per_state=n_trials,
                                    workers=args.workers, ray=args.ray,
                                    progress=False if args.quiet else None)
    except (PlayError, StoreError, RayUnavailable) as e:
        raise UserError(str(e)) from None
    finally:
        shutdown_ray()
    print(json.dumps({k: study[k] for k in ("task", "sensing", "success_by_state",
                                            "robot_preparation", "wall_seconds")}, indent=1))
    print(f"wrote {out / 'study.json'}")
    print(f"report:     {out / 'report.html'}  (open it in a browser)")
    return 0
