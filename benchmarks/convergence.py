"""Benchmark: the paper's full convergence study, vectorised, for the plain PS agent and the
authors' later active-learning agents, against per-agent loops.

Runs 10 000 agents x 1 500 roll-outs for N_p in {6, 20, 30, 39} under both reward models
for the agents ps, active and active+compose; reports wall time, peak memory, N_r (first
roll-out with average success >= 0.9) and, for the active agents, the reduction in N_r
against ps, the boredom rate and the extra preparatory skills a bored agent's paths cost.
Then times the same work done by straightforward per-agent Python loops of real
``learning.ecm.ECM`` (and ``learning.active.ActiveAgent``) agents on a subset of agents
and extrapolates. Prints tables and writes benchmarks/results/convergence/convergence.json (the keys
of the ps-only version are kept: ``models`` holds the ps agent) and the figures
benchmarks/results/convergence/convergence_<reward model>_{curves,rollouts}.png.

    .venv/bin/python benchmarks/convergence.py [--agents N] [--rollouts T] [--loop-agents K]
        [--agent ps active active+compose] [--model true-state predicted-state]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

from learning.active import ActiveParams
from learning.convergence import (
    AGENTS,
    REWARD_MODELS,
    StudyParams,
    check_agents,
    rollouts_to_threshold,
    simulate,
    simulate_agent,
    simulate_loop,
)
from learning.convergence_active_loop import simulate_active_loop
from robotplay.figures import plot_convergence

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from benchmarks.run_record import RESULTS, record_run  # noqa: E402

RESULTS = RESULTS / "convergence"
PREP = (6, 20, 30, 39)


def _row(r, n_sensing: int, n_states: int) -> dict:
    row = {"n_prep": r.n_prep, "n_r": r.rollouts_to_threshold,
           "n_r_at_0.85": rollouts_to_threshold(r.curve, 0.85),
           "final_success": r.final_success, "final_true_success": r.final_true_success,
           "every_combination_once": n_sensing * n_states * r.n_prep}
    if "bored" in r.extras:
        upto = slice(0, r.rollouts_to_threshold or r.curve.size)
        extra = r.extras["bored"] * r.extras["mean_path_length"]  # path skills per roll-out
        row.update(bored_final=float(r.extras["bored"][-75:].mean()),
                   path_skills_per_rollout_until_n_r=float(extra[upto].mean()),
                   path_skills_until_n_r=float(extra[upto].sum()))
        for k in ("composites_mean", "composites_max", "composites_full"):
            if k in r.extras:
                row[k] = r.extras[k]
    return row


def main(argv: list[str] | None = None) -> dict:
    started = time.perf_counter()
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--agents", type=int, default=10_000)
    ap.add_argument("--rollouts", type=int, default=1500)
    ap.add_argument("--loop-agents", type=int, default=20,
                    help="agents per N_p for the ps per-agent loop reference (0: skip)")
    ap.add_argument("--loop-agents-active", type=int, default=5,
                    help="agents per N_p for the active agents' (slower) loop references")
    ap.add_argument("--agent", nargs="+", default=list(AGENTS), dest="agent_kinds")
    ap.add_argument("--model", nargs="+", default=list(REWARD_MODELS), choices=REWARD_MODELS)
    ap.add_argument("--out", type=Path, default=RESULTS)
    args = ap.parse_args(argv)
    agents = check_agents(args.agent_kinds)
    report: dict = {"machine": {"python": platform.python_version(), "numpy": np.__version__,
                                "cpus": os.cpu_count(), "loadavg_start": os.getloadavg()},
                    "agents": args.agents, "rollouts": args.rollouts, "n_prep": list(PREP),
                    "active_params": ActiveParams().to_dict(), "models": {},
                    "by_agent": {a: {} for a in agents}, "curves": {a: {} for a in agents}}
    args.out.mkdir(parents=True, exist_ok=True)
    for model in args.model:
        params = StudyParams(n_agents=args.agents, n_rollouts=args.rollouts, n_prep=PREP,
                             reward_on=model)
        results = {}
        for agent in agents:
            t0 = time.perf_counter()
            walls = []
            results[agent] = []
            for n_prep in PREP:
                t1 = time.perf_counter()
                results[agent].append(simulate_agent(params, n_prep, agent))
                walls.append(time.perf_counter() - t1)
            wall = time.perf_counter() - t0
            entry = {"wall_s": wall, "wall_s_per_n_prep": dict(zip(map(str, PREP), walls,
                                                                   strict=True)),
                     "per_n_prep": [_row(r, params.n_sensing, params.n_states)
                                    for r in results[agent]]}
            report["by_agent"][agent][model] = entry
            report["curves"][agent][model] = {str(r.n_prep): np.round(r.curve, 5).tolist()
                                              for r in results[agent]}
            if agent == "ps":
                report["models"][model] = entry
            print(f"{model:>16} {agent:>15}: {wall:7.1f} s for {args.agents} agents x "
                  f"{args.rollouts} roll-outs x N_p {PREP}")
            for row in entry["per_n_prep"]:
                extra = ""
                if "bored_final" in row:
                    extra = (f"  bored(end)={row['bored_final']:.2f}  path skills/roll-out "
                             f"until N_r={row['path_skills_per_rollout_until_n_r']:.2f}")
                if "composites_mean" in row:
                    extra += f"  composites={row['composites_mean']:.2f}"
                print(f"{'':>34}N_p={row['n_prep']:>2}  N_r={row['n_r']!s:>5}  "
                      f"N_r(0.85)={row['n_r_at_0.85']!s:>5}  final={row['final_success']:.4f}"
                      f"  physical={row['final_true_success']:.4f}{extra}")
        plot_convergence(params, results, args.out, prefix=f"convergence_{model}")
    report["peak_rss_mib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

    # N_r of the active agents relative to ps (the acceptance criterion: N_p = 20, >= 7 %)
    if "ps" in agents:
        report["reduction_vs_ps"] = {}
        for agent in (a for a in agents if a != "ps"):
            for model in args.model:
                ps_rows = report["by_agent"]["ps"][model]["per_n_prep"]
                rows = report["by_agent"][agent][model]["per_n_prep"]
                red = {}
                for a, b in zip(ps_rows, rows, strict=True):
                    for key in ("n_r", "n_r_at_0.85"):
                        if a[key] and b[key]:
                            red[f"{key}@{a['n_prep']}"] = round(1.0 - b[key] / a[key], 4)
                report["reduction_vs_ps"].setdefault(agent, {})[model] = red
                print(f"{agent:>15} vs ps ({model}), fewer roll-outs to 0.9: "
                      + ", ".join(f"N_p={k[4:]} {100 * v:.1f}%" for k, v in red.items()
                                  if k.startswith("n_r@")))

    # Peak traced allocation (numpy reports to tracemalloc) of the largest ps case.
    if "ps" in agents:
        params = StudyParams(n_agents=args.agents, n_rollouts=args.rollouts, n_prep=(39,))
        tracemalloc.start()
        simulate(params, 39)
        report["peak_traced_mib_np39"] = tracemalloc.get_traced_memory()[1] / 2**20
        tracemalloc.stop()
        print(f"peak RSS {report['peak_rss_mib']:.0f} MiB; peak traced numpy memory for "
              f"ps N_p=39: {report['peak_traced_mib_np39']:.0f} MiB")

    # Same work by per-agent Python loops, on a subset of agents, extrapolated.
    if args.loop_agents > 0:
        params = StudyParams(n_agents=args.agents, n_rollouts=args.rollouts, n_prep=PREP)
        report["loop_reference_by_agent"] = {}
        for agent in agents:
            per_np = {}
            k = args.loop_agents if agent == "ps" else args.loop_agents_active
            for n_prep in PREP:
                t0 = time.perf_counter()
                if agent == "ps":
                    simulate_loop(params, n_prep, n_agents=k)
                else:
                    simulate_active_loop(params, n_prep, k, compose=agent == "active+compose")
                per_np[str(n_prep)] = (time.perf_counter() - t0) / k * args.agents
            loop_s = sum(per_np.values())
            vec_s = report["by_agent"][agent][args.model[-1]]["wall_s"]
            ref = {"agents_timed_per_n_prep": k, "extrapolated_s": loop_s,
                   "extrapolated_s_per_n_prep": per_np,
                   "us_per_rollout": loop_s / (args.agents * args.rollouts * len(PREP)) * 1e6,
                   "vectorised_s": vec_s, "speedup": loop_s / vec_s}
            report["loop_reference_by_agent"][agent] = ref
            if agent == "ps":
                report["loop_reference"] = ref
            print(f"{agent:>15} per-agent loop ({k} agents per N_p, "
                  f"extrapolated): {loop_s:.0f} s = {ref['us_per_rollout']:.1f} us/roll-out; "
                  f"vectorised {vec_s:.1f} s; speed-up x{loop_s / vec_s:.0f}")

    report["machine"]["loadavg_end"] = os.getloadavg()
    (args.out / "convergence.json").write_text(json.dumps(report, indent=1) + "\n")
    record_run(args.out / "convergence.json", time.perf_counter() - started, argv)
    print(f"wrote {args.out / 'convergence.json'}")
    return report


if __name__ == "__main__":
    main()
