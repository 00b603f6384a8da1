"""What batched roll-outs cost in learning (``robotplay play --batch K``), from the
convergence study: roll-outs to the success threshold against the batch size K.

In a batch of K roll-outs every walk is drawn from the ECM as it was at the batch's start,
and the K updates are applied afterwards, in order; K = 1 is the sequential agent. Runs the
``ps`` agent of the paper's study (10 000 agents x 1 500 roll-outs, its three sensing
accuracies) for K = 1, 2, 4, 8, 16 and N_p = 6, 20, both reward models (thresholds 0.9
predicted-state, 0.85 true-state: the true-state ceiling is 0.93 x 0.98 = 0.911). Prints a
table and saves benchmarks/results/batching/batching.json.

Run: .venv/bin/python benchmarks/batching.py [--agents 10000]
"""

import argparse
import dataclasses as dc
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.run_record import RESULTS, record_run  # noqa: E402
from learning.convergence import StudyParams, simulate  # noqa: E402

OUT = RESULTS / "batching" / "batching.json"


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--agents", type=int, default=10_000)
    ap.add_argument("--rollouts", type=int, default=1500)
    ap.add_argument("--batches", type=int, nargs="+", default=[1, 2, 4, 8, 16])
    ap.add_argument("--prep", type=int, nargs="+", default=[6, 20])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default=str(OUT))
    a = ap.parse_args(argv)
    rows = []
    t0 = time.perf_counter()
    for reward_on, threshold in (("predicted-state", 0.9), ("true-state", 0.85)):
        base = StudyParams(n_agents=a.agents, n_rollouts=a.rollouts, n_prep=tuple(a.prep),
                           reward_on=reward_on, threshold=threshold, seed=a.seed)
        for n_prep in a.prep:
            ref = None
            for k in a.batches:
                r = simulate(dc.replace(base, batch=k), n_prep)
                n_r = r.rollouts_to_threshold
                ref = n_r if k == 1 else ref
                row = {"reward_on": reward_on, "threshold": threshold, "n_prep": n_prep,
                       "batch": k, "rollouts_to_threshold": n_r,
                       "relative_to_k1": None if n_r is None or not ref else round(n_r / ref, 3),
                       "final_success": round(r.final_success, 4)}
                rows.append(row)
                print(f"{reward_on:15s} N_p={n_prep:2d} K={k:2d}: N_r={n_r} "
                      f"({row['relative_to_k1']}x) final {r.final_success:.3f}", flush=True)
    doc = {"command": "python benchmarks/batching.py " + " ".join(argv or sys.argv[1:]),
           "agents": a.agents, "rollouts": a.rollouts, "seed": a.seed, "rows": rows,
           "wall_seconds": round(time.perf_counter() - t0, 1)}
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(doc, indent=1) + "\n")
    record_run(out, time.perf_counter() - t0, argv)
    print(f"wrote {out}")
    return doc


if __name__ == "__main__":
    main()
