"""A task's complex skill, success per perceptual state on randomised books (measured reward).

Each trial draws a book from the task's ranges with its placement noise (±1 cm, ±5° for
book_grasp) from one seeded numpy Generator; trial i uses the same book in every state.
Prints one line per trial and saves benchmarks/results/grasp.json (success rate per state,
timing, trials).

Run: .venv/bin/python benchmarks/grasp.py --task book_grasp --n 10 --seed 0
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

from skills.book_grasp import run_trial  # noqa: E402
from skills.sampling import draw_object  # noqa: E402
from tasks import load_task  # noqa: E402

OUT = Path(__file__).with_name("results") / "grasp.json"


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10, help="books per state")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--task", default="book_grasp", help="task name or YAML file")
    ap.add_argument("--states", default="", help="comma-separated states (default: all)")
    ap.add_argument("--out", default=str(OUT))
    a = ap.parse_args(argv)
    task = load_task(a.task)
    states = [s for s in a.states.split(",") if s] or list(task.state_names)
    for s in states:
        task.state(s)  # unknown states fail here, naming the known ones
    rng = np.random.default_rng(a.seed)
    books = [draw_object(rng, task) for _ in range(a.n)]
    trials = []
    t0 = time.perf_counter()
    for i, draw in enumerate(books):
        bp = draw.params
        noise = (draw.dx, draw.dy, draw.dyaw_deg)
        for state in states:
            r = run_trial(task, state, draw)
            r.update(book=i, thickness=round(bp.thickness, 4), width=round(bp.width, 4),
                     length=round(bp.length, 4), mass=round(bp.mass, 3),
                     noise=[round(v, 4) for v in noise])
            trials.append(r)
            print(f"book {i:2d} {state:8s} {'OK  ' if r['success'] else 'fail'} "
                  f"|F|={r['median_force_N']:5.2f} lift={r['lift_m']:.3f} "
                  f"dz_book={r['book_z_rise_m']:+.3f} t={bp.thickness:.3f} w={bp.width:.3f} "
                  f"m={bp.mass:.2f} sim={r['sim_seconds']:.1f}s wall={r['wall_seconds']:.1f}s "
                  f"{'' if r['success'] else r['reason']}", flush=True)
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
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=2) + "\n")
    return result


if __name__ == "__main__":
    main()
