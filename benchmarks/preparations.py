"""A preparatory skill then the task's complex skill, on randomised objects (measured).

For each state and object: the supervisor prepares it, the preparatory skill runs, the
experimenter labels the state it leaves (ground truth: for the box whether the lid is still
on, or the box tipped), then the complex skill runs and the task's reward measures it. The
box task's question: does ``flip`` take the lid off a closed box (and what does it do to an
open one)? Trials run in parallel (process pool), seeded per trial; the JSON holds the
exact command.

Run: .venv/bin/python benchmarks/preparations.py --task box_place --skill flip --n 20 \
         --seed 41 --workers 2
"""

import argparse
import json
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np

# Run as a script, this folder is sys.path[0] and its skills.py would shadow the skills package.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]
sys.path.insert(0, str(_HERE.parent))

from benchmarks.run_record import RESULTS, record_run  # noqa: E402
from learning.config import trial_seed  # noqa: E402
from learning.rollout import trial  # noqa: E402
from robotplay.parallel import run_tasks, shutdown_pools  # noqa: E402
from robotplay.sim_robot import SimRobotFactory  # noqa: E402
from tasks import load_task  # noqa: E402

OUT = RESULTS


def _one(factory, task, state, seed, skill):
    return trial(factory, task, state, seed, skills=(skill,))


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="box_place", help="task name or YAML file")
    ap.add_argument("--skill", default="flip", help="the preparatory skill")
    ap.add_argument("--n", type=int, default=20, help="objects per state")
    ap.add_argument("--seed", type=int, default=41)
    ap.add_argument("--states", default="", help="comma-separated states (default: all)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="")
    a = ap.parse_args(argv)
    task = load_task(a.task)
    if a.skill not in task.preparatory:
        raise SystemExit(f"--skill {a.skill!r} is not a preparatory skill of {task.name} "
                         f"(known: {', '.join(task.preparatory)})")
    states = [s for s in a.states.split(",") if s] or list(task.state_names)
    for s in states:
        task.state(s)  # unknown states fail here, naming the known ones
    factory = SimRobotFactory(task)
    args = [(factory, task, s, trial_seed(a.seed, j), a.skill)
            for s in states for j in range(a.n)]
    t0 = time.perf_counter()

    def show(i, r):
        print(f"{r['state']:8s} -> {a.skill} -> {r['state_after'][0]:10s} "
              f"{task.complex_skill}: {'OK  ' if r['success'] else 'fail'} {r['reason']}",
              flush=True)

    try:
        trials = run_tasks(_one, args, a.workers, f"{a.skill} trials", on_result=show)
    finally:
        shutdown_pools()
    summary = {}
    for s in states:
        rows = [t for t in trials if t["state"] == s]
        after = Counter(t["state_after"][0] for t in rows)
        summary[s] = {"state_after": {k: v / len(rows) for k, v in after.items()},
                      "complex_success": float(np.mean([t["success"] for t in rows])),
                      "unhealthy": sum(not t["healthy"] for t in rows)}
    result = {
        "command": "python benchmarks/preparations.py " + " ".join(
            argv if argv is not None else sys.argv[1:]),
        "task": task.name, "skill": a.skill, "seed": a.seed, "objects_per_state": a.n,
        "summary": summary,
        "wall_seconds": round(time.perf_counter() - t0, 1),
        "trials": trials,
    }
    print(json.dumps(summary, indent=1))
    out = Path(a.out) if a.out else \
        OUT / f"preparations_{task.name}_{a.skill}" / f"{task.name}_{a.skill}.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1) + "\n")
    record_run(out, time.perf_counter() - t0, argv)
    print("wrote", out)
    return result


if __name__ == "__main__":
    main()
