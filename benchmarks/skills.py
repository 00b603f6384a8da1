"""Per-skill simulated / wall seconds and real-time factor, and sense-study wall time.

    .venv/bin/python benchmarks/skills.py [--study-books N] [--full]

Each shipped skill runs once on the nominal book in the binding state (MeshCat off). The
sense study (supervisor-free robot mode) is timed with 1 and 2 workers on ``--study-books``
books and extrapolated to the paper's N = 50 per state (one book gives one sample of every
state); ``--full`` runs N = 50 for real. Saves benchmarks/results/skills/skills.json.
"""

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

# Run as a script, this folder is sys.path[0] and this very file would shadow the skills
# package: take the folder off the path and put the repository root on it.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]
sys.path.insert(0, str(_HERE.parent))

from benchmarks.run_record import RESULTS, record_run  # noqa: E402

OUT = RESULTS / "skills" / "skills.json"


def per_skill() -> dict:
    from diagrams.scenario import load_scenario
    from models.book import BookParams
    from skills.library import get_skill, skill_names
    from skills.world import World

    out = {}
    for name in skill_names():
        world = World(load_scenario(), BookParams())
        res = get_skill(name).run(world)
        out[name] = {"sim_seconds": round(res.sim_seconds, 3),
                     "wall_seconds": round(res.wall_seconds, 3),
                     "real_time_factor": round(res.sim_seconds / res.wall_seconds, 3),
                     "healthy": res.healthy}
        print(name, out[name], flush=True)
    return out


def study_time(books: int, workers: int, mode: str) -> float:
    import subprocess

    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "robotplay.cli", "sense-study",
                        "--samples-per-state", str(books), "--trials-per-state", "0",
                        "--mode", mode, "--workers", str(workers), "--quiet",
                        "--out", str(Path(d) / "s")], check=True, stdout=subprocess.DEVNULL)
        return time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--study-books", type=int, default=4)
    ap.add_argument("--full", action="store_true")
    ap.add_argument("--mode", default="robot")
    args = ap.parse_args()
    books = 50 if args.full else args.study_books
    t0 = time.perf_counter()
    result = {"per_skill": per_skill(), "sense_study": {}}
    for workers in (1, 2):
        wall = study_time(books, workers, args.mode)
        result["sense_study"][f"workers_{workers}"] = {
            "books": books, "wall_seconds": round(wall, 1),
            "extrapolated_N50_wall_seconds": round(wall * 50 / books, 1), "mode": args.mode}
        print(workers, result["sense_study"][f"workers_{workers}"], flush=True)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(result, indent=2))
    record_run(OUT, time.perf_counter() - t0)
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
