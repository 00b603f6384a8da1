"""A grasp, then a placement skill (drop_into_box, lean_against_wall), on randomised books.

For each book (seeded draw from the grasp's task; state ``binding`` for the tabletop grasp
``book_grasp``, the states in turn for ``--grasp handover_grasp``, which works from any state
and holds the book by the edge that faced away): build the World on
the scene ``bimanual_table_placements`` (the table scene plus the welded wall board and open
bin), run the grasp; if its force-measured reward says the book is held, run the placement
skill(s). With ``--skill both`` the state after the grasp is cloned and each placement starts
from the same grasp. Trials whose grasp failed are counted and skipped.

Each placement is scored twice: by the tasks' own measured reward (``measured``: the camera's
view of the book at the skill's end and the empty wrist, ``tasks.vocabulary.measured_reward``,
what the learner is given) and by the experimenter's ground truth:

- ``drop_into_box``: one second after the hand opens and at the skill's end, the book's centre
  of mass is inside the bin's inner footprint and below its rim, and the book is at rest.
- ``lean_against_wall``: one second after the hand lets go (end of ``release_fingers``) the
  book stands on its fore-edge (binding up) tilted <= 35 deg from vertical, its point nearest
  the wall within 2.5 cm of the wall's front face, its centre within the wall's length, and at
  rest.

"At rest" (what a camera sees): from that moment to the skill's end (>= 0.8 s later) the book
moves < 5 mm and turns < 3 deg. The instantaneous speeds are reported, not judged: the lagged
solver leaves a book standing on its fore-edge rocking in a tiny limit cycle (0.02-0.15 rad/s,
sub-millimetre), and a book that just settled can read ~1 rad/s at an instant.
The skill is run one phase at a time so that the book can be looked at between phases; for
skills whose frames are only world and start (checked) this is the same motion as one
program.

Run (one simulation process; the JSON holds the exact command and commit):
    .venv/bin/python benchmarks/placements.py --skill both --n 10 --seed 7
    .venv/bin/python benchmarks/placements.py --skill both --grasp handover_grasp --n 8
"""

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

# Run as a script, this folder is sys.path[0] and its skills.py would shadow the skills package.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]
sys.path.insert(0, str(_HERE.parent))

from benchmarks.run_record import RESULTS, record_run  # noqa: E402

FOLDERS = {"book_grasp": "placements_tabletop", "handover_grasp": "placements_handover"}
SCENE = "bimanual_table_placements"
SKILLS = ("drop_into_box", "lean_against_wall")
GRASPS = ("book_grasp", "handover_grasp")
# The phase at whose end the hand has let go of the book.
RELEASE_PHASE = {"drop_into_box": "release", "lean_against_wall": "release_fingers"}
# Furniture geometry (models/objects/bin.sdf, wall.sdf), in the bodies' frames.
BIN_INNER_HALF = (0.14, 0.18)  # x, y
BIN_RIM_Z = 0.14
WALL_HALF_LENGTH = 0.20
MAX_TILT_DEG = 35.0
WALL_GAP_M = 0.025


def scenario():
    from pydrake.multibody.parsing import LoadModelDirectives

    import models
    from diagrams.scenario import Scenario

    return Scenario(directives=LoadModelDirectives(str(models.scene_path(SCENE))).directives)


def book_state(world) -> dict:
    """Ground truth of the book now: centre of mass, axes, velocities, corners."""
    p = world.object_params
    X = world.object_pose()
    R = X.rotation().matrix()
    com = X @ np.array([0.0, 0.0, p.thickness / 2])
    V = world.plant.EvalBodySpatialVelocityInWorld(world._plant_ctx,
                                                   world.plant.GetBodyByName("book"))
    corners = np.array([X @ np.array([sx * p.width / 2, sy * p.length / 2, z])
                        for sx in (-1, 1) for sy in (-1, 1) for z in (0.0, p.thickness)])
    # tilt of the binding->fore-edge axis (book x) from straight down: 0 = standing on the
    # fore-edge, binding up
    tilt = float(np.degrees(np.arccos(np.clip(-R[2, 0], -1.0, 1.0))))
    return {"t": world.context.get_time(), "com": com, "R": R, "corners": corners,
            "tilt_deg": tilt, "speed": float(np.linalg.norm(V.translational())),
            "spin": float(np.linalg.norm(V.rotational()))}


def at_rest(a: dict, b: dict) -> tuple[bool, dict]:
    turn = float(np.degrees(np.arccos(np.clip((np.trace(a["R"].T @ b["R"]) - 1) / 2, -1, 1))))
    moved = float(np.linalg.norm(b["com"] - a["com"]))
    d = {"speed_mps": round(a["speed"], 4), "spin_radps": round(a["spin"], 3),
         "moved_after_m": round(moved, 4), "turned_after_deg": round(turn, 2),
         "rest_window_s": round(b["t"] - a["t"], 2)}
    ok = moved < 0.005 and turn < 3.0
    return ok, d


def judge_drop(world, s1: dict, end: dict) -> dict:
    X_bin = world.body_pose("bin")
    inside = []
    for s in (s1, end):
        c = X_bin.inverse() @ s["com"]
        inside.append(bool(abs(c[0]) < BIN_INNER_HALF[0] and abs(c[1]) < BIN_INNER_HALF[1]
                           and c[2] < BIN_RIM_Z))
    c = X_bin.inverse() @ end["com"]
    rest, d = at_rest(s1, end)
    d.update({"com_in_bin_m": [round(float(v), 4) for v in c],
              "tilt_deg": round(end["tilt_deg"], 1)})
    if not all(inside):
        return {"success": False, "reason": "the book's centre is not inside the bin", **d}
    if not rest:
        return {"success": False, "reason": "the book is not at rest", **d}
    return {"success": True, "reason": "book in the bin", **d}


def judge_lean(world, s1: dict, end: dict) -> dict:
    X_wall = world.body_pose("wall_board")
    # wall frame: +x out of the front face (towards the robot), origin on the face's bottom edge
    c_w = X_wall.inverse() @ s1["com"]
    corners_w = np.array([X_wall.inverse() @ q for q in s1["corners"]])
    gap = float(corners_w[:, 0].min())  # the book's point nearest to the wall plane
    rest, d = at_rest(s1, end)
    d.update({"tilt_deg": round(s1["tilt_deg"], 1), "wall_gap_m": round(gap, 4),
              "com_along_wall_m": round(float(c_w[1]), 4)})
    if s1["tilt_deg"] > MAX_TILT_DEG:
        return {"success": False, "reason": f"tilt {s1['tilt_deg']:.0f} deg > {MAX_TILT_DEG:g}",
                **d}
    if not (-0.002 < gap < WALL_GAP_M) or abs(c_w[1]) > WALL_HALF_LENGTH:
        return {"success": False, "reason": f"not at the wall (gap {gap:.3f} m)", **d}
    if not rest:
        return {"success": False, "reason": "the book is not at rest", **d}
    return {"success": True, "reason": "book stands at the wall", **d}


def run_placement(world, name: str) -> dict:
    from skills.library import get_skill
    from skills.phases import Program

    skill = get_skill(name)
    frames = {t.frame for ph in skill.phases for t in ph.arms.values() if not t.hold}
    if not frames <= {"world", "start"} or any(ph.reobserve for ph in skill.phases):
        raise SystemExit(f"{name}: phase-by-phase running needs world/start frames only")
    wall0, t0 = time.perf_counter(), world.context.get_time()
    t_release, s1, hold_F = None, None, []
    for ph in skill.program().phases:
        run = world.run(Program([ph]), ph.name)
        if not run.healthy:
            return {"success": False, "reason": run.reason, "healthy": False}
        if ph.name == RELEASE_PHASE[name]:
            t_release = world.context.get_time()
        elif t_release is not None and s1 is None and \
                world.context.get_time() >= t_release + 1.0 - 1e-6:
            s1 = book_state(world)
        if ph.log and run.log:
            hold_F.extend(np.linalg.norm(run.log["right"]["F"], axis=1))
    end = book_state(world)
    s1 = s1 or end
    r = (judge_drop if name == "drop_into_box" else judge_lean)(world, s1, end)
    if hold_F and np.median(hold_F) > 1.0:
        r.update(success=False, reason=f"the wrist still reads {np.median(hold_F):.1f} N")
    r.update(healthy=True, after_release_s=round(s1["t"] - (t_release or s1["t"]), 2),
             sim_seconds=round(world.context.get_time() - t0, 2),
             wall_seconds=round(time.perf_counter() - wall0, 2))
    return r


def trial(task, seed_seq, names, state: str = "binding") -> dict:
    from skills.library import get_skill
    from skills.sampling import draw_object, placed_scenario
    from skills.world import World
    from tasks.vocabulary import held_reward

    draw = draw_object(np.random.default_rng(seed_seq), task)
    p = draw.params
    out = {"book": {"width": round(p.width, 4), "length": round(p.length, 4),
                    "thickness": round(p.thickness, 4), "mass": round(p.mass, 3),
                    "dx": round(draw.dx, 4), "dy": round(draw.dy, 4),
                    "dyaw_deg": round(draw.dyaw_deg, 2)}, "state": state}
    wall0 = time.perf_counter()
    world = World(placed_scenario(scenario(), task, draw, state), p)
    g = get_skill(task.complex_skill).run(world)
    rep = held_reward(g.log, task.reward.held) if g.log else None
    out["grasp"] = {"success": bool(rep and rep.success and g.healthy),
                    "reason": (rep.reason if rep else "no log") if g.healthy else g.reason,
                    "wall_seconds": round(time.perf_counter() - wall0, 2)}
    if not out["grasp"]["success"]:
        return out
    saved = world.context.Clone()
    for name in names:
        for measured in (False, True):
            world.context.SetTimeStateAndParametersFrom(saved)
            world.simulator.Initialize()
            if not measured:  # the experimenter's look 1 s after release
                out[name] = run_placement(world, name)
                continue
            # the task's own reward: the camera's view at the skill's end, the empty wrist
            from tasks import load_task
            from tasks.vocabulary import measured_reward

            rew = measured_reward(load_task(name), get_skill(name).run(world))
            out[name]["measured"] = {"success": bool(rew.success), "reason": rew.reason,
                                     **{k: round(float(v), 4) for k, v in rew.details.items()}}
    return out


def git_commit() -> str:
    try:
        sha = subprocess.run(["git", "rev-parse", "HEAD"], cwd=_HERE, capture_output=True,
                             text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain"], cwd=_HERE,
                               capture_output=True, text=True).stdout.strip()
        return sha + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main(argv=None) -> dict:
    from tasks import load_task

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--skill", default="both", choices=[*SKILLS, "both"])
    ap.add_argument("--n", type=int, default=10, help="books")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--grasp", default="book_grasp", choices=GRASPS)
    ap.add_argument("--out-dir", default=None,
                    help="default benchmarks/results/placements_<grasp>/")
    a = ap.parse_args(argv)
    names = list(SKILLS) if a.skill == "both" else [a.skill]
    task = load_task(a.grasp)
    states = ["binding"] if a.grasp == "book_grasp" else list(task.state_names)
    seeds = np.random.SeedSequence(a.seed).spawn(a.n)
    commit = git_commit()  # of the code that runs (read before any later edit)
    t0 = time.perf_counter()
    trials = []
    for j, ss in enumerate(seeds):
        r = trial(task, ss, names, states[j % len(states)])
        r["trial"] = j
        trials.append(r)
        b = r["book"]
        head = (f"[{j:2d}] {r['state']:8s} w {b['width']:.3f} t {b['thickness']:.3f} "
                f"m {b['mass']:.2f} "
                f"grasp {'OK  ' if r['grasp']['success'] else 'fail'}")
        if not r["grasp"]["success"]:
            print(f"{head} ({r['grasp']['reason']}): skipped", flush=True)
            continue
        for n in names:
            x = r[n]
            m = x.get("measured", {})
            print(f"{head} | {n}: {'OK  ' if x['success'] else 'fail'} {x['reason']}"
                  f" (tilt {x.get('tilt_deg', float('nan')):.1f} deg); measured reward: "
                  f"{'OK' if m.get('success') else 'fail'} {m.get('reason', '')}", flush=True)
    grasped = [t for t in trials if t["grasp"]["success"]]
    command = "python benchmarks/placements.py " + " ".join(
        argv if argv is not None else sys.argv[1:])
    results = {}
    for n in names:
        ok = [t[n]["success"] for t in grasped]
        measured = [t[n].get("measured", {}).get("success", False) for t in grasped]
        summary = {"books": a.n, "grasp_failures": a.n - len(grasped),
                   "placements": len(ok), "successes": int(sum(ok)),
                   "success_rate": round(float(np.mean(ok)), 3) if ok else None,
                   "measured_successes": int(sum(measured)),
                   "agree": int(sum(a == b for a, b in zip(ok, measured, strict=True)))}
        res = {"command": command, "commit": commit, "skill": n, "grasp": a.grasp,
               "scene": SCENE,
               "seed": a.seed, "summary": summary,
               "wall_seconds": round(time.perf_counter() - t0, 1),
               "trials": [{"trial": t["trial"], "book": t["book"], "state": t["state"],
                           "grasp": t["grasp"],
                           **({n: t[n]} if n in t else {})} for t in trials]}
        suffix = "" if a.grasp == "book_grasp" else f"_{a.grasp}"
        out = Path(a.out_dir or RESULTS / FOLDERS[a.grasp]) / f"placements_{n}{suffix}.json"
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(res, indent=1) + "\n")
        print(n, json.dumps(summary), "->", out)
        results[n] = res
        record_run(out, time.perf_counter() - t0, argv)
    return results


if __name__ == "__main__":
    main()
