"""Collect the haptic database on the simulated robot (one randomised book per call).

Protocol (paper, §IV-A): a book is put down once with its binding towards the robot; the
robot runs every sensing action, then rotates the book by 90° itself (``rotate_90``) and
senses again, until it has sensed all four states. The labels are the number of rotations
the robot made, named by :data:`skills.sampling.ROTATION_ORDER` — not a reading of the
book. In ``supervisor`` mode a supervisor puts the book in each state instead.
The true yaw before and after every skill is recorded for the experimenter's statistics
(:mod:`estimation.records`), never for the learner.
"""

import dataclasses as dc

import numpy as np

from diagrams.scenario import Scenario
from estimation.records import HapticSample, PrepRecord
from skills.haptics import object_frame_log
from skills.library import get_skill
from skills.sampling import ROTATION_ORDER, draw_book, state_yaw

SENSING = ("slide", "poke", "press")


def collect_book(scenario: Scenario, book_index: int, seed_seq: np.random.SeedSequence,
                 mode: str = "robot", sensing=SENSING, states=ROTATION_ORDER):
    """Sense every state of one random book; returns (samples, preparations)."""
    from skills.world import World

    if mode not in ("robot", "supervisor"):
        raise ValueError(f"unknown database mode '{mode}' (robot or supervisor)")
    rng = np.random.default_rng(seed_seq)
    draw = draw_book(rng)
    s = dc.replace(scenario)
    p = scenario.book_placement
    s.book_placement = dc.replace(p, x=p.x + draw.dx, y=p.y + draw.dy,
                                  yaw_deg=state_yaw(states[0]) + draw.dyaw_deg)
    world = World(s, draw.params)
    samples, preps = [], []
    for k, label in enumerate(states):
        if k > 0:
            if mode == "robot":
                before = world.book_yaw_deg()
                res = get_skill("rotate_90").run(world)
                preps.append(PrepRecord(book_index, k, "rotate_90", states[k - 1], before,
                                        world.book_yaw_deg(), res.healthy, res.reason))
            else:
                world.set_book_pose(s.book_placement.x, s.book_placement.y,
                                    state_yaw(label) + rng.uniform(-5.0, 5.0))
        for action in sensing:
            before = world.book_yaw_deg()
            res = get_skill(action).run(world)
            samples.append(HapticSample(
                book_index, k, action, label, mode if k else "supervisor",
                object_frame_log(res.log, res.object_pose), res.healthy, res.reason, before,
                world.book_yaw_deg(), res.duration, res.wall_seconds))
    return samples, preps
