"""A physics-free, deterministic stand-in for the simulated robot (``--robot fake``).

It plays any task from the task's ``fake`` section (:class:`tasks.task.FakeModel`): a
hidden discrete state that preparatory skills change by the task's transition table;
synthetic haptic logs whose shape is set by the state's group under each sensing action
(states of one group give the same profile, so the action confuses them) plus noise and a
per-object gain; and a complex skill that succeeds in the task's success states (failing
with the task's small probability) and logs a fake wrist load and lift (or, placing, an
empty wrist and camera views of the item in the box or on its lid). The reward is the
real rule, :func:`tasks.vocabulary.measured_reward` with the task's thresholds. Everything is
seeded by the factory's seed.

``FakeRobotFactory(task, diverge_rollouts=(3,))`` makes the complex skill of roll-out 3
report a diverged simulation; ``delay`` sleeps per skill (for crash tests); ``without``
removes skills (an incomplete skill library); ``crash_rollout`` with ``crash_once`` (a marker
file's path) kills, once, the process that builds that roll-out's robot (a worker's death).
"""

from __future__ import annotations

import dataclasses as dc
import os
import signal
import time
from pathlib import Path

import numpy as np

from learning.config import is_rollout_seed
from tasks.vocabulary import Reward, SkillRun, library_skill_names, measured_reward, wrap_deg

N = 40  # samples per fake log
WEIGH = "weigh"


def fake_views(task, ok: bool) -> dict:
    """Camera views after a placement: the box task's bar inside the box or on its lid; a
    book inside the bin or beside it; a book standing at the wall or lying flat."""
    measure, fs = task.reward.measure, task.reward.furniture
    if measure == "in_bin":
        return {"object": [fs.x, fs.y + (0.0 if ok else 0.5), fs.z + 0.02, 0.0],
                "object_size": [0.17, 0.24, 0.03], "object_up": 1.0}
    if measure == "stands_at_wall":
        return {"object": [fs.x - 0.03, fs.y, 0.83, 0.0], "object_size": [0.17, 0.24, 0.03],
                "object_up": 0.05 if ok else 1.0}
    return {"object": [0.58, 0.0, 0.75, 0.0], "object_size": [0.125, 0.18, 0.045],
            "object_up": 1.0, "item": [0.58, 0.0, 0.775 if ok else 0.82, 0.0]}


@dc.dataclass(frozen=True)
class FakeRobotFactory:
    task: object  # tasks.Task
    delay: float = 0.0
    diverge_rollouts: tuple[int, ...] = ()
    diverge_skill: str = ""  # default: the task's complex skill
    noise: float = 0.15
    without: tuple[str, ...] = ()  # skills this robot lacks (an incomplete library)
    subtasks: tuple = ()  # the grasp tasks of a placement (their skills and fake models)
    crash_rollout: int = -1  # roll-out whose worker is killed (SIGKILL), once ...
    crash_once: str = ""  # ... as recorded by this marker file

    def available_skills(self) -> set[str]:
        """The task's skills that the skill library has (as the simulated robot's: a name
        the library lacks is refused, not faked), less ``without``."""
        names = {*self.task.skills(), WEIGH, *(s for t in self.subtasks for s in t.skills())}
        return (names & library_skill_names()) - set(self.without)

    def owner(self, skill: str):
        """The task whose fake model a skill follows: this task's, else a grasp task's."""
        for t in (self.task, *self.subtasks):
            if skill in t.skills():
                return t
        return self.task

    def probe_arms(self, action: str) -> tuple[str, ...]:
        return (self.task.reward.held.arm,)

    def __call__(self, seed: np.random.SeedSequence, record: bool = False) -> FakeRobot:
        rollout = is_rollout_seed(seed)
        if rollout is not None and rollout == self.crash_rollout and self.crash_once:
            marker = Path(self.crash_once)
            if not marker.exists():
                marker.write_text(f"{os.getpid()}\n")
                os.kill(os.getpid(), signal.SIGKILL)
        return FakeRobot(self, np.random.default_rng(seed), record,
                         diverge=rollout is not None and rollout in self.diverge_rollouts)


class FakeRobot:
    def __init__(self, factory: FakeRobotFactory, rng: np.random.Generator, record: bool,
                 diverge: bool = False):
        self.f, self.task = factory, factory.task
        self.rng = rng
        self.gain = float(rng.uniform(0.8, 1.2))  # this object's "stiffness"
        self.state = self.task.state_names[0]
        self.yaw = 0.0
        self.record = record
        self.diverge = diverge
        self.steps: list[str] = []
        self.held: str | None = None  # the grip when a grasp left the object in the hand

    # experimenter / supervisor
    def place(self, state: str, rng: np.random.Generator) -> None:
        noise = self.task.world.placement.yaw_noise_deg
        self.state = self.task.state(state).name
        self.held = None  # on the table
        self.yaw = self.task.state(state).yaw_deg + float(rng.uniform(-noise, noise))
        self.steps.append(f"place {state}")

    def true_yaw(self) -> float:
        return wrap_deg(self.yaw)

    def true_state(self) -> str:
        return self.state

    # skills
    def _log(self, fz: np.ndarray, fx: np.ndarray, lift: np.ndarray) -> dict:
        t = np.linspace(0.0, 2.0, N)
        out = {}
        for arm in ("left", "right"):
            F = np.column_stack([fx, np.zeros(N), fz]) + self.rng.normal(0, 0.02, (N, 3))
            T = self.rng.normal(0, 0.01, (N, 3))
            P = np.column_stack([np.linspace(-0.1, 0.1, N), np.zeros(N), 0.05 + lift])
            out[arm] = {"t": t.copy(), "F": F, "T": T, "P": P}
        return out

    def _profile(self, action: str) -> np.ndarray:
        """The state's group under ``action`` as a point on a circle of profile shapes."""
        groups = self.task.fake.sensing.get(action)
        names = self.task.state_names
        s = np.linspace(0.0, 1.0, N)
        if groups is None or len(set(groups)) < 2:
            a, b = 1.0, 0.0
        else:
            g = groups[names.index(self.state)] if self.state in names \
                else int(self.rng.integers(max(groups) + 1))  # a state no action knows
            angle = 2 * np.pi * sorted(set(groups)).index(g) / len(set(groups))
            a, b = 2.0 * np.cos(angle), 2.0 * np.sin(angle)
        shape = a * np.sin(np.pi * s) + b * np.sin(2 * np.pi * s)
        return self.gain * shape + self.rng.normal(0, self.f.noise, N)

    def run_skill(self, name: str) -> SkillRun:
        if name not in self.f.available_skills():
            raise KeyError(f"unknown skill '{name}' "
                           f"(known: {', '.join(sorted(self.f.available_skills()))})")
        if self.f.delay:
            time.sleep(self.f.delay)
        self.steps.append(name)
        task = self.task
        if self.diverge and name == (self.f.diverge_skill or task.complex_skill):
            return SkillRun(name, {}, False, "simulation diverged: velocity above 50", 0.4)
        zero = np.zeros(N)
        s = np.linspace(0.0, 1.0, N)
        owner = self.f.owner(name)
        if name in owner.sensing:
            log = self._log(self._profile(name), zero, zero)
        elif name == owner.complex_skill:
            return self._complex(owner, name, s, zero)
        elif name == WEIGH:
            log = self._log(np.full(N, 5.0 if self.held else 0.0), zero, zero)
        else:  # a preparatory skill
            before = self.state
            self.state = owner.fake.transitions.get(name, {}).get(self.state, self.state)
            if self.state in task.state_names and self.state != before:
                self.yaw = task.state(self.state).yaw_deg + float(self.rng.uniform(-2, 2))
            log = self._log(zero, np.sin(np.pi * s), zero)
        return SkillRun(name, log, True, "", 2.0, 0.0, object_log=log)

    def _complex(self, owner, name: str, s: np.ndarray, zero: np.ndarray) -> SkillRun:
        """A complex skill: a grasp holds the object with the state's grip; a skill that
        requires a grasp succeeds with the object held in one of its grips, and lets go."""
        fake = owner.fake
        lucky = self.rng.random() >= fake.failure
        if owner.requires_grasp:
            ok = lucky and self.held is not None and (
                not fake.success_grips or self.held in fake.success_grips)
            self.held = None
        else:
            ok = lucky and self.state in fake.success_states
            if ok and owner.produces_grasp:
                self.held = fake.grips.get(self.state, "held")
        measure = owner.reward.measure
        if measure in ("placed_in_box", "in_bin", "stands_at_wall"):  # let go; the cameras
            return SkillRun(name, self._log(zero, zero, zero), True, "", 2.0, 0.0,
                            views_after=fake_views(owner, ok))
        lift = np.clip((s - 0.3) * 0.25, 0.0, 0.1)
        force = np.where(s > 0.3, 5.0 if ok else 0.2, 0.0)
        log = self._log(force, zero, lift)
        return SkillRun(name, log, True, "", 2.0, 0.0, object_log=log)

    def reward(self, run: SkillRun) -> Reward:
        return measured_reward(self.task, run)

    def save_recording(self, path: str) -> str:
        p = Path(path)
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text("<html><body><h1>fake robot</h1><pre>" + "\n".join(self.steps)
                     + "</pre></body></html>\n")
        return str(p)

    def close(self) -> None:
        pass
