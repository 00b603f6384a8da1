"""A task's complex skill, success per perceptual state on randomised books (measured reward).

Each trial draws a book from the task's ranges with its placement noise (±1 cm, ±5° for
book_grasp) from one seeded numpy Generator; trial i uses the same book in every state.
Prints one line per trial (as trials finish) and saves
benchmarks/results/grasp_<task>/grasp.json (success rate per state, timing, trials in
book-then-state order, the same whatever ``--workers``).

Run: .venv/bin/python benchmarks/grasp.py --task book_grasp --n 10 --seed 0 [--workers 2]
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

# Run as a script, this folder is sys.path[0] and its skills.py would shadow the skills package.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]
sys.path.insert(0, str(_HERE.parent))

from benchmarks.run_record import RESULTS, record_run  # noqa: E402
from robotplay.parallel import run_tasks  # noqa: E402
from skills.book_grasp import run_trial  # noqa: E402
from skills.sampling import draw_object  # noqa: E402
from tasks import load_task  # noqa: E402

# the default result folder of a task (benchmarks/results/<folder>/grasp.json)
FOLDERS = {"book_grasp": "grasp_tabletop", "handover_grasp": "grasp_handover"}


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10, help="books per state")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--task", default="book_grasp", help="task name or YAML file")
    ap.add_argument("--states", default="", help="comma-separated states (default: all)")
    ap.add_argument("--workers", type=int, default=1, help="trials run in parallel processes")
    ap.add_argument("--out", default=None,
                    help="result file (default benchmarks/results/grasp_<task>/grasp.json)")
    a = ap.parse_args(argv)
    task = load_task(a.task)
    states = [s for s in a.states.split(",") if s] or list(task.state_names)
    for s in states:
        task.state(s)  # unknown states fail here, naming the known ones
    if a.workers < 1:
        ap.error(f"--workers {a.workers}: needs at least 1")
    rng = np.random.default_rng(a.seed)
    books = [draw_object(rng, task) for _ in range(a.n)]
    jobs = [(i, state) for i in range(a.n) for state in states]
    t0 = time.perf_counter()

    def report(k: int, r: dict) -> None:
        i, state = jobs[k]
        bp = books[i].params
        print(f"book {i:2d} {state:8s} {'OK  ' if r['success'] else 'fail'} "
              f"|F|={r['median_force_N']:5.2f} lift={r['lift_m']:.3f} "
              f"dz_book={r['book_z_rise_m']:+.3f} t={bp.thickness:.3f} w={bp.width:.3f} "
              f"m={bp.mass:.2f} sim={r['sim_seconds']:.1f}s wall={r['wall_seconds']:.1f}s "
              f"{'' if r['success'] else r['reason']}", flush=True)

    results = run_tasks(run_trial, [(task, state, books[i]) for i, state in jobs],
                        workers=a.workers, progress=False, on_result=report)
    trials = []
    for (i, _), r in zip(jobs, results, strict=True):
        draw = books[i]
        bp = draw.params
        r.update(book=i, thickness=round(bp.thickness, 4), width=round(bp.width, 4),
                 length=round(bp.length, 4), mass=round(bp.mass, 3),
                 noise=[round(v, 4) for v in (draw.dx, draw.dy, draw.dyaw_deg)])
        trials.append(r)
    rate = {s: float(np.mean([t["success"] for t in trials if t["state"] == s])) for s in states}
    sim = [t["sim_seconds"] for t in trials]
    wall = [t["wall_seconds"] for t in trials]
    result = {
        "command": "python benchmarks/grasp.py " + " ".join(argv if argv is not None
                                                            else sys.argv[1:]),
        "task": task.name,
        "seed": a.seed,
        "books_per_state": a.n,
        "success_rate": rate,
        "timing": {
            "sim_seconds_mean": round(float(np.mean(sim)), 2),
            "wall_seconds_mean": round(float(np.mean(wall)), 2),
            "real_time_factor": round(float(np.sum(sim) / np.sum(wall)), 3),
            "total_wall_seconds": round(time.perf_counter() - t0, 1),
        },
        "trials": trials,
    }
    print("success rate:", {s: f"{r:.0%}" for s, r in rate.items()}, result["timing"])
    out = Path(a.out) if a.out else \
        RESULTS / FOLDERS.get(task.name, f"grasp_{task.name}") / "grasp.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=2) + "\n")
    record_run(out, time.perf_counter() - t0, argv)
    return result


if __name__ == "__main__":
    main()
