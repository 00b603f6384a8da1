"""``robotplay station``: a scripted bimanual motion on the station, with a summary."""

import argparse
import time

import numpy as np

from robotplay.cli import UserError, print_report
from skills.phases import ArmTarget, Guard, Phase, Program

STIFF = [60.0, 60.0, 60.0, 1500.0, 1500.0, 1500.0]


def demo_program(press_force: float = 10.0, hold: float = 1.5) -> Program:
    """Both arms reach over the book; the left hand presses down with ``press_force``, lets go."""
    soft_z = [60.0, 60.0, 60.0, 1500.0, 1500.0, 0.0]
    return Program([
        Phase("reach", 2.0, {
            "left": ArmTarget([0.0, 0.05, 0.0], stiffness=STIFF, hand="closed"),
            "right": ArmTarget([0.0, -0.20, 0.10], stiffness=STIFF, hand="closed"),
        }),
        # The closed fist's knuckles are ~0.11 m above the TCP (fingertip plane).
        Phase("descend", 2.0, {"left": ArmTarget([0.0, 0.05, -0.13], stiffness=STIFF)},
              guard=Guard("left", 2, above=2.0)),
        Phase("press", hold, {"left": ArmTarget(
            [0.0, 0.0, 0.0], frame="start", stiffness=soft_z,
            wrench=[0, 0, 0, 0, 0, -press_force])}, log=True),
        Phase("release", 1.5, {"left": ArmTarget([0.0, 0.05, 0.02], stiffness=STIFF),
                               "right": ArmTarget([0.0, -0.20, 0.12], stiffness=STIFF)}),
    ])


def run_station(duration: float, scenario, record: str | None = None,
                press_force: float = 10.0) -> dict:
    """Run the scripted motion for ``duration`` s (repeating the hold); return the summary."""
    from skills.world import World

    meshcat = None
    if record:
        from pydrake.geometry import Meshcat

        meshcat = Meshcat()
    world = World(scenario, meshcat=meshcat, settle=0.0)
    if meshcat is not None:
        from diagrams.recording import start_recording

        start_recording(world.station, meshcat)
    prog = demo_program(press_force)
    base = prog.total_duration() - prog.phases[2].duration
    prog = demo_program(press_force, hold=max(0.2, duration - base))
    wall = time.perf_counter()
    peak = {a: 0.0 for a in scenario.arms}
    world.logger.clear(world.context)
    res = world.run(prog, "station_demo")
    full = world.logger.log(world.context)
    for a, d in full.items():
        if len(d["F"]):
            peak[a] = float(np.linalg.norm(d["F"], axis=1).max())
    wall = time.perf_counter() - wall
    plant = world.plant
    out = {
        "num_positions": plant.num_positions(),
        "num_velocities": plant.num_velocities(),
        "sim_seconds": round(res.sim_seconds, 4),
        "wall_seconds": round(wall, 3),
        "real_time_factor": round(res.sim_seconds / wall, 3),
        "peak_wrist_force_N": {a: round(v, 3) for a, v in peak.items()},
        "press_force_commanded_N": press_force,
        "press_force_measured_N": round(
            float(-np.median(_world_fz(res.log["left"]))) if res.log.get("left") else 0.0, 3),
        "healthy": res.healthy,
        "reason": res.reason,
        "events": [[n, round(t, 3)] for n, t in res.events],
    }
    if meshcat is not None:
        from diagrams.recording import save_recording

        out["recording"] = str(save_recording(world.station, meshcat, record))
    return out


def _world_fz(log: dict) -> np.ndarray:
    """Vertical force on the hand in the world (N): sensor z is the hand's approach axis.

    The press holds the hand pointing down, so world z = −sensor z (reaction of the book).
    """
    return log["F"][:, 2]


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("station", help="run a scripted bimanual press on the station")
    p.add_argument("--duration", type=float, default=8.0, help="simulated seconds (>= 6)")
    p.add_argument("--record", metavar="FILE.html", help="write a MeshCat recording")
    p.add_argument("--scenario", metavar="FILE", help="scenario YAML (named scenarios)")
    p.add_argument("--scenario-name", default="default")
    p.add_argument("--press-force", type=float, default=10.0, help="N, in [0, 40]")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    return p


def run(args) -> int:
    from diagrams.scenario import load_scenario

    if args.duration < 6.0 or args.duration > 600:
        raise UserError(f"--duration {args.duration} out of range [6, 600] s")
    if not 0.0 <= args.press_force <= 40.0:
        raise UserError(f"--press-force {args.press_force} out of range [0, 40] N")
    try:
        scenario = load_scenario(args.scenario, args.scenario_name)
    except (FileNotFoundError, ValueError) as e:
        raise UserError(str(e)) from None
    if not scenario.add_object or set(scenario.arms) != {"left", "right"}:
        raise UserError("the station demo needs both arms and the book in the scenario")
    out = run_station(args.duration, scenario, args.record, args.press_force)
    print_report(out, args.json)
    return 0 if out["healthy"] else 1
