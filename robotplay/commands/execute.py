"""``robotplay execute``: run a learned complex skill once on a fresh object (execution pathway).

Reads the model (the task, the classifiers and the latest ECM) from the experiment store
of a ``robotplay play`` run and prints each step: the sensing action, the predicted state, the
preparatory skill and the reward measured from the wrist force.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from robotplay.cli import UserError


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("execute", help="run a learned complex skill once (execution pathway)")
    p.add_argument("--model", required=True, metavar="DIR", help="the --out folder of a play run")
    p.add_argument("--state", default=None,
                   help="the supervisor prepares this state of the model's task (default: a "
                        "random one)")
    p.add_argument("--seed", type=int, default=0, help="seed of the book, its pose and the walk")
    p.add_argument("--greedy", action="store_true",
                   help="most probable hops instead of PS's random walk")
    p.add_argument("--record", metavar="FILE.html", help="MeshCat recording of the run")
    p.add_argument("--robot", choices=["sim", "fake"], default=None,
                   help="default: the robot the model was learned on")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--repeat", type=int, default=1, metavar="N",
                   help="evaluate: N independent executions (seeds S .. S+N-1), in parallel "
                        "with --workers / --ray; prints the success rate")
    p.add_argument("--workers", type=int, default=1, metavar="K")
    p.add_argument("--ray", default=None, metavar="auto|local|ADDRESS")
    return p


def _execute_task(ecm, trained, factory, task, cfg, seed, state, greedy):
    from learning.execution import execute

    return execute(ecm, trained, factory, task, cfg, seed=seed, state=state, greedy=greedy)


def evaluate(args, task, cfg, ecm, trained, factory) -> int:
    from robotplay.parallel import RayUnavailable, run_tasks, shutdown_ray

    if args.record:
        raise UserError("--record records one execution: use it without --repeat")
    if not 1 <= args.workers <= 64:
        raise UserError(f"--workers {args.workers} not in [1, 64]")
    tasks = [(ecm, trained, factory, task, cfg, args.seed + k, args.state, args.greedy)
             for k in range(args.repeat)]
    try:
        recs = run_tasks(_execute_task, tasks, args.workers, "executions", None, ray=args.ray)
    except RayUnavailable as e:
        raise UserError(str(e)) from None
    finally:
        shutdown_ray()
    rows = [{"seed": args.seed + k, "true_state": r.measured_state, "sensing": r.sensing,
             "predicted_state": r.predicted_state, "preparatory": r.preparatory,
             "success": r.success, "failure_reason": r.failure_reason}
            for k, r in enumerate(recs)]
    doc = {"task": task.name, "skill": task.complex_skill, "runs": rows,
           "success_rate": sum(r.success for r in recs) / len(recs)}
    if args.json:
        print(json.dumps(doc))
    else:
        for r in rows:
            print(f"seed {r['seed']:>4}: {r['true_state']:>8} -> {r['sensing']} says "
                  f"{r['predicted_state']} -> {r['preparatory']} -> "
                  f"{'success' if r['success'] else 'failure ' + r['failure_reason']}")
        print(f"success rate: {doc['success_rate']:.2f} over {len(recs)} executions")
    return 0


def load_model(model_dir: str | Path):
    """(task, config, ecm, classifiers, robot kind) of a play run's store (UserError if it
    is not one, or if its parts do not belong together)."""
    from robotplay.model import load_model as load
    from robotplay.store import StoreError

    try:
        return load(model_dir)
    except StoreError as e:
        raise UserError(str(e)) from None


def run(args) -> int:
    from learning.config import PlayError
    from learning.execution import execute
    from robotplay.session import make_factory

    task, cfg, ecm, trained, robot = load_model(args.model)
    if args.state is not None and args.state not in task.state_names:
        raise UserError(f"--state {args.state!r}: not a state of task {task.name!r} "
                        f"(known: {', '.join(task.state_names)})")
    robot = args.robot or robot
    if args.record and robot == "sim":
        Path(args.record).parent.mkdir(parents=True, exist_ok=True)
    factory = make_factory(robot, task)
    if task.requires_grasp:  # a placement: its learned grasps run as its preparatory skills
        from learning.hierarchy import HierarchyFactory
        from robotplay.hierarchy import goal_factory, load_subskills

        root = Path(args.model).resolve().parent
        subs = load_subskills(task, root)
        missing = [g for g in task.grasps if not (root / g).is_dir()]
        lost = [c for c in ecm.complex_children if c not in subs]
        if lost:
            raise UserError(f"--model {args.model}: its learned grasp(s) {lost} are not beside "
                            f"it (expected the grasp tasks' folders {missing} in {root}: copy "
                            f"the whole hierarchy folder)")
        factory = HierarchyFactory(goal_factory(robot, task, subs), subs)
    if args.repeat != 1:
        if not 1 <= args.repeat <= 10000:
            raise UserError(f"--repeat {args.repeat} not in [1, 10000]")
        return evaluate(args, task, cfg, ecm, trained, factory)
    quiet = args.json

    def say(kind: str, info: dict) -> None:
        if quiet:
            return
        if kind == "sensing":
            print(f"sensing action:    {info['sensing']}", flush=True)
        elif kind == "perceived":
            print(f"predicted state:   {info['predicted_state']}", flush=True)
        elif kind == "preparatory":
            print(f"preparatory skill: {info['preparatory']}", flush=True)
        elif kind == "reward":
            word = "success" if info["success"] else "failure"
            print(f"reward:            {word} ({info['reason']})", flush=True)
        elif kind == "failed":
            print(f"failed:            {info['reason']}", flush=True)

    if not quiet:
        print(f"{task.name}: model from {args.model} ({len(ecm.history)} roll-outs, "
              f"seed {args.seed}{', greedy' if args.greedy else ''})", flush=True)
    try:
        rec = execute(ecm, trained, factory, task, cfg, seed=args.seed, state=args.state,
                      greedy=args.greedy, record=args.record, on_step=say)
    except (PlayError, KeyError) as e:
        raise UserError(str(e).strip('"')) from None
    result = {"task": task.name, "skill": task.complex_skill, "seed": args.seed,
              "sensing": rec.sensing,
              "predicted_state": rec.predicted_state, "preparatory": rec.preparatory,
              "success": rec.success, "reward_reason": rec.reward_reason,
              "failure_reason": rec.failure_reason, "healthy": rec.healthy,
              "true_state": rec.measured_state, "true_state_after_prep": rec.state_after_prep,
              "sim_seconds": round(rec.sim_seconds, 2),
              "wall_seconds": round(rec.wall_seconds, 2),
              "recording": args.record}
    if quiet:
        print(json.dumps(result))
    else:
        print(f"(experimenter: true state {rec.measured_state}, after preparation "
              f"{rec.state_after_prep}; {rec.wall_seconds:.1f} s wall)")
        if args.record:
            print(f"recording:         {args.record}")
    return 0 if rec.healthy else 1
