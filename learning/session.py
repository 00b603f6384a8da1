"""The playing pathway: the scheduler that decides which skill runs next (paper §IV-A).

One pipeline for any task (``tasks/<name>.yaml``), each phase checkpointed in a store
(:class:`PlayStore`, e.g. ``robotplay.store.ExperimentStore``):

1. haptic database (:mod:`learning.database`; objects in parallel through ``runner``),
2. classifiers, discrimination scores and the initial ECM (:mod:`learning.training`),
3. roll-outs (:mod:`learning.rollout`; sequential, they update one ECM), optionally
   stopping once the success rate over the window reaches the threshold (the skill is
   marked learned in any case when it first gets there).

The sense study is this pipeline with no roll-outs. The ECM (with its generator state) is
snapshotted after every roll-out, so a resumed run regenerates exactly the sequence an
uninterrupted run makes (see :mod:`learning.config` for the random streams).
"""

from __future__ import annotations

import dataclasses as dc
import shutil
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from learning.classifiers import TrainedSensing
from learning.config import PlayConfig, PlayError, book_seed, walk_seed
from learning.database import BookResult, collect_book
from learning.ecm import ECM, Walk
from learning.robot import RobotFactory, Runner, serial_runner
from learning.rollout import RolloutRecord, rollout
from learning.training import init_ecm, train_sensing


class PlayStore(Protocol):
    """Where a session checkpoints (robotplay.store.ExperimentStore implements it)."""

    def done_books(self) -> set[int]: ...
    def add_book(self, result: BookResult) -> None: ...
    def samples(self) -> list: ...
    def has_training(self) -> bool: ...
    def save_training(self, trained: dict[str, TrainedSensing], ecm: ECM) -> None: ...
    def load_classifiers(self) -> dict[str, TrainedSensing]: ...
    def n_rollouts(self) -> int: ...
    def latest_ecm(self) -> ECM: ...
    def ecm_snapshot(self, index: int) -> ECM: ...
    def add_rollout(self, record: RolloutRecord, ecm: ECM,
                    meta: dict | None = None) -> None: ...
    def set_meta(self, key: str, value: Any) -> None: ...
    def get_meta(self, key: str, default: Any = None) -> Any: ...


@dc.dataclass
class PlayOutcome:
    ecm: ECM
    trained: dict[str, TrainedSensing]
    rollouts_done: int
    learned: bool
    learned_at: int | None
    wall_seconds: dict


def missing_skills(task, available: set[str]) -> list[str]:
    """The skills a session of ``task`` runs that ``available`` lacks (a task that requires
    a grasp also weighs)."""
    needed = [*task.skills(), *(["weigh"] if task.requires_grasp else [])]
    return [s for s in needed if s not in available]


def check_skills(task, config: PlayConfig, available: set[str]) -> None:
    """Raise PlayError naming every skill of the task missing from the skill library, or a
    robot-prepared database for a task whose states the robot cannot prepare."""
    missing = missing_skills(task, available)
    if missing:
        raise PlayError(f"task {task.name!r}: skill(s) {missing} not in the skill library "
                        f"(has {sorted(available)})")
    if config.db_mode == "robot" and not task.robot_preparation:
        raise PlayError(f"task {task.name!r}: the robot cannot prepare its states "
                        f"(no robot_preparation); use the supervisor database mode")


class _Bar:
    """tqdm progress bar (silent when ``progress`` is False; default: on a terminal)."""

    def __init__(self, total: int, desc: str, initial: int, progress: bool | None):
        from tqdm import tqdm

        show = sys.stderr.isatty() if progress is None else progress
        self.bar = tqdm(total=total, initial=initial, desc=desc, disable=not show,
                        file=sys.stderr)

    def update(self, n: int = 1, **post) -> None:
        if post:
            self.bar.set_postfix(post, refresh=False)
        self.bar.update(n)

    def close(self) -> None:
        self.bar.close()


def build_database(task, config: PlayConfig, factory: RobotFactory, store: PlayStore, *,
                   runner: Runner = serial_runner, workers: int = 1,
                   progress: bool | None = None) -> float:
    """Sense the books the store lacks; returns the wall seconds spent."""
    t0 = time.perf_counter()
    done = store.done_books()
    todo = [b for b in range(config.samples_per_state) if b not in done]
    if todo:
        args = [(factory, b, book_seed(config.seed, b), task, config) for b in todo]
        runner(collect_book, args, workers, "haptic database (books)", progress,
               on_result=lambda i, res: store.add_book(res))
    return time.perf_counter() - t0 if todo else 0.0


def play(task, config: PlayConfig, factory: RobotFactory, store: PlayStore, *,
         runner: Runner = serial_runner, workers: int = 1, progress: bool | None = None,
         on_rollout: Callable[[RolloutRecord, ECM], None] | None = None,
         stop_after: int | None = None, record_dir: str | None = None,
         subskills: dict | None = None) -> PlayOutcome:
    """Run (or continue) a play session; everything is committed to ``store`` as it exists.

    ``stop_after``: return after this many new roll-outs (tests; the session can be
    continued). ``record_dir``: record the first and the last planned roll-out live into
    ``record_dir/rollout_first.html`` / ``rollout_last.html`` (meta ``recordings``).
    ``subskills``: for a task that requires a grasp, the learned grasp skills
    ({name: :class:`learning.hierarchy.SubSkill`}) that join its ECM (meta ``joined``)."""
    config.validate()
    if task.requires_grasp:
        if config.agent != "ps":
            raise PlayError(f"task {task.name!r} requires a grasp: the grasp gate runs with "
                            f"the PS agent only (not {config.agent!r})")
        from learning.hierarchy import HierarchyFactory

        factory = HierarchyFactory(factory, dict(subskills or {}))
    check_skills(task, config, factory.available_skills())
    wall = dict(store.get_meta("wall_seconds", {}) or {})

    spent = build_database(task, config, factory, store, runner=runner, workers=workers,
                           progress=progress)
    if spent:
        wall["database"] = wall.get("database", 0.0) + spent
        store.set_meta("wall_seconds", wall)

    if not store.has_training():
        t0 = time.perf_counter()
        trained = train_sensing(store.samples(), task, config, factory.probe_arms)
        ecm = init_ecm(task, config, trained)
        if task.requires_grasp:
            from learning.hierarchy import join_subskills

            joined = join_subskills(ecm, factory.subskills)
            if not joined:
                raise PlayError(f"task {task.name!r} requires a grasp, but none of its grasp "
                                f"skills {task.grasps} has been learned")
            store.set_meta("joined", joined)
        wall["training"] = time.perf_counter() - t0
        store.save_training(trained, ecm)
        store.set_meta("wall_seconds", wall)
    trained = store.load_classifiers()
    ecm = store.latest_ecm()
    agent = None
    if config.agent != "ps":  # the active agent's model is stored with every roll-out
        from learning.active import ActiveAgent

        state = store.get_meta("active_agent")
        agent = ActiveAgent.from_dict(state) if state is not None and store.n_rollouts() \
            else ActiveAgent(ecm, compose=config.agent == "active+compose")
        ecm = agent.ecm

    start = store.n_rollouts()
    learned_at = store.get_meta("learned_at")
    bar = _Bar(config.rollouts, "roll-outs", start, progress)
    t0 = time.perf_counter()
    end = config.rollouts if stop_after is None else min(config.rollouts, start + stop_after)
    r = start
    try:
        while r < end and not (config.stop_when_learned and learned_at is not None):
            if config.batch == 1:
                recs = [rollout(r, ecm, trained, factory, task, config,
                                record=_record_path(record_dir, r, config), agent=agent)]
            else:
                recs = _run_batch(r, end, ecm, store, trained, factory, task, config,
                                  runner, workers, record_dir)
            for rec in recs:
                if config.batch > 1 and rec.healthy:  # the batch's updates, in order
                    ecm.update(Walk(rec.sensing, rec.predicted_state, rec.preparatory),
                               rec.success)
                    rec.updated = True
                if learned_at is None and ecm.learned:
                    learned_at = rec.index
                meta: dict[str, Any] = {"learned_at": learned_at}
                if agent is not None:
                    meta["active_agent"] = agent.to_dict()
                recording = _recordings_meta(store, record_dir, rec.index, config)
                if recording is not None:
                    meta["recordings"] = recording
                # the roll-out, the ECM after it, learned_at (and recordings): one transaction
                store.add_rollout(rec, ecm, meta)
                r = rec.index + 1
                if on_rollout is not None:
                    on_rollout(rec, ecm)
                bar.update(success=f"{ecm.success_rate():.2f}", state=rec.measured_state)
                if config.stop_when_learned and learned_at is not None:
                    break  # the rest of the batch ran but is not used
    finally:
        bar.close()
        wall["rollouts"] = wall.get("rollouts", 0.0) + time.perf_counter() - t0
        store.set_meta("wall_seconds", wall)
    return PlayOutcome(ecm, trained, store.n_rollouts(), learned_at is not None,
                       learned_at, wall)


def _kinds(r: int, config: PlayConfig) -> list[str]:
    return [k for k, i in (("first", 0), ("last", config.rollouts - 1)) if i == r]


def _record_path(record_dir: str | None, r: int, config: PlayConfig) -> str | None:
    kinds = _kinds(r, config)
    if record_dir is None or not kinds:
        return None
    return str(Path(record_dir) / f"rollout_{kinds[0]}.html")


def _recordings_meta(store: PlayStore, record_dir: str | None, r: int,
                     config: PlayConfig) -> dict | None:
    """Meta 'recordings' after roll-out ``r`` was recorded live (None if it was not)."""
    path = _record_path(record_dir, r, config)
    if path is None:
        return None
    kinds = _kinds(r, config)
    recs = dict(store.get_meta("recordings", {}) or {})
    for k in kinds:
        name = f"rollout_{k}.html"
        if k != kinds[0]:  # a single roll-out is both the first and the last
            shutil.copyfile(path, Path(record_dir) / name)
        recs[k] = {"rollout": r, "path": name, "live": True}
    return recs


def _batch_rollout(r: int, ecm_doc: dict, trained, factory, task, config, record):
    """Roll-out ``r`` of a batch (a worker task): its walk on a copy of the batch's ECM
    snapshot, drawn from the roll-out's own stream; nothing is updated here."""
    ecm = ECM.from_dict(ecm_doc)
    ecm.rng = np.random.default_rng(walk_seed(config.seed, r))
    return rollout(r, ecm, trained, factory, task, config, update=False, record=record)


def _run_batch(r: int, end: int, ecm: ECM, store: PlayStore, trained, factory, task,
               config: PlayConfig, runner: Runner, workers: int,
               record_dir: str | None) -> list[RolloutRecord]:
    """The roll-outs from ``r`` to the end of its batch: batch b holds roll-outs
    b K .. (b + 1) K - 1, all walking on the ECM snapshot after roll-out b K - 1 (so a
    resumed batch reruns its missing roll-outs on the same snapshot)."""
    k = config.batch
    b0 = (r // k) * k
    snapshot = store.ecm_snapshot(b0).to_dict()  # == ecm when the batch starts afresh
    idx = range(r, min(b0 + k, end))
    args = [(i, snapshot, trained, factory, task, config, _record_path(record_dir, i, config))
            for i in idx]
    return runner(_batch_rollout, args, min(workers, len(args)), "batch", False)


__all__ = ["PlayConfig", "PlayError", "PlayOutcome", "PlayStore", "build_database",
           "check_skills", "play"]
