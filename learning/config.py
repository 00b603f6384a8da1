"""A play session's configuration and its random streams.

:class:`PlayConfig` holds everything besides the task that decides a session's results:
its sizes, seed, who prepares the database, and the learning parameters (defaults: the
task's ``learning`` section, see :meth:`PlayConfig.for_task`).

Determinism: every random stream is derived from (seed, phase, item index) with
``np.random.SeedSequence(seed, spawn_key=...)``: book b of the database uses (0, b),
roll-out r uses (1, r, 0) for its world and (1, r, 1) for the experimenter's preparation,
the ECM's generator (2,), an execution with seed s (3, k) under ``SeedSequence(s)``; in a
batched session (``batch`` > 1) roll-out r's walk draws from (4, r) instead of the ECM's
generator; the sense study's complex-skill trial j from (5, j).
"""

from __future__ import annotations

import dataclasses as dc
import math

import numpy as np

DB_MODES = ("robot", "supervisor")
AGENTS = ("ps", "active", "active+compose")
LEARNING_FIELDS = ("alpha", "cv_folds", "h_init", "gamma", "reward_success", "reward_failure",
                   "threshold", "window")

# spawn_key phases of the random streams
_BOOK, _ROLLOUT, _ECM, _EXECUTE, _WALK, _TRIAL = 0, 1, 2, 3, 4, 5


class PlayError(ValueError):
    """A play session that cannot run as configured (missing skill, bad config...)."""


@dc.dataclass
class PlayConfig:
    """The session's sizes and learning parameters (the task is stored beside it)."""

    task: str = "book_grasp"
    samples_per_state: int = 50
    rollouts: int = 100
    seed: int = 0
    db_mode: str = "robot"
    stop_when_learned: bool = False
    batch: int = 1  # roll-outs drawn from one ECM snapshot and run in parallel
    agent: str = "ps"  # ps; active (environment model, boredom-driven exploration); +compose
    alpha: float = 15.0  # discrimination score sharpness (15 on the robot)
    cv_folds: int = 5
    h_init: float = 200.0
    gamma: float = 0.0
    reward_success: float = 1000.0
    reward_failure: float = -30.0
    threshold: float = 0.9  # confidence: success rate over `window` roll-outs
    window: int = 20

    def __post_init__(self) -> None:
        self.validate()

    @classmethod
    def for_task(cls, task, **fields) -> PlayConfig:
        """A config whose learning parameters default to ``task.learning``, its database
        mode to ``robot`` when the task has a ``robot_preparation`` (else ``supervisor``);
        ``robot`` mode for a task without one is an error."""
        base = {k: getattr(task.learning, k) for k in LEARNING_FIELDS}
        base["db_mode"] = "robot" if task.robot_preparation else "supervisor"
        cfg = cls.from_dict({"task": task.name, **base, **fields})
        if cfg.db_mode == "robot" and not task.robot_preparation:
            raise PlayError(f"play config: db_mode: task {task.name!r} has no "
                            "robot_preparation: the supervisor must prepare its states "
                            "(--mode supervisor)")
        return cfg

    def validate(self) -> PlayConfig:
        def bad(field: str, why: str):
            raise PlayError(f"play config: {field}: {why}")

        for f in dc.fields(self):  # types first: a YAML string where a number belongs
            v, want = getattr(self, f.name), type(f.default)
            ok = isinstance(v, bool) if want is bool else \
                isinstance(v, int) and not isinstance(v, bool) if want is int else \
                isinstance(v, int | float) and not isinstance(v, bool) if want is float else \
                isinstance(v, want)
            if not ok:
                bad(f.name, f"{v!r} is not a{'n' if want is int else ''} {want.__name__}")
        if not self.task:
            bad("task", "empty")
        if not 0 <= self.seed < 2**63:
            bad("seed", f"{self.seed} not in [0, 2**63)")
        if not 1 <= int(self.samples_per_state) <= 1000:
            bad("samples_per_state", f"{self.samples_per_state} not in [1, 1000]")
        if not 0 <= int(self.rollouts) <= 100000:
            bad("rollouts", f"{self.rollouts} not in [0, 100000]")
        if not 1 <= int(self.batch) <= 256:
            bad("batch", f"{self.batch} not in [1, 256]")
        if self.agent not in AGENTS:
            bad("agent", f"{self.agent!r} is not one of {list(AGENTS)}")
        if self.agent != "ps" and int(self.batch) != 1:
            bad("batch", "an active agent plans from its own latest model: batch must be 1")
        if self.db_mode not in DB_MODES:
            bad("db_mode", f"{self.db_mode!r} is not one of {list(DB_MODES)}")
        if not (math.isfinite(self.alpha) and self.alpha > 0):
            bad("alpha", f"{self.alpha} must be positive")
        if int(self.cv_folds) < 2:
            bad("cv_folds", f"{self.cv_folds} < 2")
        if not (self.h_init >= 1 and 0 <= self.gamma <= 1):
            bad("h_init/gamma", "h_init >= 1 and 0 <= gamma <= 1 required")
        if not 0 < self.threshold <= 1 or int(self.window) < 1:
            bad("threshold/window", "0 < threshold <= 1 and window >= 1 required")
        return self

    def to_dict(self) -> dict:
        return dc.asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> PlayConfig:
        fields = {f.name for f in dc.fields(cls)}
        unknown = sorted(set(d) - fields)
        if unknown:
            raise PlayError(f"play config: unknown field(s) {unknown} (known: {sorted(fields)})")
        try:
            return cls(**d)
        except PlayError:
            raise
        except (TypeError, ValueError) as e:
            raise PlayError(f"play config: bad value ({e})") from None

    def ecm_params(self) -> dict:
        return {"h_init": self.h_init, "gamma": self.gamma,
                "reward_success": self.reward_success, "reward_failure": self.reward_failure,
                "threshold": self.threshold, "window": self.window}


def book_seed(seed: int, book: int) -> np.random.SeedSequence:
    return np.random.SeedSequence(seed, spawn_key=(_BOOK, book))


def rollout_seeds(seed: int, index: int) -> tuple[np.random.SeedSequence,
                                                  np.random.SeedSequence]:
    """(world seed, experimenter's preparation seed) of roll-out ``index``."""
    return (np.random.SeedSequence(seed, spawn_key=(_ROLLOUT, index, 0)),
            np.random.SeedSequence(seed, spawn_key=(_ROLLOUT, index, 1)))


def ecm_seed(seed: int) -> np.random.SeedSequence:
    return np.random.SeedSequence(seed, spawn_key=(_ECM,))


def walk_seed(seed: int, index: int) -> np.random.SeedSequence:
    """The walk's stream of roll-out ``index`` in a batched session."""
    return np.random.SeedSequence(seed, spawn_key=(_WALK, index))


def trial_seed(seed: int, index: int) -> np.random.SeedSequence:
    """The stream of the sense study's complex-skill trial ``index``."""
    return np.random.SeedSequence(seed, spawn_key=(_TRIAL, index))


def execution_seeds(seed: int) -> tuple[np.random.SeedSequence, np.random.SeedSequence,
                                        np.random.SeedSequence]:
    """(world, preparation, walk) seeds of an execution with ``seed`` (phase 3: never
    the same streams as the play session's roll-outs)."""
    return tuple(np.random.SeedSequence(seed, spawn_key=(_EXECUTE, k)) for k in range(3))


def is_rollout_seed(seed: np.random.SeedSequence) -> int | None:
    """The roll-out index of a roll-out's world seed (None for other streams)."""
    key = tuple(seed.spawn_key)
    return key[1] if len(key) >= 2 and key[0] == _ROLLOUT else None
