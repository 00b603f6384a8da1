"""Skill hierarchies: a learned complex skill as a preparatory clip of another (paper §III-D).

A :class:`SubSkill` is a finished play session of a grasp-producing task (its task, ECM and
classifiers). :func:`join_subskills` links every learned one into a placement's ECM as a
preparatory clip from every state clip with h_init (``ECM.add_complex_skill``; the grasp
gate then offers only these clips while the object is not held). Choosing such a clip runs
the sub-skill's own execution pathway on the same robot (:func:`run_subskill`: its sensing
action, its classifier, its preparatory skill, its complex skill; nothing is learned), which
:class:`HierarchyFactory` makes look like one skill to the roll-out: its run carries the
parts it ran. No Drake here.
"""

from __future__ import annotations

import dataclasses as dc
import time

import numpy as np

from learning.classifiers import TrainedSensing
from learning.ecm import ECM
from tasks.vocabulary import SkillRun, measured_reward


@dc.dataclass
class SubSkill:
    """A learned complex skill of ``task`` (ECM as a dict, classifiers per sensing action)."""

    task: object  # tasks.Task
    ecm: dict
    trained: dict[str, TrainedSensing]

    @property
    def name(self) -> str:
        return self.task.complex_skill

    @property
    def learned(self) -> bool:
        return ECM.from_dict(self.ecm).learned


def join_subskills(ecm: ECM, subskills: dict[str, SubSkill]) -> list[str]:
    """Add every learned sub-skill to ``ecm`` as a complex preparatory clip; returns the
    names joined (a sub-skill below its confidence threshold does not join)."""
    joined = []
    for name, sub in subskills.items():
        other = ECM.from_dict(sub.ecm)
        if other.learned and name not in ecm.preparatory_skills:
            ecm.add_complex_skill(other)
            joined.append(name)
    return joined


def run_subskill(sub: SubSkill, robot, rng: np.random.Generator) -> SkillRun:
    """The sub-skill's execution pathway on ``robot`` where the object is now: PS picks its
    sensing action, the robot runs it, its classifier labels the log, PS picks its
    preparatory skill, that and its complex skill run; returns the complex skill's run
    (named after the sub-skill, with every part's summary and the choices made as events,
    among them whether its own measured reward says it grasped)."""
    wall = time.perf_counter()
    ecm = ECM.from_dict(sub.ecm)
    ecm.rng = rng
    parts, sim, events = [], 0.0, []

    def run(name: str) -> SkillRun:
        nonlocal sim
        r = robot.run_skill(name)
        parts.append(r.summary())
        sim += r.sim_seconds
        return r

    def stop(why: str) -> SkillRun:
        return SkillRun(sub.name, {}, False, why, sim, time.perf_counter() - wall, events,
                        parts=parts)

    sensing = ecm.choose_sensing()
    r = run(sensing)
    if not r.healthy:
        return stop(f"{sub.name}: {sensing}: {r.reason or 'unhealthy run'}")
    try:
        label = sub.trained[sensing].predict_log(r.sensed_log)
    except ValueError as e:
        return stop(f"{sub.name}: {sensing}: cannot classify its log ({e})")
    prep = ecm.choose_preparatory(sensing, label)
    events += [("sensing", sensing), ("predicted_state", label), ("preparatory", prep)]
    if prep is not None:
        r = run(prep)
        if not r.healthy:
            return stop(f"{sub.name}: {prep}: {r.reason or 'unhealthy run'}")
    g = run(sub.task.complex_skill)
    rew = measured_reward(sub.task, g)
    events.append(("grasped", rew.success))
    return SkillRun(sub.name, g.log, g.healthy, g.reason, sim, time.perf_counter() - wall,
                    events, g.object_pose, g.object_log, g.views_after, parts)


class HierarchyRobot:
    """A robot whose learned sub-skills run as single skills (see the module docstring);
    everything else is the ``base`` robot's."""

    def __init__(self, base, subskills: dict[str, SubSkill], rng: np.random.Generator):
        self.base, self.subskills, self.rng = base, subskills, rng

    def run_skill(self, name: str) -> SkillRun:
        if name in self.subskills:
            return run_subskill(self.subskills[name], self.base, self.rng)
        return self.base.run_skill(name)

    def __getattr__(self, name):  # place, reward, true_state, save_recording, close, ...
        return getattr(self.base, name)


@dc.dataclass
class HierarchyFactory:
    """Wraps a robot factory so that its robots run the learned ``subskills`` (picklable)."""

    base: object
    subskills: dict[str, SubSkill]

    def available_skills(self) -> set[str]:
        return set(self.base.available_skills()) | set(self.subskills)

    def probe_arms(self, action: str) -> tuple[str, ...]:
        return self.base.probe_arms(action)

    def __call__(self, seed: np.random.SeedSequence, record: bool = False) -> HierarchyRobot:
        sub_seed = np.random.SeedSequence(seed.entropy, spawn_key=(*seed.spawn_key, 7))
        return HierarchyRobot(self.base(seed, record), self.subskills,
                              np.random.default_rng(sub_seed))
