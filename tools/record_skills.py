"""Record every skill of a task to standalone MeshCat HTML, with an index page per task.

    .venv/bin/python tools/record_skills.py [--task book_grasp --task box_place:1]
        [--out out/recordings] [--seed 0] [--workers 2]

``--task NAME:SEED`` gives that task its own object seed (default ``--seed``).

Each of the task's skills runs on the same seeded random object in the task's first state
(the book: binding towards the robot; the box: open); the task's first sensing action and
its complex skill also run from the state half-way round (the book: ``open``; the slide's
other profile, the grasp's failure). A task with two states (the box) runs every skill from
both (flip taking the lid off, the bar left on the lid). The index lists what each run
measured (yaw and state before/after, the measured reward) beside its recording. Open
``OUT/<task>/index.html`` in a browser (works offline).
"""

from __future__ import annotations

import argparse
import html
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

def runs(task) -> list[tuple[str, str]]:
    first, other = task.state_names[0], task.state_names[len(task.states) // 2]
    names = [*task.skills(), "weigh"]
    extra = set(names) if len(task.states) == 2 else {task.sensing[0], task.complex_skill}
    out = []
    for name in dict.fromkeys(names):
        out += [(name, first)] + ([(name, other)] if name in extra else [])
    return out


def _record(name: str, task, state: str, seed: int, out: str) -> dict:
    from robotplay.commands.skill import run_skill

    return run_skill(name, task, state, seed, record=str(Path(out) / f"{name}_{state}.html"))


def _row(r: dict) -> str:
    cells = [r["skill"], r["kind"], r["state"], f"{r['sim_seconds']:.1f}",
             f"{r['object_yaw_before_deg']:.1f} → {r['object_yaw_after_deg']:.1f}",
             r["object_state_after"],
             {True: "success", False: "failure"}.get(r.get("reward_success"), ""),
             "" if r["healthy"] else r["reason"]]
    link = f'<a href="{Path(r["recording"]).name}">recording</a>'
    return "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in cells) + \
        f"<td>{link}</td></tr>"


def write_index(out: Path, results: list[dict], seed: int) -> Path:
    head = ["skill", "kind", "start state", "sim s", "yaw (deg)", "state after",
            "reward", "problem", ""]
    page = ("<!doctype html><meta charset='utf-8'><title>robotplay skill recordings</title>"
            "<style>body{font-family:sans-serif}td,th{padding:2px 10px;text-align:left}"
            "</style><h1>robotplay: one recording per skill</h1>"
            f"<p>Randomised object of seed {seed}; made by <code>tools/record_skills.py</code>."
            "</p><table><tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr>"
            + "".join(_row(r) for r in results) + "</table>")
    path = out / "index.html"
    path.write_text(page)
    return path


def main(argv=None) -> int:
    from robotplay.parallel import run_tasks

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", action="append", metavar="NAME[:SEED]",
                    help="task (repeatable; default book_grasp), optionally its own seed")
    ap.add_argument("--out", default="out/recordings")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=1)
    a = ap.parse_args(argv)
    from tasks import load_task

    for spec in a.task or ["book_grasp"]:
        name, _, seed_text = spec.partition(":")
        seed = int(seed_text) if seed_text else a.seed
        task = load_task(name)
        out = Path(a.out) / task.name
        out.mkdir(parents=True, exist_ok=True)
        results = run_tasks(_record, [(n, task, s, seed, str(out)) for n, s in runs(task)],
                            a.workers, f"{task.name} recordings")
        (out / "runs.json").write_text(json.dumps(results, indent=1))
        print(f"wrote {len(results)} recordings; open {write_index(out, results, seed)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
