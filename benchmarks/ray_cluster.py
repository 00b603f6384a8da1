"""A batched physical play session on a two-node Ray cluster equals the process pool's, and
losing the worker node mid-batch loses no roll-out.

Runs the same seeded session (simulated robot) twice: on the local process pool, and on a
Ray cluster of two nodes on 127.0.0.1 (a head and a worker node, one CPU each: Ray's
``cluster_utils``, the single-machine stand-in for ``ray start --head`` plus
``ray start --address`` on a second machine), whose worker node is killed (SIGKILL) once
``--kill-after`` roll-outs are stored. Compares the stores row by row and saves
benchmarks/results/ray_cluster/ray_cluster.json.

Run: .venv/bin/python benchmarks/ray_cluster.py [--rollouts 8] [--kill-after 3]
"""

from __future__ import annotations

import argparse
import json
import os
import sqlite3
import sys
import threading
import time
from pathlib import Path

_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]
sys.path.insert(0, str(_HERE.parent))

from benchmarks.run_record import RESULTS, record_run  # noqa: E402

OUT = RESULTS / "ray_cluster" / "ray_cluster.json"


def _rollouts(d: Path) -> int:
    try:
        with sqlite3.connect(f"file:{d / 'experiment.sqlite'}?mode=ro", uri=True) as c:
            return c.execute("SELECT count(*) FROM rollouts").fetchone()[0]
    except sqlite3.Error:
        return 0


def _timeless(row: dict) -> dict:
    """A roll-out's record without its wall times (the only fields a runner may change)."""
    return {**row, "wall_seconds": 0,
            "steps": [{**st, "wall_seconds": 0} for st in row.get("steps", [])]}


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--task", default="book_grasp_nominal")
    ap.add_argument("--samples-per-state", type=int, default=2)
    ap.add_argument("--rollouts", type=int, default=8)
    ap.add_argument("--kill-after", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--work", default="out/bench_ray_cluster")
    ap.add_argument("--out", default=str(OUT))
    a = ap.parse_args(argv)
    os.environ["RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER"] = "0"  # nodes on 127.0.0.1 only
    os.environ["RAY_USAGE_STATS_ENABLED"] = "0"
    from ray.cluster_utils import Cluster

    from robotplay.cli import main as cli
    from robotplay.parallel import shutdown_ray
    from robotplay.store import ExperimentStore

    t0 = time.perf_counter()
    work = Path(a.work)
    session = ["play", "--task", a.task, "--samples-per-state", str(a.samples_per_state),
               "--mode", "supervisor", "--rollouts", str(a.rollouts), "--batch", "2",
               "--seed", str(a.seed), "--workers", "2", "--no-record", "--quiet"]
    walls = {}
    pool = work / "pool"
    if not (pool / "summary.json").is_file():  # a finished pool run is reused
        assert cli([*session, *(["--resume"] if pool.exists() else []), "--out",
                    str(pool)]) == 0
    walls["pool"] = json.loads((pool / "summary.json").read_text())["wall_seconds"]["total"]
    cluster = Cluster(initialize_head=True, head_node_args={
        "num_cpus": 1, "node_ip_address": "127.0.0.1", "include_dashboard": False})
    worker = cluster.add_node(num_cpus=1, node_ip_address="127.0.0.1")
    out = work / f"cluster_{int(time.time())}"
    killed_at = []

    def kill():
        while _rollouts(out) < a.kill_after:
            time.sleep(0.05)
        killed_at.append(_rollouts(out))
        cluster.remove_node(worker, allow_graceful=False)

    threading.Thread(target=kill, daemon=True).start()
    t = time.perf_counter()
    try:
        assert cli([*session, "--ray", cluster.address, "--out", str(out)]) == 0
    finally:
        shutdown_ray()
        cluster.shutdown()
    walls["cluster"] = json.loads((out / "summary.json").read_text())["wall_seconds"]["total"]
    walls["cluster_with_startup"] = round(time.perf_counter() - t, 1)
    with ExperimentStore.open(pool) as p, ExperimentStore.open(out) as c:
        rows_p, rows_c = ([_timeless(r.meta()) for r in s.rollouts()] for s in (p, c))
        same = {"counts": p.counts() == c.counts(), "rollouts": rows_p == rows_c,
                "ecm": p.ecm_json() == c.ecm_json(), "samples": p.sample_keys() ==
                c.sample_keys()}
        outcomes = "".join("+" if r["success"] else "." for r in rows_c)
    result = {"command": "python benchmarks/ray_cluster.py " + " ".join(
        argv if argv is not None else sys.argv[1:]), "task": a.task,
        "samples_per_state": a.samples_per_state, "rollouts": a.rollouts, "seed": a.seed,
        "worker_node_killed_after_rollouts": killed_at[0] if killed_at else None,
        "same_as_process_pool": same, "outcomes": outcomes, "wall_seconds": walls}
    print(json.dumps(result, indent=1))
    dest = Path(a.out)
    dest.parent.mkdir(parents=True, exist_ok=True)
    dest.write_text(json.dumps(result, indent=1) + "\n")
    record_run(dest, time.perf_counter() - t0, argv)
    return result


if __name__ == "__main__":
    main()
