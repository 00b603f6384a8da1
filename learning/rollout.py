"""Phase 4 of playing: one roll-out (or one execution of the learned skill).

The experimenter prepares a state physically (a fresh randomised object put down in a
random state); PS picks a sensing action, the robot runs it, the classifier labels its
object-frame log, PS picks a preparatory skill, it runs, the complex skill runs, its reward
is measured (``robot.reward``) and the ECM is updated. The learner never reads the hidden
state: ``prepared_state`` / ``measured_state`` / ``state_after_prep`` are the
experimenter's, stored for evaluation only.

A roll-out whose *simulation* fails (the world cannot be built, a skill's run is unhealthy,
its log cannot be classified) is returned as a failure with its reason and does not update
the ECM: nothing was perceived or learned. Any other exception is a programming error and
propagates.
"""

from __future__ import annotations

import dataclasses as dc
import time
from collections.abc import Callable

import numpy as np

from learning.classifiers import TrainedSensing
from learning.config import PlayConfig, rollout_seeds
from learning.ecm import ECM, Walk
from learning.robot import RobotFactory
from tasks.vocabulary import SkillRun, is_holding

WEIGH = "weigh"  # the sensing action of the grasp gate


@dc.dataclass
class RolloutRecord:
    """One roll-out; the states are the experimenter's (never shown to the learner)."""

    index: int
    prepared_state: str
    measured_state: str
    sensing: str | None = None
    predicted_state: str | None = None
    preparatory: str | None = None
    success: bool = False
    reward_reason: str = ""
    failure_reason: str = ""
    healthy: bool = True
    updated: bool = False
    state_after_prep: str | None = None
    reward_details: dict = dc.field(default_factory=dict)
    steps: list[dict] = dc.field(default_factory=list)
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0
    exploration: list[str] = dc.field(default_factory=list)  # an active agent's bored path
    composite: str | None = None  # a composite clip the active agent made in this roll-out
    holding: bool | None = None  # the grasp gate's weighing (tasks that require a grasp)
    # The experimenter's state when the final sensing ran: measured_state, except after an
    # active agent's exploration path (which moved the object on); None in older records.
    sensed_state: str | None = None
    logs: dict = dc.field(default_factory=dict, repr=False)  # "sensing"/"complex" -> log

    def meta(self) -> dict:
        d = dc.asdict(self)
        d.pop("logs")
        return d


class SimulationFailure(Exception):
    """A skill's simulation failed (or its log is unreadable): a failed roll-out."""

    def __init__(self, run: SkillRun | None, reason: str):
        super().__init__(reason)
        self.run, self.reason = run, reason


def draw_state(task, rng: np.random.Generator) -> str:
    """The experimenter's uniform draw of the state to prepare."""
    return task.state_names[int(rng.integers(len(task.states)))]


def rollout(index: int, ecm: ECM, trained: dict[str, TrainedSensing],
            factory: RobotFactory, task, config: PlayConfig, *, update: bool = True,
            greedy: bool = False, state: str | None = None, record: str | None = None,
            on_step: Callable[[str, dict], None] | None = None,
            seeds: tuple[np.random.SeedSequence, np.random.SeedSequence] | None = None,
            agent=None) -> RolloutRecord:
    """One roll-out (with ``update=False``: one execution of the learned skill).

    ``state``: the experimenter prepares this state instead of a random one. ``greedy``:
    the most probable hops instead of PS's random walk. ``record``: save a recording to
    this file. ``seeds``: (world, preparation) seeds instead of the roll-out's own.
    ``agent``: a :class:`learning.active.ActiveAgent` around ``ecm`` (active learning; see
    :func:`_active_walk`).
    """
    wall = time.perf_counter()
    world_seed, prep_seed = seeds or rollout_seeds(config.seed, index)
    rng = np.random.default_rng(prep_seed)
    drawn = draw_state(task, rng)
    target = state or drawn
    say = on_step or (lambda kind, info: None)
    rec = RolloutRecord(index, target, "")
    try:
        robot = factory(world_seed, record=bool(record))
    except RuntimeError as e:  # the world could not be built: a stored failure
        rec.healthy, rec.measured_state = False, "unknown"
        rec.failure_reason = f"error: cannot build the world: {e}"[:500]
        rec.wall_seconds = time.perf_counter() - wall
        return rec
    try:
        robot.place(target, rng)
        rec.measured_state = robot.true_state()

        def run(name: str) -> SkillRun:
            r = robot.run_skill(name)
            rec.steps.append(r.summary())
            rec.sim_seconds += r.sim_seconds
            if not r.healthy:
                raise SimulationFailure(r, f"{name}: {r.reason or 'unhealthy run'}")
            return r

        def perceive(sensing: str, final: bool = True) -> str:
            if final:
                rec.sensing, rec.sensed_state = sensing, robot.true_state()
            say("sensing", {"sensing": sensing})
            r = run(sensing)
            if final:
                rec.logs["sensing"] = r.sensed_log
            try:
                label = trained[sensing].predict_log(r.sensed_log)
            except ValueError as e:  # e.g. a log too short to resample
                raise SimulationFailure(r, f"{sensing}: cannot classify its log ({e})") \
                    from None
            if final:
                rec.predicted_state = label
            say("perceived", {"sensing": sensing, "predicted_state": label})
            return label

        try:
            holding = None
            if ecm.requires_grasp:  # the grasp gate: weigh first
                w = run(WEIGH)
                holding = is_holding(w.log, task.reward.held)
                rec.holding = holding
            if agent is not None and not greedy:
                walk = _active_walk(agent, perceive, run, rec)
            elif greedy:
                probs = ecm.probabilities()
                sensing = max(probs, key=probs.__getitem__)
                label = perceive(sensing)
                walk = Walk(sensing, label,
                            ecm.best_preparatory(sensing, label, holding=holding))
            else:
                walk = ecm.walk(perceive, holding=holding)
            rec.preparatory = walk.preparatory
            say("preparatory", {"preparatory": walk.preparatory})
            parts = agent.expand(walk.preparatory) if agent is not None and \
                walk.preparatory is not None else (walk.preparatory,)
            for part in parts:  # a composite clip runs its parts in order
                if part is not None:
                    run(part)
            rec.state_after_prep = robot.true_state()
            if agent is not None and update and walk.preparatory not in (None, agent.nothing):
                # the environment model learns what the preparation did: sense again
                agent.observe(walk.sensing, walk.state, walk.preparatory,
                              perceive(walk.sensing, final=False))
            g = run(task.complex_skill)
            rec.logs["complex"] = g.log
            rew = robot.reward(g)
            rec.success, rec.reward_reason = bool(rew.success), rew.reason
            rec.reward_details = dict(rew.details)
            rec.failure_reason = "" if rec.success else f"reward: {rew.reason}"
            say("reward", {"success": rec.success, "reason": rew.reason})
            if update:
                ecm.update(walk, rec.success)
                rec.updated = True
        except SimulationFailure as f:
            rec.healthy, rec.success = False, False
            rec.failure_reason = f.reason[:500]
            if rec.state_after_prep is None and rec.preparatory is not None:
                rec.state_after_prep = robot.true_state()
            say("failed", {"reason": rec.failure_reason})
        if record:
            robot.save_recording(record)
    finally:
        robot.close()
    rec.wall_seconds = time.perf_counter() - wall
    return rec


def _active_walk(agent, perceive, run, rec: RolloutRecord) -> Walk:
    """The active agent's walk (Hangl et al. 2017): sense; when bored at the perceived state
    (probability b (1 - H / log2 N)), run the planned exploration path of preparatory skills
    to the most uncertain reachable state, sensing again after each step (the environment
    model learns every transition), then sense anew; maybe compose a new clip; then choose
    the preparatory clip as PS does."""
    ecm = agent.ecm
    sensing = ecm.choose_sensing()
    state = perceive(sensing)
    if agent.bored(sensing, state):
        for skill in agent.plan(sensing, state).skills:
            for part in agent.expand(skill):
                run(part)
            rec.exploration.append(skill)
            new = perceive(sensing)
            agent.observe(sensing, state, skill, new)
            state = new
        if rec.exploration:
            sensing = ecm.choose_sensing()
            state = perceive(sensing)
    rec.composite = agent.compose(sensing, state)
    return Walk(sensing, state, ecm.choose_preparatory(sensing, state))


def replay(record: RolloutRecord, factory: RobotFactory, task, config: PlayConfig,
           path: str) -> dict:
    """Run a stored roll-out again (same world seed, same skills) with a recording.

    Returns whether the replay reproduced the stored outcome (a deterministic simulation
    does)."""
    world_seed, prep_seed = rollout_seeds(config.seed, record.index)
    rng = np.random.default_rng(prep_seed)
    draw_state(task, rng)  # the draw of the state, as in rollout()
    robot = factory(world_seed, record=True)
    success, healthy = False, True
    try:
        robot.place(record.prepared_state, rng)
        base = getattr(robot, "base", robot)  # raw skills: a learned sub-skill's parts
        names = [p["skill"] for step in record.steps for p in (step.get("parts") or [step])]
        for name in names:  # every skill, in order
            r = base.run_skill(name)
            if not r.healthy:
                healthy = False
                break
            if name == task.complex_skill:
                success = bool(robot.reward(r).success)
        robot.save_recording(path)
    finally:
        robot.close()
    return {"rollout": record.index, "path": str(path),
            "reproduced": healthy == record.healthy and success == record.success}


def trial(factory: RobotFactory, task, state: str, seed: np.random.SeedSequence,
          skills: tuple[str, ...] = ()) -> dict:
    """The complex skill alone from ``state`` on a fresh randomised object (the sense
    study's check that the skill succeeds where it was taught and fails elsewhere); with
    ``skills`` (e.g. ``("flip",)``), those run first and the state each leaves is measured.
    """
    world_seed, prep_seed = (np.random.SeedSequence(seed.entropy, spawn_key=(*seed.spawn_key, k))
                             for k in (0, 1))
    robot = factory(world_seed)
    after, run, rew = [], None, None
    try:
        robot.place(state, np.random.default_rng(prep_seed))
        measured = robot.true_state()
        for name in skills:
            run = robot.run_skill(name)
            after.append(robot.true_state() if run.healthy else "unhealthy")
            if not run.healthy:
                break
        if run is None or run.healthy:
            run = robot.run_skill(task.complex_skill)
            rew = robot.reward(run) if run.healthy else None
    finally:
        robot.close()
    out = {"state": state, "measured_state": measured, "healthy": run.healthy,
           "success": bool(rew and rew.success),
           "reason": rew.reason if rew else run.reason,
           "details": {k: round(float(v), 4) for k, v in (rew.details if rew else {}).items()},
           "sim_seconds": round(run.sim_seconds, 2), "wall_seconds": round(run.wall_seconds, 2)}
    if skills:
        out.update(before=list(skills), state_after=after)
    return out
