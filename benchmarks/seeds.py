"""Does the learning hold on every seed? A named configuration (the demo, the paper-scale
session, the box, the hierarchy) run on a list of seeds, one session folder per seed.

Per seed it records the learned mapping with its probabilities, success over the last 10
and 20 roll-outs and per true state, the roll-out where the confidence threshold was
reached, the dominant sensing action and its CV accuracy, the fraction of roll-outs whose
sensing read the state right, whether the mapping is the task's true one (benchmark ground
truth, never shown to the learner), the wall time and the commit. Seeds run in parallel
processes (``--parallel``); every session is resumable: run the same command again and
finished seeds are read back, stopped ones continue (``--resume``). Saves
benchmarks/results/seeds_<config>/seeds.json.

Run: .venv/bin/python benchmarks/seeds.py --config demo --seeds 0 1 2 3 4 [--robot fake]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]
sys.path.insert(0, str(_HERE.parent))

from benchmarks.run_record import RESULTS, commit, record_run  # noqa: E402

BOOK = {"binding": "nothing", "top": "rotate_270", "open": "rotate_180", "bottom": "rotate_90"}
# name -> (CLI arguments, the true mapping of the dominant sensing's states, overrides)
CONFIGS = {
    "demo": (["play", "--task", "book_grasp_nominal", "--samples-per-state", "6",
              "--rollouts", "50", "--batch", "2", "--mode", "supervisor"], BOOK,
             {"h_init": 50.0}),
    "paper": (["play", "--task", "book_grasp", "--samples-per-state", "50", "--rollouts",
               "100", "--batch", "2", "--mode", "robot"], BOOK, {}),
    "box": (["play", "--task", "box_place", "--samples-per-state", "10", "--rollouts", "40",
             "--mode", "supervisor"], {"closed": "flip"}, {}),
    "hierarchy": (["hierarchy", "--goal", "lean_against_wall", "--goal", "drop_into_box",
                   "--samples-per-state", "10", "--rollouts", "60", "--batch", "2"], {}, {}),
}


def _last(successes: list, n: int) -> float | None:
    return round(sum(successes[-n:]) / len(successes[-n:]), 3) if successes else None


def play_record(d: Path, truth: dict) -> dict:
    """What a finished play session in ``d`` learned (from its summary.json)."""
    s = json.loads((d / "summary.json").read_text())
    mapping, probs = s["learned_mapping"], s["mapping_probabilities"]
    dom = s["dominant_sensing"]
    return {
        "learned_mapping": mapping,
        "mapping_probabilities": {st: probs[st].get(p) for st, p in mapping.items() if p},
        "true_mapping_learned": all(mapping.get(st) == p for st, p in truth.items()),
        "success_last_10": _last(s["successes"], 10),
        "success_last_20": _last(s["successes"], 20),
        "success_by_state": s.get("success_by_state"),
        "learned_at_rollout": s["learned_at_rollout"],
        "dominant_sensing": dom, "dominant_cv_accuracy": s["sensing"][dom]["cv_accuracy"],
        "sensing_read_right": s["rollout_classification_accuracy"],
        "rollouts": s["rollouts_done"], "unhealthy_rollouts": s["unhealthy_rollouts"],
        "wall_seconds": s["wall_seconds"].get("total")}


def hierarchy_record(d: Path) -> dict:
    doc = json.loads((d / "hierarchy.json").read_text())
    tasks = {name: play_record(d / name, {}) for name, t in doc["tasks"].items()
             if "skipped" not in t}
    lean = doc["tasks"].get("lean_against_wall", {}).get("probabilities", {})
    return {"tasks": tasks, "skipped": {n: t["skipped"] for n, t in doc["tasks"].items()
                                        if "skipped" in t},
            "lean_tabletop_grasp_p": {st: row.get("book_grasp") for st, row in lean.items()},
            "wall_seconds": round(sum(t["wall_seconds"] or 0 for t in tasks.values()), 1)}


def run_seed(config: str, seed: int, work: Path, robot: str, workers: int,
             extra: list[str]) -> dict:
    """Run (or continue, or read back) one seed's session; its record."""
    argv, truth, overrides = CONFIGS[config]
    d = work / f"seed_{seed}"
    done = d / ("hierarchy.json" if argv[0] == "hierarchy" else "summary.json")
    if not done.is_file():
        cmd = [*argv, *extra, "--seed", str(seed), "--robot", robot, "--workers",
               str(workers), "--quiet", "--out", str(d)]
        if argv[0] == "play" and (d / "experiment.sqlite").is_file():
            cmd = [*cmd, "--resume"]
        elif overrides:
            d.mkdir(parents=True, exist_ok=True)
            cfg = work / f"config_{config}.json"
            cfg.write_text(json.dumps(overrides))
            cmd = [*cmd, "--config", str(cfg)]
        t0 = time.perf_counter()
        r = subprocess.run([sys.executable, "-m", "robotplay.cli", *cmd],
                           capture_output=True, text=True)
        if r.returncode != 0:
            return {"seed": seed, "error": (r.stderr.strip().splitlines() or ["?"])[-1]}
        print(f"seed {seed}: {time.perf_counter() - t0:.0f} s", flush=True)
    rec = hierarchy_record(d) if argv[0] == "hierarchy" else play_record(d, truth)
    return {"seed": seed, "folder": d.name, **rec}


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", choices=list(CONFIGS), required=True)
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    ap.add_argument("--robot", choices=["sim", "fake"], default="sim")
    ap.add_argument("--parallel", type=int, default=1, help="seeds run at once")
    ap.add_argument("--rollouts", type=int, default=None, help="override (quick checks)")
    ap.add_argument("--work", default=None, help="session folders (default out/seeds_<config>)")
    ap.add_argument("--out", default=None,
                    help="result file (default benchmarks/results/seeds_<config>/seeds.json)")
    a = ap.parse_args(argv)
    if a.parallel < 1:
        ap.error("--parallel must be >= 1")
    t0 = time.perf_counter()
    work = Path(a.work or f"out/seeds_{a.config}")
    work.mkdir(parents=True, exist_ok=True)
    workers = max(1, (os.cpu_count() or 1) // a.parallel)
    extra = ["--rollouts", str(a.rollouts)] if a.rollouts else []
    with ThreadPoolExecutor(a.parallel) as pool:
        rows = list(pool.map(lambda s: run_seed(a.config, s, work, a.robot, workers, extra),
                             a.seeds))
    ok = [r for r in rows if "error" not in r]
    summary = {"seeds": len(rows), "failed_to_run": len(rows) - len(ok)}
    if a.config != "hierarchy":
        summary["true_mapping_learned"] = sum(r["true_mapping_learned"] for r in ok)
        summary["true_mapping_and_last_10_at_least_0.8"] = sum(
            r["true_mapping_learned"] and (r["success_last_10"] or 0) >= 0.8 for r in ok)
    result = {"command": "python benchmarks/seeds.py " + " ".join(
        argv if argv is not None else sys.argv[1:]), "config": a.config,
        "session": CONFIGS[a.config][0] + extra, "robot": a.robot, "commit": commit(),
        "summary": summary, "seeds": rows}
    print(json.dumps(summary, indent=1))
    out = Path(a.out) if a.out else RESULTS / f"seeds_{a.config}" / "seeds.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(result, indent=1) + "\n")
    record_run(out, time.perf_counter() - t0, argv)
    return result


if __name__ == "__main__":
    main()
