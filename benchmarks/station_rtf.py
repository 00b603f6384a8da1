"""Real-time factor of the station (MeshCat off): free motion, the contact-rich press, a ceiling.

* ``free_motion``: both arms move between four targets (8 s, no contact).
* ``contact_press``: ``robotplay station``'s scripted motion (reach, guarded descent onto the
  book, a 3 s, 10 N press, release).
* ``ceiling``: the same scene and the same contacts with only Drake's C++ step running. The
  skill is run once through the whole station while a Simulator monitor records, at every
  plant step, the plant's state and the inputs the Python systems gave the plant (arm
  torques, the hands' desired joint states: their PD runs in the plant); then a
  plant + scene graph alone (same scenario, same book) is started from the recorded state and
  driven by C++ zero-order-hold sources replaying those actuations (the plant steps on exactly
  the same inputs, so it retraces the same contacts; ``replay_state_error`` checks it). No
  Python system runs in the timed part: it is the time the station would take if the
  controllers, sensors, logger and driver cost nothing.

Each figure is the median over ``--repeats`` fresh worlds of simulated seconds / wall seconds
of ``World.run`` (or of the replay's ``AdvanceTo``), in one process, one core. Results are
kept per ``--label`` (e.g. ``before`` measured on the code before a change, ``after``) in
benchmarks/results/station_rtf/station_rtf.json, so the file holds both sides of a comparison.

Run: .venv/bin/python benchmarks/station_rtf.py --label after [--repeats 3] [--only press]
"""

import argparse
import cProfile
import io
import json
import pstats
import re
import statistics
import sys
import time
from pathlib import Path

import numpy as np

# Run as a script, this folder is sys.path[0] and its skills.py would shadow the skills package.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]
sys.path.insert(0, str(_HERE.parent))

from benchmarks.run_record import RESULTS, record_run  # noqa: E402
from diagrams.scenario import load_scenario  # noqa: E402
from robotplay.commands.station import STIFF, demo_program  # noqa: E402
from skills.phases import ArmTarget, Phase, Program  # noqa: E402
from skills.world import World  # noqa: E402

OUT = RESULTS / "station_rtf" / "station_rtf.json"


def free_motion() -> Program:
    phases = []
    for i in range(4):
        dy = 0.08 if i % 2 == 0 else -0.04
        phases.append(Phase(f"move{i}", 2.0, {
            "left": ArmTarget([0.0, 0.10 + dy, 0.20], stiffness=STIFF),
            "right": ArmTarget([0.0, -0.10 - dy, 0.20], stiffness=STIFF)}))
    return Program(phases)


def press() -> Program:
    return demo_program(10.0, hold=3.0)


PROGRAMS = {"free_motion": free_motion, "contact_press": press}


def measure(program: Program, repeats: int) -> dict:
    """Median RTF of World.run over ``repeats`` fresh worlds."""
    rtf, rtf_cpu, wall, sim, healthy = [], [], [], 0.0, True
    for _ in range(repeats):
        world = World(load_scenario(), settle=0.0)
        t, c = time.perf_counter(), time.process_time()
        res = world.run(program, "bench")
        w, c = time.perf_counter() - t, time.process_time() - c
        sim, healthy = res.sim_seconds, healthy and res.healthy
        wall.append(w)
        rtf.append(res.sim_seconds / w)
        rtf_cpu.append(res.sim_seconds / c)
    return _summary(sim, wall, rtf, rtf_cpu) | {"healthy": healthy}


def _summary(sim, wall, rtf, rtf_cpu) -> dict:
    return {"sim_seconds": round(sim, 3), "wall_seconds_median": round(statistics.median(wall), 3),
            "real_time_factor_median": round(statistics.median(rtf), 3),
            "real_time_factor_runs": [round(r, 3) for r in rtf],
            # simulated seconds per second of this process's CPU time: the same figure with the
            # time other processes took the core removed (the machine is shared)
            "cpu_time_factor_median": round(statistics.median(rtf_cpu), 3)}


# ---- ceiling ------------------------------------------------------------------------------
def _record(program: Program) -> dict:
    """Run ``program`` through the station; record the plant's actuation at every step."""
    from pydrake.systems.framework import EventStatus

    world = World(load_scenario(), settle=0.0)
    plant, pctx = world.plant, world._plant_ctx
    insts = [plant.GetModelInstanceByName(f"{a}_{part}")
             for a in world.scenario.arms for part in ("arm", "hand")]
    ports = [_replayed_port(plant, i) for i in insts]
    times, inputs = [], []
    driver, driver_ctx = world.driver, world._driver_ctx

    def monitor(root_context):
        times.append(root_context.get_time())
        inputs.append([p.Eval(pctx).copy() for p in ports])
        if driver.memory(driver_ctx)["done"]:  # the same span as World.run
            return EventStatus.ReachedTermination(driver, "done")
        return EventStatus.DidNothing()

    t0 = world.context.get_time()
    # (World(settle=0) has just initialised: the plant's sampled outputs are those of x0.)
    start = plant.GetPositionsAndVelocities(pctx).copy()
    driver.start(driver_ctx, program)
    monitor(world.context)  # the inputs of the first step (Initialize ran before)
    world.simulator.set_monitor(monitor)
    world.simulator.AdvanceTo(t0 + program.total_duration() + 0.05)
    world.simulator.clear_monitor()
    t_end = world.context.get_time()
    return {"world": world, "instances": insts, "start": start, "t0": t0, "t_end": t_end,
            "times": np.array(times), "inputs": inputs,
            "x_end": plant.GetPositionsAndVelocities(pctx).copy()}


def _replayed_port(plant, inst):
    """What the Python systems feed the plant: an arm's joint torques; a hand's desired state
    (the hand's joint PD runs inside the plant)."""
    if plant.GetModelInstanceName(inst).endswith("_hand"):
        return plant.get_desired_state_input_port(inst)
    return plant.get_actuation_input_port(inst)


def _plant_only(scenario, book_params):
    """Plant + scene graph of the station's scene (same models, book, contact settings)."""
    from pydrake.multibody.parsing import (
        LoadModelDirectives,
        ModelDirectives,
        Parser,
        ProcessModelDirectives,
    )
    from pydrake.multibody.plant import AddMultibodyPlant
    from pydrake.systems.framework import DiagramBuilder

    import models
    from diagrams.station import _filter_wrist_self_collisions, _set_hand_pd_gains
    from models.book import book_sdf

    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(scenario.plant_config, builder)
    parser = Parser(plant)
    models.add_package(parser)
    directives = (scenario.directives
                  or LoadModelDirectives(str(models.scene_path())).directives)
    ProcessModelDirectives(ModelDirectives(directives=directives), plant, parser)
    if scenario.add_object:
        parser.AddModelsFromString(book_sdf(book_params), "sdf")
    _set_hand_pd_gains(plant, scenario)
    plant.Finalize()
    _filter_wrist_self_collisions(plant, scene_graph, scenario.arms)
    return builder, plant


def ceiling(program: Program, repeats: int) -> dict:
    """RTF of the recorded skill replayed on the plant alone (C++ sources, C++ step)."""
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.primitives import TrajectorySource
    from pydrake.trajectories import PiecewisePolynomial

    rec = _record(program)
    world = rec["world"]
    h = world.scenario.plant_config.time_step
    # Zero-order hold with breaks half a step early: the value on [t_k - h/2, t_k+1 - h/2) is
    # the input recorded at t_k, so evaluating at t_k never lands on a break.
    t = rec["times"]
    keep = np.concatenate([np.diff(t) > 0.5 * h, [True]])  # one sample per step time
    breaks = np.concatenate([t[keep] - 0.5 * h, [t[keep][-1] + 0.5 * h]])
    rtf, rtf_cpu, wall, err = [], [], [], []
    for _ in range(repeats):
        builder, plant = _plant_only(world.scenario, world.object_params)
        for j, inst in enumerate(rec["instances"]):
            u = np.array([rec["inputs"][k][j] for k in np.flatnonzero(keep)]).T
            u = np.hstack([u, u[:, -1:]])
            src = builder.AddSystem(TrajectorySource(
                PiecewisePolynomial.ZeroOrderHold(breaks, u)))
            builder.Connect(src.get_output_port(), _replayed_port(plant, inst))
        diagram = builder.Build()
        sim = Simulator(diagram)
        ctx = sim.get_mutable_context()
        pctx = plant.GetMyMutableContextFromRoot(ctx)
        plant.SetPositionsAndVelocities(pctx, rec["start"])
        ctx.SetTime(rec["t0"])
        sim.Initialize()
        t_wall, c = time.perf_counter(), time.process_time()
        sim.AdvanceTo(rec["t_end"])
        w, c = time.perf_counter() - t_wall, time.process_time() - c
        wall.append(w)
        rtf.append((rec["t_end"] - rec["t0"]) / w)
        rtf_cpu.append((rec["t_end"] - rec["t0"]) / c)
        err.append(float(np.max(np.abs(plant.GetPositionsAndVelocities(pctx) - rec["x_end"]))))
    return _summary(rec["t_end"] - rec["t0"], wall, rtf, rtf_cpu) | {
        "replay_state_error": max(err)}


def profile(program: Program, lines: int = 12) -> list[str]:
    world = World(load_scenario(), settle=0.0)
    prof = cProfile.Profile()
    prof.enable()
    world.run(program, "press")
    prof.disable()
    s = io.StringIO()
    pstats.Stats(prof, stream=s).sort_stats("tottime").print_stats(lines)
    # paths relative to the repository / site-packages (no machine paths in the results)
    text = s.getvalue().replace(str(_HERE.parent) + "/", "")
    text = re.sub(r"\S*/site-packages/", "", re.sub(r"\S*/lib/python3[.0-9]*/", "", text))
    return [line for line in text.splitlines() if line.strip()][-(lines + 1):]


def main(argv=None) -> dict:
    t0 = time.perf_counter()
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--label", default="after", help="key the results are kept under")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--only", choices=["free", "press"], help="one scene only")
    ap.add_argument("--no-ceiling", action="store_true")
    ap.add_argument("--no-profile", action="store_true")
    ap.add_argument("--out", default=str(OUT))
    a = ap.parse_args(argv)
    out = Path(a.out)
    results = json.loads(out.read_text()) if out.exists() else {}
    if "labels" not in results:  # an older flat file: start over
        results = {"labels": {}}
    res = results["labels"].setdefault(a.label, {})
    for name, make in PROGRAMS.items():
        if a.only and name != {"free": "free_motion", "press": "contact_press"}[a.only]:
            continue
        res[name] = measure(make(), a.repeats)
        print(name, json.dumps(res[name]), flush=True)
        if not a.no_ceiling:
            res[name]["ceiling"] = ceiling(make(), a.repeats)
            c = res[name]["ceiling"]["real_time_factor_median"]
            r = res[name]
            r["rtf_over_ceiling"] = round(r["real_time_factor_median"] / c, 3)
            r["cpu_rtf_over_ceiling"] = round(
                r["cpu_time_factor_median"] / r["ceiling"]["cpu_time_factor_median"], 3)
            print(name, "ceiling", json.dumps(res[name]["ceiling"]), flush=True)
    if not a.no_profile:
        res["profile_press_top_tottime"] = profile(press())
    labels = results["labels"]
    if "before" in labels and a.label != "before":
        for fig in ("real_time_factor_median", "cpu_time_factor_median"):
            results[f"speedup_{a.label}_over_before ({fig})"] = {
                k: round(labels[a.label][k][fig] / labels["before"][k][fig], 3)
                for k in PROGRAMS if k in labels[a.label] and k in labels["before"]}
    results["how"] = ("median over repeats of sim seconds / wall seconds of World.run in fresh "
                      "worlds (MeshCat off, one process); ceiling: the same run replayed on the "
                      "plant alone with C++ sources (benchmarks/station_rtf.py)")
    out.parent.mkdir(exist_ok=True)
    out.write_text(json.dumps(results, indent=2) + "\n")
    record_run(out, time.perf_counter() - t0, argv)
    print(json.dumps(results, indent=2))
    return results


if __name__ == "__main__":
    main()
