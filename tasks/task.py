"""A task is data: ``tasks/<name>.yaml`` loaded into :class:`Task` with Drake's
``yaml_load_typed`` (unknown keys fail), then range-checked by :func:`validate_task`
(errors name the file and the field).

A task says what one play session learns: the world (which object, its randomisation
ranges, where it is put and how noisily), the perceptual states (how a supervisor prepares
each; which skill, if any, lets the robot walk through them itself), the sensing actions,
preparatory skills and complex skill by skill-library name, the grasp flags, the reward's
measurement and thresholds, the learning parameters, and the model the physics-free
stand-in robot (``--robot fake``) uses for it. Skills named here are looked up in the skill
library by the pipeline (``learning.session.check_skills``), not here: this module imports
without Drake (the YAML loader imports pydrake when called).
"""


import copy
import dataclasses as dc
import json
import math
from functools import cache
from pathlib import Path

import yaml

from tasks.vocabulary import FurnitureSpec, PlacedThresholds, RewardThresholds, StandThresholds

TASKS_DIR = Path(__file__).resolve().parent
OBJECTS = ("book", "box")  # models.objects.OBJECT_KINDS
MEASURES = ("held_weight", "placed_in_box", "in_bin", "stands_at_wall")
LIDS = ("", "on", "off")


class TaskError(ValueError):
    """A task file that cannot be used (missing, unknown key, bad value)."""


@dc.dataclass
class StateSpec:
    """One perceptual state and how a supervisor prepares it: the object put down flat
    with yaw ``yaw_deg`` (plus the placement noise); for an object with a lid (the box)
    ``lid`` says whether the supervisor puts it on (``on``) or away (``off``)."""

    name: str = ""
    yaw_deg: float = 0.0
    lid: str = ""
    description: str = ""


@dc.dataclass
class Placement:
    """Nominal position (m, world) of the object; ``position_noise_m``: uniform ± offset
    drawn once per object; ``yaw_noise_deg``: uniform ± yaw noise of every placement."""

    x: float = 0.58
    y: float = 0.0
    position_noise_m: float = 0.01
    yaw_noise_deg: float = 5.0


@dc.dataclass
class WorldSpec:
    """The object on the table: its model (``object``), its randomisation ranges (field
    of the object's parameter ranges -> [lo, hi], e.g. ``models.book.BookRanges``; the
    fields not given keep their defaults) and its placement. ``item``: where the supervisor
    puts the object's item (the box task's bar: its centre's world x, y); ``aside``: where
    a removed lid is put (world x, y); ``scene``: the station's scene
    (``models/scenes/<scene>.dmd.yaml``, e.g. with a wall and a bin; empty: the shipped
    bimanual table)."""

    object: str = "book"
    scene: str = ""
    ranges: dict[str, list[float]] = dc.field(default_factory=dict)
    placement: Placement = dc.field(default_factory=Placement)
    item: list[float] = dc.field(default_factory=lambda: [0.45, -0.32])
    aside: list[float] = dc.field(default_factory=lambda: [0.95, 0.45])


@dc.dataclass
class RewardSpec:
    """Which measurement decides the complex skill's success, and its thresholds.
    ``held_weight``: the wrist reads a held object's load (``tasks.vocabulary.held_reward``,
    thresholds ``held``); ``placed_in_box``: the wrist is empty and the camera sees the item
    inside the box below its rim (``tasks.vocabulary.placed_reward``, thresholds ``placed``);
    ``in_bin``: the wrist is empty and the camera sees the object inside the fixed bin
    ``furniture``; ``stands_at_wall``: the wrist is empty and the object stands upright at
    the fixed wall ``furniture`` (thresholds ``stand``). Weighing always uses ``held``."""

    measure: str = "held_weight"
    held: RewardThresholds = dc.field(default_factory=RewardThresholds)
    placed: PlacedThresholds = dc.field(default_factory=PlacedThresholds)
    furniture: FurnitureSpec = dc.field(default_factory=FurnitureSpec)
    stand: StandThresholds = dc.field(default_factory=StandThresholds)


@dc.dataclass
class LearningParams:
    """The ECM and its confidence (paper §III): D_i = exp(alpha max(0, s_i - 1/n)) with s_i
    the ``cv_folds``-fold accuracy; state -> preparatory weights ``h_init``; rewards
    ``reward_success`` / ``reward_failure``, damping ``gamma``; learned when the success rate
    over ``window`` roll-outs reaches ``threshold``."""

    alpha: float = 15.0
    cv_folds: int = 5
    h_init: float = 200.0
    gamma: float = 0.0
    reward_success: float = 1000.0
    reward_failure: float = -30.0
    threshold: float = 0.9
    window: int = 20


@dc.dataclass
class FakeModel:
    """How the physics-free stand-in robot (``learning.fake_robot``) behaves on this task;
    never used by the simulated robot.

    ``transitions``: preparatory skill -> {state: state after it} (states not listed stay
    put; a name outside the task's states is a condition no sensing action recognises and
    no complex skill succeeds in, e.g. a book turned upside down). ``sensing``: sensing
    action -> one group number per state (in ``states`` order): the action tells states of
    different groups apart and confuses those of one group. The complex skill succeeds in
    ``success_states`` except with probability ``failure``. Hierarchies: a grasp-producing
    task's successful complex skill leaves the object held with grip ``grips[state]``
    (default ``held``); the complex skill of a task that requires a grasp succeeds only with
    the object held, in one of ``success_grips`` (empty: any grip).
    """

    transitions: dict[str, dict[str, str]] = dc.field(default_factory=dict)
    sensing: dict[str, list[int]] = dc.field(default_factory=dict)
    success_states: list[str] = dc.field(default_factory=list)
    failure: float = 0.02
    grips: dict[str, str] = dc.field(default_factory=dict)
    success_grips: list[str] = dc.field(default_factory=list)


@dc.dataclass
class Task:
    """One learning problem (see the module docstring); ``tasks/book_grasp.yaml`` is the
    paper's book grasp."""

    name: str = ""
    description: str = ""
    world: WorldSpec = dc.field(default_factory=WorldSpec)
    states: list[StateSpec] = dc.field(default_factory=list)
    robot_preparation: str = ""
    sensing: list[str] = dc.field(default_factory=list)
    preparatory: list[str] = dc.field(default_factory=list)
    complex_skill: str = ""
    requires_grasp: bool = False
    produces_grasp: bool = False
    # A task that requires a grasp: the grasp-producing tasks whose learned complex skills
    # join its ECM as preparatory clips (skill hierarchies).
    grasps: list[str] = dc.field(default_factory=list)
    reward: RewardSpec = dc.field(default_factory=RewardSpec)
    learning: LearningParams = dc.field(default_factory=LearningParams)
    fake: FakeModel = dc.field(default_factory=FakeModel)

    @property
    def state_names(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.states)

    def state_yaws(self) -> dict[str, float]:
        return {s.name: float(s.yaw_deg) for s in self.states}

    def state(self, name: str) -> StateSpec:
        """The state called ``name``; an unknown name raises TaskError listing the known."""
        for s in self.states:
            if s.name == name:
                return s
        raise TaskError(f"task {self.name!r}: unknown state {name!r} "
                        f"(known: {', '.join(self.state_names)})")

    def skills(self) -> list[str]:
        """Every skill the task runs (sensing, preparatory, complex, robot preparation)."""
        names = [*self.sensing, *self.preparatory, self.complex_skill]
        if self.robot_preparation:
            names.append(self.robot_preparation)
        return list(dict.fromkeys(names))

    def object_ranges(self):
        """The object's randomisation ranges as its typed ranges (``models.book.BookRanges``,
        ``models.box.BoxRanges``; see ``models.objects``)."""
        from models.objects import object_kind

        ranges = object_kind(self.world.object).ranges
        return ranges(**{k: tuple(v) for k, v in self.world.ranges.items()})

    def to_dict(self) -> dict:
        return dc.asdict(self)

    def summary_line(self) -> str:
        grasp = " (requires a grasp)" if self.requires_grasp else ""
        preps = ", ".join(self.preparatory)
        if self.grasps:
            preps = ", ".join([*self.preparatory, *(f"{g} (learned)" for g in self.grasps)])
        return (f"{self.name}: states {', '.join(self.state_names)}; sensing "
                f"{', '.join(self.sensing)}; preparatory {preps}; "
                f"complex {self.complex_skill}{grasp}")


def validate_task(t: Task, where: str = "task") -> Task:
    """Range-check a task; raise TaskError naming ``where`` and the first bad field."""
    def bad(field: str, value, why: str):
        raise TaskError(f"{where}: {field} = {value!r}: {why}")

    if not t.name:
        bad("name", t.name, "missing")
    names = t.state_names
    if len(names) < 2 or len(set(names)) != len(names) or not all(names):
        bad("states", list(names), "need at least 2 distinct, named states")
    has_lid = t.world.object == "box"
    for i, s in enumerate(t.states):
        if not math.isfinite(s.yaw_deg):
            bad(f"states[{i}].yaw_deg", s.yaw_deg, "must be finite")
        if s.lid not in LIDS:
            bad(f"states[{i}].lid", s.lid, f"not one of {list(LIDS[1:])}")
        if has_lid and not s.lid:
            bad(f"states[{i}].lid", s.lid, f"the {t.world.object} has a lid: say on or off")
        if s.lid and not has_lid:
            bad(f"states[{i}].lid", s.lid, f"the {t.world.object} has no lid")
    for field in ("sensing", "preparatory"):
        v = getattr(t, field)
        empty_ok = field == "preparatory" and t.requires_grasp  # learned grasps only
        if (not v and not empty_ok) or len(set(v)) != len(v) or not all(v):
            bad(field, v, "need at least one skill name, each once")
    if t.requires_grasp and not t.grasps:
        bad("grasps", t.grasps, "a task that requires a grasp names the grasp tasks whose "
                                "learned skills prepare it")
    if t.grasps and not t.requires_grasp:
        bad("grasps", t.grasps, "only a task that requires a grasp has grasp tasks")
    if t.requires_grasp and t.produces_grasp:
        bad("produces_grasp", True, "a task cannot both require and produce the grasp")
    if len(set(t.grasps)) != len(t.grasps) or t.name in t.grasps:
        bad("grasps", t.grasps, "each grasp task once, not the task itself")
    if not t.complex_skill:
        bad("complex_skill", t.complex_skill, "missing")
    if t.complex_skill in t.preparatory or t.complex_skill in t.sensing:
        bad("complex_skill", t.complex_skill, "cannot also be a sensing or preparatory skill")
    w = t.world
    if w.object not in OBJECTS:
        bad("world.object", w.object, f"unknown object (known: {list(OBJECTS)})")
    if t.reward.measure == "placed_in_box" and w.object != "box":
        bad("reward.measure", t.reward.measure, f"needs a box, not a {w.object}")
    if t.reward.measure in ("in_bin", "stands_at_wall"):
        fs = t.reward.furniture
        if len(fs.size) != 3 or fs.size[1] <= 0 or fs.size[2] <= 0:
            bad("reward.furniture.size", fs.size, "needs [sx, sy, height] with sy, height > 0")
        if t.reward.measure == "in_bin" and fs.size[0] <= 0:
            bad("reward.furniture.size", fs.size, "a bin needs an inner sx > 0")
    try:
        t.object_ranges()
    except TypeError as e:
        bad("world.ranges", sorted(w.ranges), f"unknown range field ({e})")
    except ValueError as e:
        bad("world.ranges", sorted(w.ranges), str(e))
    _check_range_bounds(w, bad)
    p = w.placement
    if not (math.isfinite(p.x) and math.isfinite(p.y)):
        bad("world.placement", [p.x, p.y], "must be finite")
    if not 0.0 <= p.position_noise_m <= 0.05:
        bad("world.placement.position_noise_m", p.position_noise_m, "not in [0, 0.05] m")
    if not 0.0 <= p.yaw_noise_deg <= 40.0:
        bad("world.placement.yaw_noise_deg", p.yaw_noise_deg, "not in [0, 40] deg")
    if w.scene:
        from models import scene_path

        try:
            scene_path(w.scene)
        except FileNotFoundError as e:
            bad("world.scene", w.scene, str(e))
    for field in ("item", "aside"):
        xy = getattr(w, field)
        if len(xy) != 2 or not all(math.isfinite(v) for v in xy):
            bad(f"world.{field}", xy, "must be a finite [x, y] (m)")
    if t.reward.measure not in MEASURES:
        bad("reward.measure", t.reward.measure, f"unknown measurement (known: {list(MEASURES)})")
    try:
        t.reward.held.validate("reward.held")
        t.reward.placed.validate("reward.placed")
        t.reward.stand.validate("reward.stand")
    except ValueError as e:
        raise TaskError(f"{where}: {e}") from None
    lp = t.learning
    if not (math.isfinite(lp.alpha) and lp.alpha > 0):
        bad("learning.alpha", lp.alpha, "must be > 0")
    if lp.cv_folds < 2:
        bad("learning.cv_folds", lp.cv_folds, "must be >= 2")
    if not (math.isfinite(lp.h_init) and lp.h_init >= 1):
        bad("learning.h_init", lp.h_init, "must be >= 1")
    if not 0.0 <= lp.gamma <= 1.0:
        bad("learning.gamma", lp.gamma, "not in [0, 1]")
    if not (math.isfinite(lp.reward_success) and math.isfinite(lp.reward_failure)):
        bad("learning.reward_success", lp.reward_success, "rewards must be finite")
    if not 0.0 < lp.threshold <= 1.0:
        bad("learning.threshold", lp.threshold, "not in (0, 1]")
    if lp.window < 1:
        bad("learning.window", lp.window, "must be >= 1")
    f = t.fake
    known = {*t.preparatory, t.robot_preparation} - {""}
    for skill, table in f.transitions.items():
        if skill not in known:
            bad("fake.transitions", skill, "is not a preparatory skill of the task")
        for s in table:
            if s not in names:
                bad(f"fake.transitions.{skill}", s, f"unknown state (known: {list(names)})")
    for action, groups in f.sensing.items():
        if action not in t.sensing:
            bad("fake.sensing", action, "is not a sensing action of the task")
        if len(groups) != len(names):
            bad(f"fake.sensing.{action}", groups, f"needs one group per state ({len(names)})")
    for s in f.success_states:
        if s not in names:
            bad("fake.success_states", s, f"unknown state (known: {list(names)})")
    for s in f.grips:
        if s not in names:
            bad("fake.grips", s, f"unknown state (known: {list(names)})")
    if f.grips and not t.produces_grasp:
        bad("fake.grips", sorted(f.grips), "only a grasp-producing task leaves a grip")
    if not 0.0 <= f.failure <= 1.0:
        bad("fake.failure", f.failure, "not in [0, 1]")
    return t


def _check_range_bounds(w: WorldSpec, bad) -> None:
    """Each range bound must make a valid object on its own (the other parameters at their
    defaults): a box height of 1 cm fails here, naming the field, not mid-experiment."""
    from models.objects import object_kind

    params = object_kind(w.object).params
    names = {f.name for f in dc.fields(params)}
    for field, pair in w.ranges.items():
        if field not in names:
            continue  # a derived range (e.g. the book's spine_radius_fraction)
        for v in pair:
            try:
                params(**{field: float(v)})
            except ValueError as e:
                bad(f"world.ranges.{field}", list(pair), f"out of range: {e}")


def _load(where: str, **source) -> Task:
    from pydrake.common.yaml import yaml_load_typed

    from tasks.typed_yaml import explain, type_error

    text = source.get("data") or Path(source["filename"]).read_text()
    wrong = type_error(yaml.safe_load(text), Task)
    if wrong:
        raise TaskError(f"{where}: {wrong}")
    try:
        task = yaml_load_typed(schema=Task, defaults=Task(), **source)
    except (RuntimeError, ValueError, TypeError) as e:
        raise TaskError(f"{where}: {explain(e, text, Task())}") from None
    return validate_task(task, where)


def _read_yaml_text(path: Path) -> str:
    """The text of a task file, checked to be UTF-8 YAML (errors name the file and line),
    with its ``extends`` resolved."""
    from tasks.typed_yaml import resolve_extends

    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise TaskError(f"{path}: not a text (UTF-8) file: undecodable byte at offset "
                        f"{e.start}") from None
    except OSError as e:
        raise TaskError(f"{path}: cannot read ({e.strerror})") from None
    try:
        yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
        at = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(e, "problem", None) or str(e).splitlines()[0]
        raise TaskError(f"{path}: YAML syntax error{at}: {problem}") from None
    try:
        return resolve_extends(path, text)
    except (ValueError, yaml.YAMLError) as e:
        raise TaskError(str(e)) from None


def task_names() -> list[str]:
    """Names of the shipped tasks (``tasks/*.yaml``)."""
    return sorted(p.stem for p in TASKS_DIR.glob("*.yaml"))


@cache
def _shipped(name: str) -> Task:
    path = TASKS_DIR / f"{name}.yaml"
    return _load(str(path), data=_read_yaml_text(path))


def load_task(name_or_path: str | Path) -> Task:
    """A shipped task by name, or a task file by path; errors name the file and field."""
    text = str(name_or_path)
    if text.endswith((".yaml", ".yml")) or "/" in text:
        path = Path(text)
        if not path.is_file():
            raise TaskError(f"task file not found: {path}")
        return _load(str(path), data=_read_yaml_text(path))
    if text not in task_names():
        raise TaskError(f"unknown task {text!r} (known: {', '.join(task_names())})")
    return copy.deepcopy(_shipped(text))


def task_from_dict(doc: dict, where: str = "stored task") -> Task:
    """Inverse of :meth:`Task.to_dict` (a task stored with an experiment)."""
    return _load(where, data=json.dumps(doc))
