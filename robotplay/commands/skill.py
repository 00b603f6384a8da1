"""``robotplay skill``: run one skill on a book in a given state and report what happened."""

import argparse
import dataclasses as dc

import numpy as np

from robotplay.cli import UserError, print_report


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser("skill", help="run one skill on a (seeded random) book")
    p.add_argument("--name", required=True, help="skill name (see skills/library/)")
    p.add_argument("--state", default="binding", help="binding | open | top | bottom")
    p.add_argument("--seed", type=int, default=0, help="seed of the random book and pose")
    p.add_argument("--nominal-book", action="store_true", help="the default book, no noise")
    p.add_argument("--record", metavar="FILE.html")
    p.add_argument("--then-grasp", action="store_true",
                   help="after a preparatory skill, run book_grasp and report its reward")
    p.add_argument("--json", action="store_true")
    return p


def run_skill(name: str, state: str, seed: int, nominal: bool = False,
              record: str | None = None, then_grasp: bool = False) -> dict:
    from diagrams.scenario import load_scenario
    from models.book import BookParams
    from skills.library import get_skill
    from skills.reward import grasp_reward, is_holding
    from skills.sampling import draw_book, state_of_yaw, state_yaw
    from skills.world import World

    skill = get_skill(name)
    yaw = state_yaw(state)
    scenario = load_scenario()
    p = scenario.book_placement
    if nominal:
        params, dx, dy, dyaw = BookParams(), 0.0, 0.0, 0.0
    else:
        d = draw_book(np.random.default_rng(seed))
        params, dx, dy, dyaw = d.params, d.dx, d.dy, d.dyaw_deg
    scenario.book_placement = dc.replace(p, x=p.x + dx, y=p.y + dy, yaw_deg=yaw + dyaw)
    meshcat = None
    if record:
        from pydrake.geometry import Meshcat

        meshcat = Meshcat()
    world = World(scenario, params, meshcat=meshcat)
    if meshcat is not None:
        from diagrams.recording import start_recording

        start_recording(world.station)
    yaw0 = world.book_yaw_deg()
    res = skill.run(world)
    yaw1 = world.book_yaw_deg()
    out = {"skill": name, "kind": skill.kind, "state": state, "seed": seed,
           "healthy": res.healthy, "reason": res.reason,
           "sim_seconds": round(res.duration, 3), "wall_seconds": round(res.wall_seconds, 3),
           "real_time_factor": round(res.duration / max(res.wall_seconds, 1e-9), 3),
           "book_yaw_before_deg": round(yaw0, 2), "book_yaw_after_deg": round(yaw1, 2),
           "book_state_after": state_of_yaw(yaw1),
           "log_samples": {a: len(d["t"]) for a, d in res.log.items()}}
    if skill.kind == "complex":
        rep = grasp_reward(res.log, scenario.reward)
        out["reward_success"] = rep.success
        out["reward"] = dc.asdict(rep)
    elif skill.kind == "preparatory" and then_grasp:
        # Does this preparation let the complex skill succeed? (force-measured)
        after = get_skill("book_grasp").run(world)
        rep = grasp_reward(after.log, scenario.reward)
        out["then_book_grasp"] = {"healthy": after.healthy, "reward_success": rep.success,
                                  "reward": dc.asdict(rep)}
    if name == "weigh":
        out["holding"] = is_holding(res.log, scenario.reward)
    if meshcat is not None:
        from diagrams.recording import save_recording

        out["recording"] = str(save_recording(world.station, meshcat, record))
    return out


def run(args) -> int:
    try:
        out = run_skill(args.name, args.state, args.seed, args.nominal_book, args.record,
                        args.then_grasp)
    except (KeyError, ValueError) as e:
        raise UserError(str(e).strip('"')) from None
    print_report(out, args.json)
    return 0 if out["healthy"] else 1
