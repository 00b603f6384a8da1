"""``robotplay demo``: the main job of ``make demo``: a play session on the simulated robot
small enough to finish in about a quarter of an hour on two cores, yet long enough to show
the robot learning the book grasp: it prints the learned mapping and the success curve, and
says where the summary, figures and recordings are. A killed demo continues where it
stopped when run again.

The sizes (``DEMO``) come from the measured cost of a roll-out (about 11 s of wall time
each with 2 in parallel on 2 cores) and of a supervisor-prepared database book (about 45 s):
50 roll-outs leave room for the last 10 to show the learned mapping. The learning rate is
the one setting that differs from a paper-scale session: state -> preparatory weights start
at ``h_init`` = 50 instead of 200, so one success (+1000)
makes a choice likely (p ~ 0.84) and a failure (-30) makes it much less likely. Lower
values lock in too fast: with 3 books per state (slide CV accuracy 0.75) and h_init = 20,
one roll-out whose tail-facing book was read as head-facing succeeded with rotate_90 and
made "top -> rotate_90" dominant (p 0.97) for the rest of the demo.

The scripted station motion that used to be the demo is ``robotplay station``.
"""

import argparse
import os

DEMO = {"samples_per_state": 6, "rollouts": 50, "batch": 2, "mode": "supervisor"}
DEMO_LEARNING = {"h_init": 50.0}
# book_grasp on 2-4 cm, 15-19 x 21-26 cm books. On the wider books of tasks/book_grasp.yaml
# (1.2-5 cm, 12-22 x 18-30 cm) 6 books per state train the classifiers too poorly for 50
# roll-outs: slide 0.58, press 0.71 (dominant, but it mixes binding and open), 0.4 over the
# last 20, the mapping not learned (commit 7b3aff5).
DEMO_TASK = "book_grasp_nominal"


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("demo", help="the main demo (make demo): a short play session that "
                                    "learns the book grasp")
    p.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    p.add_argument("--samples-per-state", type=int, default=DEMO["samples_per_state"],
                   metavar="N", help=f"database books (default {DEMO['samples_per_state']})")
    p.add_argument("--rollouts", type=int, default=DEMO["rollouts"], metavar="R",
                   help=f"roll-outs (default {DEMO['rollouts']})")
    p.add_argument("--batch", type=int, default=DEMO["batch"], metavar="K",
                   help=f"roll-outs run in parallel per ECM snapshot (default {DEMO['batch']})")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--mode", choices=["robot", "supervisor"], default=DEMO["mode"],
                   help="who prepares the database states (default: supervisor, faster)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1, metavar="W",
                   help="parallel simulations (default: the number of cores)")
    p.add_argument("--task", default=DEMO_TASK,
                   help=f"task to learn (default {DEMO_TASK}: book_grasp on its former, narrower "
                        "book ranges)")
    p.add_argument("--robot", choices=["sim", "fake"], default="sim",
                   help="sim (default) or the physics-free fake")
    return p


def run(args) -> int:
    from pathlib import Path

    from robotplay.commands import play
    from robotplay.store import FILENAME

    out = Path(args.out)
    resume = (out / FILENAME).is_file()
    if resume:
        print(f"demo: continuing the session in {out} (delete the folder to start afresh)")
    print(f"demo: play session on the {'simulated' if args.robot == 'sim' else 'fake'} robot: "
          f"{args.samples_per_state} books per state ({args.mode}-prepared database), "
          f"{args.rollouts} roll-outs in batches of {args.batch} on {args.workers} worker(s)",
          flush=True)
    ns = argparse.Namespace(
        task=None if resume else args.task, samples_per_state=args.samples_per_state,
        rollouts=args.rollouts, batch=args.batch, seed=args.seed, mode=args.mode,
        alpha=None, threshold=None, window=None, stop_when_learned=None, config=None,
        overrides=None if resume else DEMO_LEARNING, workers=args.workers, ray=None,
        resume=resume, no_record=False, robot=args.robot, quiet=False, fake_options=None,
        database_from=None, out=str(out))
    return play.run(ns)
