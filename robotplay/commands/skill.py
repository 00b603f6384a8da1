"""``robotplay skill``: run one skill on an object of a task in a given state and report
what happened (the experimenter's measurements and, for a complex skill, its reward)."""

import argparse

import numpy as np

from robotplay.cli import UserError, print_report


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("skill", help="run one skill on a (seeded random) object of a task")
    p.add_argument("--name", required=True, help="skill name (see skills/library/)")
    p.add_argument("--task", default="book_grasp", help="task whose object and states to use")
    p.add_argument("--state", default=None, help="a state of the task (default: its first)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random object and pose")
    p.add_argument("--nominal", "--nominal-book", dest="nominal_book", action="store_true",
                   help="the task's default object, no placement noise")
    p.add_argument("--record", metavar="FILE.html")
    p.add_argument("--then-complex", action="store_true",
                   help="after a preparatory skill, run the task's complex skill and report "
                        "its reward")
    p.add_argument("--json", action="store_true")
    return p


def run_skill(name: str, task, state: str | None, seed: int, nominal: bool = False,
              record: str | None = None, then_complex: bool = False) -> dict:
    from diagrams.scenario import load_scenario
    from skills.library import get_skill
    from skills.sampling import draw_object, nominal_draw, placed_scenario
    from skills.setup import observed_state, prepare_state
    from skills.world import World
    from tasks.vocabulary import is_holding, measured_reward

    skill = get_skill(name)
    state = task.state(state or task.state_names[0]).name
    draw = nominal_draw(task) if nominal else draw_object(np.random.default_rng(seed), task)
    scenario = placed_scenario(load_scenario(), task, draw, state)
    meshcat = None
    if record:
        from pydrake.geometry import Meshcat

        meshcat = Meshcat()
    world = World(scenario, draw.params, meshcat=meshcat)
    p = scenario.object_placement
    prepare_state(world, task, state, p.x, p.y, p.yaw_deg)
    if meshcat is not None:
        from diagrams.recording import start_recording

        start_recording(world.station, meshcat)
    yaw0, state0 = world.object_yaw_deg(), observed_state(world, task)
    res = skill.run(world)
    yaw1 = world.object_yaw_deg()
    out = {"skill": name, "kind": skill.kind, "task": task.name, "state": state, "seed": seed,
           "healthy": res.healthy, "reason": res.reason,
           "sim_seconds": round(res.sim_seconds, 3),
           "wall_seconds": round(res.wall_seconds, 3),
           "real_time_factor": round(res.sim_seconds / max(res.wall_seconds, 1e-9), 3),
           "object_yaw_before_deg": round(yaw0, 2), "object_yaw_after_deg": round(yaw1, 2),
           "object_state_before": state0,
           "object_state_after": observed_state(world, task),
           "log_samples": {a: len(d["t"]) for a, d in res.log.items()}}
    if skill.kind == "complex":
        rew = measured_reward(task, res)
        out["reward_success"] = rew.success
        out["reward"] = {"reason": rew.reason, **rew.details}
    elif skill.kind == "preparatory" and then_complex:
        after = get_skill(task.complex_skill).run(world)
        rew = measured_reward(task, after)
        out["then_complex"] = {"skill": task.complex_skill, "healthy": after.healthy,
                               "reward_success": rew.success,
                               "reward": {"reason": rew.reason, **rew.details}}
    if name == "weigh":
        out["holding"] = is_holding(res.log, task.reward.held)
    if meshcat is not None:
        from diagrams.recording import save_recording

        save_recording(world.station, meshcat, record)
        out["recording"] = str(record)
    return out


def run(args) -> int:
    from robotplay.session import load_task_arg

    task = load_task_arg(args.task)
    try:
        out = run_skill(args.name, task, args.state, args.seed, args.nominal_book, args.record,
                        args.then_complex)
    except (KeyError, ValueError) as e:
        raise UserError(str(e).strip('"')) from None
    print_report(out, args.json)
    return 0 if out["healthy"] else 1
