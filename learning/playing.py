"""The playing pathway: the scheduler that decides which skill runs next (paper §IV-A).

Phases, each checkpointed in a store (:class:`PlayStore`, e.g. ``robotplay.store``):

1. **Haptic database.** One randomised book per sample index; on each book every sensing
   action runs in every perceptual state. In ``robot`` mode the supervisor puts the book
   down once (binding towards the robot) and the robot rotates it by 90° itself
   (``rotate_90``) between batches; the label is the number of rotations it made. In
   ``supervisor`` mode the supervisor places every state. Books are independent, so they
   run in parallel (``runner``); a book's samples are committed together when it finishes.
2. **Training.** One classifier per sensing action (``make_classifier``), stratified k-fold
   out-of-fold predictions (``cv_predictions``) give the accuracy s_i and the
   discrimination score D_i = exp(alpha max(0, s_i - 1/n_i)); the final model is fitted on
   all healthy samples.
3. **ECM.** Root -> sensing with D_i, state -> preparatory with h_init.
4. **Roll-outs** (sequential: they update one ECM). The experimenter prepares a random
   state physically (a fresh randomised book, dropped with a random orientation); PS picks
   a sensing action, the robot runs it, the classifier labels its object-frame log, PS picks
   a preparatory skill, it runs, the complex skill runs, the reward is measured from the
   wrist force (``robot.reward``) and the ECM is updated. Optionally stop when the success
   rate passes the confidence threshold; the skill is then marked as learned.

The learner never reads the hidden state: the experimenter's measurements (prepared state,
true yaw) are recorded for evaluation only. A roll-out whose simulation fails is stored as
a failure with its reason and does not update the ECM (nothing was perceived or learned);
the session goes on.

Determinism: every random stream is derived from (seed, phase, item index) with
``np.random.SeedSequence(seed, spawn_key=...)``: book b of the database uses (0, b),
roll-out r uses (1, r, 0) for its world and (1, r, 1) for the experimenter's preparation,
the ECM's generator (2,). The ECM (with its generator state) is snapshotted after every
roll-out, so a resumed run regenerates exactly the sequence an uninterrupted run makes.

No Drake here: the robot is an interface (:class:`Robot`, made by a :class:`RobotFactory`);
``robotplay.sim_robot`` adapts the simulated world, ``learning.fake_robot`` is a
physics-free stand-in for tests.
"""

from __future__ import annotations

import dataclasses as dc
import math
import time
from collections.abc import Callable, Sequence
from typing import Any, Protocol

import numpy as np

from estimation.discrimination import confusion_matrix
from estimation.records import HapticSample, PrepRecord
from learning.classifiers import TrainedSensing
from learning.ecm import ECM, Walk, build_ecm

# Perceptual states of the book (which edge faces the robot) in the order a +90° rotation
# walks through them (skills.sampling.ROTATION_ORDER; repeated here to stay Drake-free).
STATES = ("binding", "top", "open", "bottom")
SENSING = ("slide", "poke", "press")
PREPARATORY = ("rotate_90", "rotate_180", "rotate_270", "flip", "nothing")
DB_MODES = ("robot", "supervisor")

# spawn_key phases of the random streams
_BOOK, _ROLLOUT, _ECM, _EXECUTE = 0, 1, 2, 3


class PlayError(ValueError):
    """A play session that cannot run as configured (missing skill, bad config...)."""


# ---- configuration ----------------------------------------------------------------------
@dc.dataclass
class PlayConfig:
    """Everything that determines a play session's results (the scenario of the session)."""

    skill: str = "book_grasp"
    sensing: tuple[str, ...] = SENSING
    preparatory: tuple[str, ...] = PREPARATORY
    states: tuple[str, ...] = STATES
    samples_per_state: int = 50
    rollouts: int = 100
    seed: int = 0
    db_mode: str = "robot"
    alpha: float = 15.0  # discrimination score sharpness (15 on the robot)
    cv_folds: int = 5
    h_init: float = 200.0
    gamma: float = 0.0
    reward_success: float = 1000.0
    reward_failure: float = -30.0
    threshold: float = 0.9  # confidence: success rate over `window` roll-outs
    window: int = 20
    stop_when_learned: bool = False
    yaw_noise_deg: float = 5.0  # the experimenter's drop: state yaw + uniform noise
    skip_missing_preparatory: bool = True  # run with the preparatory skills that exist

    def __post_init__(self) -> None:
        for name in ("sensing", "preparatory", "states"):
            setattr(self, name, tuple(str(s) for s in getattr(self, name)))
        self.validate()

    def validate(self) -> PlayConfig:
        def bad(field: str, why: str):
            raise PlayError(f"play config: {field}: {why}")

        if not self.skill:
            bad("skill", "empty")
        if not self.sensing:
            bad("sensing", "needs at least one sensing action")
        if not self.preparatory:
            bad("preparatory", "needs at least one preparatory skill")
        if len(self.states) < 2 or len(set(self.states)) != len(self.states):
            bad("states", f"need at least 2 distinct states, got {list(self.states)}")
        if not 1 <= int(self.samples_per_state) <= 1000:
            bad("samples_per_state", f"{self.samples_per_state} not in [1, 1000]")
        if not 0 <= int(self.rollouts) <= 100000:
            bad("rollouts", f"{self.rollouts} not in [0, 100000]")
        if self.db_mode not in DB_MODES:
            bad("db_mode", f"{self.db_mode!r} is not one of {list(DB_MODES)}")
        if not (math.isfinite(self.alpha) and self.alpha > 0):
            bad("alpha", f"{self.alpha} must be positive")
        if int(self.cv_folds) < 2:
            bad("cv_folds", f"{self.cv_folds} < 2")
        if not (self.h_init > 0 and 0 <= self.gamma <= 1):
            bad("h_init/gamma", "h_init > 0 and 0 <= gamma <= 1 required")
        if not 0 < self.threshold <= 1 or int(self.window) < 1:
            bad("threshold/window", "0 < threshold <= 1 and window >= 1 required")
        if not 0 <= self.yaw_noise_deg <= 40:
            bad("yaw_noise_deg", f"{self.yaw_noise_deg} not in [0, 40]")
        return self

    def to_dict(self) -> dict:
        d = dc.asdict(self)
        for k in ("sensing", "preparatory", "states"):
            d[k] = list(d[k])
        return d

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


def execution_seeds(seed: int) -> tuple[np.random.SeedSequence, np.random.SeedSequence,
                                        np.random.SeedSequence]:
    """(world, preparation, walk) seeds of an execution with ``seed`` (phase 3: never
    the same streams as the play session's roll-outs)."""
    return tuple(np.random.SeedSequence(seed, spawn_key=(_EXECUTE, k)) for k in range(3))


# ---- the robot interface ----------------------------------------------------------------
@dc.dataclass
class SkillRun:
    """What running one skill returned: its haptic log in the object frame (what the
    classifier reads), the raw log (world frame, what the reward reads), health."""

    name: str
    log: dict
    healthy: bool = True
    reason: str = ""
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0
    raw_log: dict | None = None

    def summary(self) -> dict:
        return {"skill": self.name, "healthy": self.healthy, "reason": self.reason,
                "sim_seconds": round(self.sim_seconds, 3),
                "wall_seconds": round(self.wall_seconds, 3)}


@dc.dataclass
class Reward:
    """The complex skill's reward, measured from the wrist force."""

    success: bool
    reason: str
    details: dict = dc.field(default_factory=dict)


class Robot(Protocol):
    """One physical (or simulated) set-up with one book on the table."""

    def place(self, state: str, rng: np.random.Generator, yaw_noise_deg: float) -> None:
        """The supervisor / experimenter puts the book down in ``state`` (plus noise)."""

    def run_skill(self, name: str) -> SkillRun:
        """Run a skill where the book is now."""

    def reward(self, run: SkillRun) -> Reward:
        """Reward of a complex skill's run, from its wrist force."""

    def true_yaw(self) -> float:
        """Experimenter's measurement of the book yaw (deg); evaluation only."""

    def true_state(self) -> str:
        """Experimenter's labelling of the true yaw; evaluation only."""

    def save_recording(self, path: str) -> str:
        """Write the recording (robots made with ``record=True``)."""

    def close(self) -> None:
        ...


class RobotFactory(Protocol):
    """Picklable maker of robots (one per book or roll-out; workers call it too)."""

    def available_skills(self) -> set[str]:
        ...

    def __call__(self, seed: np.random.SeedSequence, record: bool = False) -> Robot:
        ...


# ---- records ----------------------------------------------------------------------------
@dc.dataclass
class BookResult:
    book: int
    samples: list[HapticSample]
    preps: list[PrepRecord]
    wall_seconds: float


@dc.dataclass
class RolloutRecord:
    """One roll-out. ``prepared_state`` / ``measured_state`` / ``state_after_prep`` are the
    experimenter's (never shown to the learner)."""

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
    logs: dict = dc.field(default_factory=dict, repr=False)  # "sensing"/"grasp" -> log

    def meta(self) -> dict:
        d = dc.asdict(self)
        d.pop("logs")
        return d


class PlayStore(Protocol):
    """Where a session checkpoints (robotplay.store.ExperimentStore implements it)."""

    def done_books(self) -> set[int]: ...
    def add_book(self, result: BookResult) -> None: ...
    def samples(self) -> list[HapticSample]: ...
    def has_training(self) -> bool: ...
    def save_training(self, trained: dict[str, TrainedSensing], ecm: ECM,
                      wall_seconds: float) -> None: ...
    def load_classifiers(self) -> dict[str, TrainedSensing]: ...
    def n_rollouts(self) -> int: ...
    def latest_ecm(self) -> ECM: ...
    def add_rollout(self, record: RolloutRecord, ecm: ECM,
                    meta: dict | None = None) -> None: ...
    def set_meta(self, key: str, value: Any) -> None: ...
    def get_meta(self, key: str, default: Any = None) -> Any: ...


Runner = Callable[..., list]


def serial_runner(fn: Callable, args: Sequence[tuple], workers: int = 1, desc: str = "",
                  progress: bool | None = None,
                  on_result: Callable[[int, Any], None] | None = None) -> list:
    """``[fn(*a) for a in args]`` calling ``on_result(i, result)`` after each."""
    out = []
    for i, a in enumerate(args):
        out.append(fn(*a))
        if on_result is not None:
            on_result(i, out[-1])
    return out


# ---- phase 1: the haptic database ------------------------------------------------------
def collect_book(factory: RobotFactory, book: int, seed: np.random.SeedSequence,
                 config: PlayConfig) -> BookResult:
    """Sense every state of one randomised book (a worker task)."""
    wall = time.perf_counter()
    robot = factory(seed)
    # the supervisor's placement noise: a stream of its own beside the robot's book draw
    rng = np.random.default_rng(np.random.SeedSequence(seed.entropy,
                                                       spawn_key=(*seed.spawn_key, 1)))
    samples, preps = [], []
    try:
        robot.place(config.states[0], rng, config.yaw_noise_deg)
        for k, label in enumerate(config.states):
            if k > 0:
                if config.db_mode == "robot":
                    before = robot.true_yaw()
                    res = robot.run_skill("rotate_90")
                    preps.append(PrepRecord(book, k, "rotate_90", config.states[k - 1], before,
                                            robot.true_yaw(), res.healthy, res.reason))
                else:
                    robot.place(label, rng, config.yaw_noise_deg)
            for action in config.sensing:
                before = robot.true_yaw()
                res = robot.run_skill(action)
                samples.append(HapticSample(
                    book, k, action, label,
                    config.db_mode if k else "supervisor", res.log, res.healthy,
                    res.reason, before, robot.true_yaw(), res.sim_seconds, res.wall_seconds))
    finally:
        robot.close()
    return BookResult(book, samples, preps, time.perf_counter() - wall)


# ---- phase 2: training ------------------------------------------------------------------
def train_sensing(samples: Sequence[HapticSample], config: PlayConfig,
                  make_classifier: Callable, cv_predictions: Callable,
                  probe_arms: Callable[[str], Sequence[str]] | None = None,
                  fit_classifier: Callable | None = None) -> dict[str, TrainedSensing]:
    """One classifier per sensing action, its CV accuracy and discrimination score.

    ``make_classifier(arms) -> (features, estimator)`` on the action's probing arms
    (``probe_arms(action)``, default both); ``cv_predictions(clf, X, y, n_splits=, seed=,
    groups=)`` gives out-of-fold predictions with folds grouped by book (a book is never
    split between training and test, so the classifier cannot recognise the book instead of
    its state). ``fit_classifier(clf, X, y, groups, seed)`` fits the final model on all
    healthy samples (e.g. with its own hyper-parameter search; default ``clf.fit``).
    """
    from estimation.discrimination import discrimination_score

    out = {}
    for action in config.sensing:
        rows = [x for x in samples if x.action == action and x.healthy and x.log]
        labels = sorted({x.label for x in rows}, key=config.states.index)
        if len(labels) < 2:
            raise PlayError(f"sensing action {action!r}: healthy samples of "
                            f"{len(labels)} state(s) only; cannot train a classifier")
        arms = tuple(probe_arms(action)) if probe_arms else ("left", "right")
        feats, clf = make_classifier(arms)
        X = feats.transform([x.log for x in rows])
        y = np.array([x.label for x in rows], dtype=object)
        books = np.array([x.book for x in rows])
        counts = [len({x.book for x in rows if x.label == c}) for c in labels]
        n_splits = min(int(config.cv_folds), min(counts))
        if n_splits >= 2:
            pred = cv_predictions(clf, X, y, n_splits=n_splits, seed=config.seed, groups=books)
            acc = float(np.mean(pred == y))
        else:  # too few samples to cross-validate: count it as chance
            pred, acc = y.copy(), 1.0 / len(config.states)
        if fit_classifier is not None:
            model = fit_classifier(clf, X, y, books, config.seed)
        else:
            from sklearn.base import clone

            model = clone(clf).fit(X, y)
        out[action] = TrainedSensing(
            action, feats, model, list(config.states), acc,
            confusion_matrix(y, pred, config.states), len(rows), n_splits,
            discrimination_score(acc, len(config.states), config.alpha), config.alpha, X, y)
    return out


def init_ecm(config: PlayConfig, trained: dict[str, TrainedSensing],
             preparatory: Sequence[str]) -> ECM:
    return build_ecm(config.skill,
                     [(a, t.classes, t.score) for a, t in trained.items()],
                     list(preparatory),
                     seed=np.random.default_rng(ecm_seed(config.seed)),
                     **config.ecm_params())


# ---- phase 4: roll-outs -----------------------------------------------------------------
class _Failed(Exception):
    def __init__(self, run: SkillRun | None, reason: str):
        super().__init__(reason)
        self.run, self.reason = run, reason


def rollout(index: int, ecm: ECM, trained: dict[str, TrainedSensing],
            factory: RobotFactory, config: PlayConfig, *, update: bool = True,
            greedy: bool = False, state: str | None = None, record: str | None = None,
            on_step: Callable[[str, dict], None] | None = None,
            seeds: tuple[np.random.SeedSequence, np.random.SeedSequence] | None = None
            ) -> RolloutRecord:
    """One roll-out (or, with ``update=False``, one execution of the learned skill).

    ``state``: the experimenter prepares this state instead of a random one. ``greedy``:
    take the most probable hops instead of PS's random walk. ``record``: save a recording
    of the roll-out to this file. ``seeds``: (world, preparation) seeds instead of the
    roll-out's own.
    """
    wall = time.perf_counter()
    world_seed, prep_seed = seeds or rollout_seeds(config.seed, index)
    rng = np.random.default_rng(prep_seed)
    drawn = config.states[int(rng.integers(len(config.states)))]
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
        robot.place(target, rng, config.yaw_noise_deg)
        rec.measured_state = robot.true_state()

        def run(name: str) -> SkillRun:
            r = robot.run_skill(name)
            rec.steps.append(r.summary())
            rec.sim_seconds += r.sim_seconds
            if not r.healthy:
                raise _Failed(r, f"{name}: {r.reason or 'unhealthy run'}")
            return r

        def perceive(sensing: str) -> str:
            rec.sensing = sensing
            say("sensing", {"sensing": sensing})
            r = run(sensing)
            rec.logs["sensing"] = r.log
            try:
                label = trained[sensing].predict_log(r.log)
            except ValueError as e:
                raise _Failed(r, f"{sensing}: cannot classify its log ({e})") from None
            rec.predicted_state = label
            say("perceived", {"sensing": sensing, "predicted_state": label})
            return label

        try:
            if greedy:
                probs = ecm.probabilities()
                sensing = max(probs, key=probs.__getitem__)
                label = perceive(sensing)
                walk = Walk(sensing, label, ecm.best_preparatory(sensing, label))
            else:
                walk = ecm.walk(perceive)
            rec.preparatory = walk.preparatory
            say("preparatory", {"preparatory": walk.preparatory})
            if walk.preparatory is not None:
                run(walk.preparatory)
            rec.state_after_prep = robot.true_state()
            g = run(config.skill)
            rec.logs["grasp"] = g.raw_log if g.raw_log is not None else g.log
            rew = robot.reward(g)
            rec.success, rec.reward_reason = bool(rew.success), rew.reason
            rec.reward_details = dict(rew.details)
            rec.failure_reason = "" if rec.success else f"reward: {rew.reason}"
            say("reward", {"success": rec.success, "reason": rew.reason})
            if update:
                ecm.update(walk, rec.success)
                rec.updated = True
        except (_Failed, RuntimeError, ValueError) as f:
            # a failed simulation (or a log that cannot be read): a stored failure
            reason = f.reason if isinstance(f, _Failed) else f"error: {type(f).__name__}: {f}"
            rec.healthy, rec.success = False, False
            rec.failure_reason = reason[:500]
            if rec.state_after_prep is None and rec.preparatory is not None:
                rec.state_after_prep = robot.true_state()
            say("failed", {"reason": rec.failure_reason})
        if record:
            robot.save_recording(record)
    finally:
        robot.close()
    rec.wall_seconds = time.perf_counter() - wall
    return rec


def replay(record: RolloutRecord, factory: RobotFactory, config: PlayConfig,
           path: str) -> dict:
    """Run a stored roll-out again (same world seed, same skills) with a recording.

    Returns whether the replay reproduced the stored outcome (a deterministic simulation
    does)."""
    world_seed, prep_seed = rollout_seeds(config.seed, record.index)
    rng = np.random.default_rng(prep_seed)
    rng.integers(len(config.states))  # the draw of the state, as in rollout()
    robot = factory(world_seed, record=True)
    success, healthy = False, True
    try:
        robot.place(record.prepared_state, rng, config.yaw_noise_deg)
        for name in (record.sensing, record.preparatory, config.skill):
            if name is None:
                continue
            r = robot.run_skill(name)
            if not r.healthy:
                healthy = False
                break
            if name == config.skill:
                success = bool(robot.reward(r).success)
        robot.save_recording(path)
    finally:
        robot.close()
    return {"rollout": record.index, "path": str(path),
            "reproduced": healthy == record.healthy and success == record.success}


# ---- the whole session ------------------------------------------------------------------
@dc.dataclass
class PlayOutcome:
    ecm: ECM
    trained: dict[str, TrainedSensing]
    preparatory: list[str]
    rollouts_done: int
    learned: bool
    learned_at: int | None
    wall_seconds: dict


def available_preparatory(config: PlayConfig, available: set[str]) -> list[str]:
    """The configured preparatory skills that exist (or an error naming the missing)."""
    missing = [p for p in config.preparatory if p not in available]
    if missing and not config.skip_missing_preparatory:
        raise PlayError(f"preparatory skill(s) {missing} not in the skill library")
    prep = [p for p in config.preparatory if p in available]
    if not prep:
        raise PlayError(f"none of the preparatory skills {list(config.preparatory)} is in the "
                        f"skill library (has {sorted(available)})")
    return prep


def check_skills(config: PlayConfig, available: set[str]) -> list[str]:
    """Raise PlayError for a missing complex/sensing skill; return the preparatory skills
    the session will use."""
    if config.skill not in available:
        raise PlayError(f"unknown skill {config.skill!r}: not in the skill library "
                        f"(has {sorted(available)})")
    missing = [s for s in config.sensing if s not in available]
    if missing:
        raise PlayError(f"sensing action(s) {missing} not in the skill library")
    if config.db_mode == "robot" and "rotate_90" not in available:
        raise PlayError("database mode 'robot' needs the skill 'rotate_90', which is not in "
                        "the skill library; use the supervisor mode")
    return available_preparatory(config, available)


class _Bar:
    """tqdm progress bar (silent when ``progress`` is False)."""

    def __init__(self, total: int, desc: str, initial: int, progress: bool | None):
        import sys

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


def play(config: PlayConfig, factory: RobotFactory, store: PlayStore, *,
         make_classifier: Callable, cv_predictions: Callable,
         fit_classifier: Callable | None = None, runner: Runner = serial_runner,
         workers: int = 1, progress: bool | None = None,
         on_rollout: Callable[[RolloutRecord, ECM], None] | None = None,
         stop_after: int | None = None, record_dir: str | None = None) -> PlayOutcome:
    """Run (or continue) a play session; everything is committed to ``store`` as it exists.

    ``stop_after``: return after this many new roll-outs (tests; the session can be
    continued). ``record_dir``: record the first and the last planned roll-out live into
    ``record_dir/rollout_first.html`` / ``rollout_last.html`` (meta ``recordings``)."""
    config.validate()
    prep = check_skills(config, factory.available_skills())
    wall = dict(store.get_meta("wall_seconds", {}) or {})

    # 1. haptic database (independent books, parallel)
    t0 = time.perf_counter()
    done = store.done_books()
    todo = [b for b in range(config.samples_per_state) if b not in done]
    if todo:
        bar_args = [(factory, b, book_seed(config.seed, b), config) for b in todo]
        runner(collect_book, bar_args, workers, "haptic database (books)", progress,
               on_result=lambda i, res: store.add_book(res))
        wall["database"] = wall.get("database", 0.0) + time.perf_counter() - t0
        store.set_meta("wall_seconds", wall)

    # 2./3. classifiers, scores, initial ECM
    if not store.has_training():
        t0 = time.perf_counter()
        trained = train_sensing(store.samples(), config, make_classifier, cv_predictions,
                                getattr(factory, "probe_arms", None), fit_classifier)
        ecm = init_ecm(config, trained, prep)
        wall["training"] = time.perf_counter() - t0
        store.save_training(trained, ecm, wall["training"])
        store.set_meta("wall_seconds", wall)
    trained = store.load_classifiers()
    ecm = store.latest_ecm()
    prep = list(ecm.preparatory_skills)

    # 4. roll-outs (sequential)
    start = store.n_rollouts()
    learned_at = store.get_meta("learned_at")
    bar = _Bar(config.rollouts, "roll-outs", start, progress)
    t0 = time.perf_counter()
    n_new = 0
    try:
        for r in range(start, config.rollouts):
            if config.stop_when_learned and learned_at is not None:
                break
            if stop_after is not None and n_new >= stop_after:
                break
            kinds = [k for k, i in (("first", 0), ("last", config.rollouts - 1)) if i == r]
            path = None
            if record_dir is not None and kinds:
                from pathlib import Path

                path = str(Path(record_dir) / f"rollout_{kinds[0]}.html")
            rec = rollout(r, ecm, trained, factory, config, record=path)
            if learned_at is None and ecm.learned:
                learned_at = r
            meta: dict[str, Any] = {"learned_at": learned_at}
            if path is not None:
                recs = dict(store.get_meta("recordings", {}) or {})
                for k in kinds:
                    if k != kinds[0]:  # a single roll-out is both the first and the last
                        import shutil

                        shutil.copyfile(path, path.replace(kinds[0], k))
                    recs[k] = {"rollout": r, "path": path.replace(kinds[0], k), "live": True}
                meta["recordings"] = recs
            # the roll-out, the ECM after it, learned_at (and recordings): one transaction
            store.add_rollout(rec, ecm, meta)
            n_new += 1
            if on_rollout is not None:
                on_rollout(rec, ecm)
            bar.update(success=f"{ecm.success_rate():.2f}", state=rec.measured_state)
    finally:
        bar.close()
        wall["rollouts"] = wall.get("rollouts", 0.0) + time.perf_counter() - t0
        store.set_meta("wall_seconds", wall)
    return PlayOutcome(ecm, trained, prep, store.n_rollouts(), learned_at is not None,
                       learned_at, wall)


# ---- reading the learned model ----------------------------------------------------------
def dominant_sensing(ecm: ECM) -> str:
    probs = ecm.probabilities()
    return max(probs, key=probs.__getitem__)


def learned_mapping(ecm: ECM, sensing: str | None = None) -> dict[str, str | None]:
    """Each state of ``sensing`` (default: the dominant one) -> most probable preparation
    (None while all its preparations are equally likely: a state not learned yet)."""
    sensing = sensing or dominant_sensing(ecm)
    out: dict[str, str | None] = {}
    for s in ecm.states(sensing):
        p = ecm.probabilities(sensing, s)
        out[s] = ecm.best_preparatory(sensing, s) if max(p.values()) > min(p.values()) \
            else None
    return out


def success_curve(successes: Sequence[bool], window: int = 20) -> list[float]:
    """Success rate over the last ``window`` roll-outs (fewer at the start)."""
    s = np.asarray(successes, float)
    out = []
    for i in range(len(s)):
        out.append(float(s[max(0, i + 1 - window):i + 1].mean()))
    return out
