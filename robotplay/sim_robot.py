"""The Drake-backed robot of the playing and execution pathways (:class:`learning.robot.Robot`).

:class:`SimRobotFactory` (picklable, so process-pool and Ray workers can use it) makes one
:class:`SimRobot` per database book or roll-out: a fresh :class:`skills.world.World` with an
object drawn from the task's world (:func:`skills.sampling.draw_object`, seeded). ``place`` is
the supervisor's or experimenter's hand (:func:`skills.setup.prepare_state` at the object's
drawn position with the state's yaw plus the task's yaw noise: dropped flat, at rest; the
box's lid on or aside). Skills run from the YAML library; their logs go to the learner in
the object (camera) frame; the reward is the task's measurement
(:func:`tasks.vocabulary.measured_reward`: the held weight on the wrist, or the wrist empty
and the cameras seeing the item in the box). ``true_yaw`` / ``true_state`` are the
experimenter's measurements (:func:`skills.setup.observed_state`), for evaluation only.
"""

from __future__ import annotations

import numpy as np

from tasks.vocabulary import Reward, SkillRun, measured_reward


class SimRobotFactory:
    """Makes :class:`SimRobot` s for ``task`` on ``scenario`` (default: the shipped one).
    It pickles as the task and the scenario's YAML (Drake's config types do not pickle)."""

    def __init__(self, task, scenario=None):
        from diagrams.scenario import load_scenario, scenario_to_yaml

        self.task = task
        self.scenario_yaml = scenario_to_yaml(scenario or load_scenario())
        self._scenario = scenario

    @property
    def scenario(self):
        if self._scenario is None:
            from diagrams.scenario import scenario_from_yaml

            self._scenario = scenario_from_yaml(self.scenario_yaml)
        return self._scenario

    def __getstate__(self) -> dict:
        return {"task": self.task, "scenario_yaml": self.scenario_yaml}

    def __setstate__(self, state: dict) -> None:
        self.task, self.scenario_yaml = state["task"], state["scenario_yaml"]
        self._scenario = None

    def available_skills(self) -> set[str]:
        from skills.library import skill_names

        return set(skill_names())

    def probe_arms(self, action: str) -> tuple[str, ...]:
        """The arms whose wrist series carry a sensing action's signal (its YAML)."""
        from skills.library import get_skill

        return tuple(get_skill(action).probe_arms)

    def __call__(self, seed: np.random.SeedSequence, record: bool = False) -> SimRobot:
        return SimRobot(self.task, self.scenario, seed, record)


class SimRobot:
    def __init__(self, task, scenario, seed: np.random.SeedSequence, record: bool = False):
        from skills.sampling import draw_object, placed_scenario
        from skills.world import World

        self.task = task
        draw = draw_object(np.random.default_rng(seed), task)
        self.scenario = placed_scenario(scenario, task, draw, task.state_names[0])
        self.x, self.y = self.scenario.object_placement.x, self.scenario.object_placement.y
        self.meshcat = None
        if record:
            from pydrake.geometry import Meshcat

            self.meshcat = Meshcat()
        self.world = World(self.scenario, draw.params, meshcat=self.meshcat)
        if self.meshcat is not None:
            from diagrams.recording import start_recording

            start_recording(self.world.station, self.meshcat)

    def place(self, state: str, rng: np.random.Generator) -> None:
        from skills.setup import prepare_state

        noise = self.task.world.placement.yaw_noise_deg
        yaw = self.task.state(state).yaw_deg + float(rng.uniform(-noise, noise))
        prepare_state(self.world, self.task, state, self.x, self.y, yaw)

    def run_skill(self, name: str) -> SkillRun:
        from skills.haptics import object_frame_log
        from skills.library import get_skill

        run = get_skill(name).run(self.world)
        run.object_log = object_frame_log(run.log, run.object_pose)
        return run

    def reward(self, run: SkillRun) -> Reward:
        return measured_reward(self.task, run)

    def true_yaw(self) -> float:
        return self.world.object_yaw_deg()

    def true_state(self) -> str:
        from skills.setup import observed_state

        return observed_state(self.world, self.task)

    def save_recording(self, path: str) -> str:
        from diagrams.recording import save_recording

        if self.meshcat is None:
            raise ValueError("this robot was made without record=True")
        return str(save_recording(self.world.station, self.meshcat, path))

    def close(self) -> None:
        self.world = None
        self.meshcat = None
