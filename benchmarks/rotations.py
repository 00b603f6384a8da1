"""Benchmark of the preparatory skills rotate_90 / rotate_180 / rotate_270 and flip.

For every skill and every start state (book yaw 0, 90, 180, 270 deg) it runs N randomised
books (models.book.sample_book_params, seeded numpy Generator) with small pose noise
(centre +-1 cm, yaw +-5 deg), each in a fresh world, and measures with the experimenter's
ground truth (never available to the skills):

- rotations: yaw error against the target (start yaw + 90 / 180 / 270 deg), the centre's
  drift on the table, whether the book ends flat; success = healthy, |error| <= 15 deg,
  drift <= 3 cm and flat;
- flip: the outcome (flipped = lying on its former top cover, flat = lying unflipped,
  not_flat = resting on an edge or on a hand, unhealthy), drift;
- timing: simulated and wall seconds per run.

Prints a summary and writes benchmarks/results/rotations/rotations.json. Example:

    .venv/bin/python benchmarks/rotations.py --n 8 --n-by-skill rotate_180=5,rotate_270=5 \
        --n-flip 5 --seed 0
"""

import argparse
import dataclasses as dc
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

TARGETS = {"rotate_90": 90.0, "rotate_180": 180.0, "rotate_270": 270.0}
from benchmarks.run_record import RESULTS, record_run  # noqa: E402
from tasks import load_task  # noqa: E402
from tasks.vocabulary import wrap_deg  # noqa: E402

TOLERANCE_DEG = 15.0
MAX_DRIFT_M = 0.03


def run_trial(skill_name: str, state_yaw: float, rng: np.random.Generator) -> dict:
    from diagrams.scenario import load_scenario
    from models.book import sample_book_params
    from skills.library import get_skill
    from skills.world import World

    params = sample_book_params(rng)
    x = 0.58 + float(rng.uniform(-0.01, 0.01))
    y = float(rng.uniform(-0.01, 0.01))
    yaw = state_yaw + float(rng.uniform(-5.0, 5.0))
    scenario = load_scenario()
    scenario.object_placement = dc.replace(scenario.object_placement, x=x, y=y, yaw_deg=yaw)
    wall0 = time.perf_counter()
    world = World(scenario, params)
    X0 = world.object_pose()
    y0 = world.object_yaw_deg()
    result = get_skill(skill_name).run(world)
    X1 = world.object_pose()
    R = X1.rotation().matrix()
    drift = float(np.linalg.norm(X1.translation()[:2] - X0.translation()[:2]))
    rec = {
        "skill": skill_name, "start_yaw_deg": round(yaw, 3),
        "book": {k: round(float(v), 4) for k, v in dc.asdict(params).items()
                 if isinstance(v, float)},
        "healthy": bool(result.healthy), "reason": result.reason,
        "yaw_change_deg": round(wrap_deg(world.object_yaw_deg() - y0), 3),
        "drift_m": round(drift, 4),
        "up_z": round(float(R[2, 2]), 4),
        "sim_s": round(float(result.sim_seconds), 3),
        "wall_s": round(float(result.wall_seconds), 3),
        "wall_with_setup_s": round(time.perf_counter() - wall0, 3),
    }
    if skill_name in TARGETS:
        err = wrap_deg(rec["yaw_change_deg"] - TARGETS[skill_name])
        flat = R[2, 2] > np.cos(np.radians(5.0))
        rec.update(error_deg=round(err, 3), flat=bool(flat),
                   success=bool(result.healthy and abs(err) <= TOLERANCE_DEG
                                and drift <= MAX_DRIFT_M and flat))
    else:
        if not result.healthy:
            outcome = "unhealthy"
        elif R[2, 2] < -0.95:
            outcome = "flipped"
        elif R[2, 2] > 0.95:
            outcome = "flat"
        else:
            outcome = "not_flat"
        rec["outcome"] = outcome
    return rec


def summarise(recs: list[dict]) -> dict:
    out = {"n": len(recs),
           "sim_s_mean": round(float(np.mean([r["sim_s"] for r in recs])), 2),
           "wall_s_mean": round(float(np.mean([r["wall_s"] for r in recs])), 2),
           "drift_cm_mean": round(100 * float(np.mean([r["drift_m"] for r in recs])), 2),
           "drift_cm_max": round(100 * float(np.max([r["drift_m"] for r in recs])), 2),
           "healthy": int(sum(r["healthy"] for r in recs))}
    if "error_deg" in recs[0]:
        e = np.array([r["error_deg"] for r in recs])
        out.update(success_rate=round(float(np.mean([r["success"] for r in recs])), 3),
                   within_15deg=round(float(np.mean(np.abs(e) <= TOLERANCE_DEG)), 3),
                   error_deg_mean=round(float(e.mean()), 2),
                   error_deg_std=round(float(e.std()), 2),
                   error_deg_abs_max=round(float(np.abs(e).max()), 2),
                   flat=int(sum(r["flat"] for r in recs)))
    else:
        for k in ("flipped", "flat", "not_flat", "unhealthy"):
            out[k] = int(sum(r["outcome"] == k for r in recs))
        out["flipped_rate"] = round(out["flipped"] / len(recs), 3)
        out["flat_after_rate"] = round((out["flipped"] + out["flat"]) / len(recs), 3)
    return out


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=10, help="books per start state (rotations)")
    ap.add_argument("--n-flip", type=int, default=5, help="books per start state (flip)")
    ap.add_argument("--n-by-skill", default="",
                    help="per-skill overrides, e.g. rotate_180=5,rotate_270=5")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--task", default="book_grasp", help="the task whose states to start from")
    ap.add_argument("--skills", default="rotate_90,rotate_180,rotate_270,flip")
    ap.add_argument("--out", default=str(RESULTS / "rotations" / "rotations.json"))
    args = ap.parse_args(argv)
    skills = [s for s in args.skills.split(",") if s]
    states = load_task(args.task).state_yaws()
    n_by_skill = {k: int(v) for k, v in (kv.split("=") for kv in args.n_by_skill.split(",") if kv)}
    report = {"command": "python benchmarks/rotations.py " + " ".join(argv or sys.argv[1:]),
              "seed": args.seed, "n_per_state": args.n, "n_flip_per_state": args.n_flip,
              "n_by_skill": n_by_skill,
              "tolerance_deg": TOLERANCE_DEG, "max_drift_m": MAX_DRIFT_M,
              "pose_noise": {"xy_m": 0.01, "yaw_deg": 5.0}, "skills": {}, "trials": []}
    wall0 = time.perf_counter()
    for k_skill, skill in enumerate(skills):
        n = n_by_skill.get(skill, args.n_flip if skill == "flip" else args.n)
        by_state = {}
        for k_state, (state, yaw) in enumerate(states.items()):
            # one independent, reproducible stream per (seed, skill, start state)
            rng = np.random.default_rng([args.seed, k_skill, k_state])
            recs = []
            for i in range(n):
                rec = run_trial(skill, yaw, rng)
                rec.update(state=state, index=i)
                recs.append(rec)
                tag = (f"err={rec['error_deg']:+6.1f}" if "error_deg" in rec
                       else f"{rec['outcome']:9s}")
                print(f"{skill:10s} {state:7s} #{i}: {tag} drift={rec['drift_m'] * 100:4.1f}cm "
                      f"sim={rec['sim_s']:.1f}s wall={rec['wall_s']:.1f}s", flush=True)
            by_state[state] = summarise(recs)
            report["trials"].extend(recs)
        all_recs = [r for r in report["trials"] if r["skill"] == skill]
        report["skills"][skill] = {"all": summarise(all_recs), "by_state": by_state}
    report["wall_s_total"] = round(time.perf_counter() - wall0, 1)
    print("\nsummary")
    for skill, s in report["skills"].items():
        a = s["all"]
        if "success_rate" in a:
            print(f"  {skill}: success {a['success_rate']:.0%} (n={a['n']}), error "
                  f"{a['error_deg_mean']:+.1f} +- {a['error_deg_std']:.1f} deg "
                  f"(|max| {a['error_deg_abs_max']:.1f}), drift {a['drift_cm_mean']:.1f} cm "
                  f"(max {a['drift_cm_max']:.1f}), {a['sim_s_mean']:.1f} s sim / "
                  f"{a['wall_s_mean']:.1f} s wall")
            for st, b in s["by_state"].items():
                print(f"      {st:7s} success {b['success_rate']:.0%} error "
                      f"{b['error_deg_mean']:+.1f} +- {b['error_deg_std']:.1f}")
        else:
            print(f"  {skill}: flipped {a['flipped']}/{a['n']}, flat unflipped {a['flat']}, "
                  f"not flat {a['not_flat']}, unhealthy {a['unhealthy']}; drift "
                  f"{a['drift_cm_mean']:.1f} cm (max {a['drift_cm_max']:.1f}), "
                  f"{a['sim_s_mean']:.1f} s sim / {a['wall_s_mean']:.1f} s wall")
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(report, indent=1))
    record_run(out, report["wall_s_total"], argv)
    print(f"wrote {out}")
    return report


if __name__ == "__main__":
    main()
