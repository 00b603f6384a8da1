"""The skill abstraction: a named, typed program of phases that runs on the station.

Skills are data: a YAML file in ``skills/library/`` (or the user's own) gives the name, the
kind, the grasp flags and the phases (see :mod:`skills.phases`). :func:`load_skill` reads one;
:func:`skills.library.get_skill` looks one up by name. Running a skill on a
:class:`~skills.world.World` returns a :class:`~tasks.vocabulary.SkillRun` (the haptic log of
both arms, duration, health and a reason when unhealthy).
"""

import dataclasses as dc
from pathlib import Path

from pydrake.common.yaml import yaml_load_typed

from skills.phases import GUARD_SIGNALS, HAND_POSTURES, Phase, Program, condition_error
from tasks.typed_yaml import resolve_extends

KINDS = ("sensing", "preparatory", "complex")
FRAMES = ("world", "object", "object_axes", "item", "start", "start_object")
OUTLINE_FRAMES = ("object", "object_axes", "start_object")  # the ones anchors may use


@dc.dataclass
class Prelude:
    """Another (shipped) skill whose phases run first, each only if the camera's outline meets
    ``when`` (see :func:`skills.phases.phase_condition`), e.g. turn the book first when its
    long side points away from the robot."""

    skill: str = ""
    when: str = ""


@dc.dataclass
class Skill:
    """A skill: name, kind (sensing / preparatory / complex), grasp flags and its phases.

    ``repeat`` runs the phases that many times (e.g. rotate_180 = two 90° pushes); a
    ``prelude`` runs another skill's phases once before them, under a condition.
    """

    name: str = ""
    kind: str = "sensing"
    description: str = ""
    requires_grasp: bool = False
    produces_grasp: bool = False
    repeat: int = 1
    # Sensing skills: the arms whose wrist series carry the probe's signal (classifier input).
    probe_arms: list[str] = dc.field(default_factory=lambda: ["left", "right"])
    phases: list[Phase] = dc.field(default_factory=list)
    prelude: Prelude | None = None

    def __post_init__(self):
        validate_skill(self)

    def program(self, _chain: tuple[str, ...] = ()) -> Program:
        """The phases to run: the prelude's, then this skill's, ``repeat`` times over; a phase
        with ``include`` is replaced by that skill's phases. Borrowed phases run under the
        prelude's (the include phase's) condition, which replaces any they had. An unknown
        skill raises KeyError naming it, a cycle of preludes or includes ValueError naming it."""
        chain = (*_chain, self.name)

        def borrowed(skill: str, when: str) -> list[Phase]:
            from skills.library import get_skill  # the library loads this module

            if skill in chain:
                raise ValueError(f"skill '{self.name}': prelude/include cycle "
                                 f"{' -> '.join((*chain, skill))}")
            return [dc.replace(p, when=when) for p in get_skill(skill).program(chain).phases]

        first = borrowed(self.prelude.skill, self.prelude.when) if self.prelude else []
        own: list[Phase] = []
        for p in self.phases:
            own += borrowed(p.include, p.when) if p.include else [p]
        return Program(first + own * self.repeat)

    def run(self, world):
        """Run on ``world`` (the book stays where the skill leaves it)."""
        return world.run(self.program(), self.name)


def validate_skill(s: Skill) -> Skill:
    """Check a skill's fields; raise ValueError naming the skill and the bad field."""
    def bad(field, why):
        raise ValueError(f"skill '{s.name or '?'}': {field}: {why}")

    if not s.name:
        bad("name", "missing")
    if s.kind not in KINDS:
        bad("kind", f"'{s.kind}' is not one of {list(KINDS)}")
    if not s.probe_arms or any(a not in ("left", "right") for a in s.probe_arms):
        bad("probe_arms", f"{s.probe_arms} must be a non-empty subset of [left, right]")
    if not 1 <= s.repeat <= 10:
        bad("repeat", f"{s.repeat} not in [1, 10]")
    if s.prelude is not None:
        if not s.prelude.skill or s.prelude.skill == s.name:
            bad("prelude", f"skill '{s.prelude.skill}' must name another skill")
        if error := condition_error(s.prelude.when):
            bad("prelude", error)
    for i, ph in enumerate(s.phases):
        where = f"phases[{i}] ({ph.name or 'unnamed'})"
        if ph.include and (ph.include == s.name or ph.arms or ph.guard or ph.log
                           or ph.reobserve or ph.measure):
            bad(where, f"include '{ph.include}' must name another skill and set nothing "
                       "but name and when")
        if error := condition_error(ph.when):
            bad(where, error)
        if not 0.0 <= ph.duration <= 60.0:
            bad(where, f"duration {ph.duration} not in [0, 60] s")
        for arm, t in ph.arms.items():
            if arm not in ("left", "right"):
                bad(where, f"unknown arm '{arm}'")
            if t.frame not in FRAMES:
                bad(where, f"{arm}: unknown frame '{t.frame}' (one of {list(FRAMES)})")
            if len(t.anchor) != 3 or any(abs(a) > 2.0 for a in t.anchor):
                bad(where, f"{arm}: anchor {t.anchor} needs 3 values in [-2, 2]")
            for key in ("anchor", "per_depth", "per_thickness"):
                if any(getattr(t, key)) and t.frame not in OUTLINE_FRAMES:
                    bad(where, f"{arm}: {key} needs frame 'object', 'object_axes' or "
                               f"'start_object', not '{t.frame}'")
            for key in ("per_depth", "per_thickness"):
                v = getattr(t, key)
                if len(v) != 3 or any(abs(a) > 3.0 for a in v):
                    bad(where, f"{arm}: {key} {v} needs 3 values in [-3, 3]")
            if t.hand and t.hand not in HAND_POSTURES:
                bad(where, f"{arm}: unknown hand posture '{t.hand}' "
                           f"(one of {sorted(HAND_POSTURES)})")
            if len(t.xyz) != 3 or (t.rpy and len(t.rpy) != 3):
                bad(where, f"{arm}: xyz and rpy need 3 values")
            if t.stiffness and (len(t.stiffness) != 6 or min(t.stiffness) < 0):
                bad(where, f"{arm}: stiffness needs 6 values >= 0")
            if len(t.wrench) != 6:
                bad(where, f"{arm}: wrench needs 6 values")
            if t.wrench_per_load and (len(t.wrench_per_load) != 6
                                      or max(map(abs, t.wrench_per_load)) > 5.0):
                bad(where, f"{arm}: wrench_per_load needs 6 values in [-5, 5] per newton")
            if any(t.wrench_per_load) and not any(p.measure for p in s.phases[:i]):
                bad(where, f"{arm}: wrench_per_load needs a 'measure' phase before it")
            if t.hand_deg and len(t.hand_deg) != 7:
                bad(where, f"{arm}: hand_deg needs 7 joint angles")
        g = ph.guard
        if g is not None and g.signal not in GUARD_SIGNALS:
            bad(where, f"unknown guard signal '{g.signal}' (one of {list(GUARD_SIGNALS)})")
        if g is not None and g.signal == "force" and (g.arm not in ("left", "right")
                                                      or g.axis not in (0, 1, 2)):
            bad(where, "guard needs arm left/right and axis 0, 1 or 2")
        if g is not None and g.signal == "tilt" and any(
                v is not None and not 0.0 <= v <= 180.0 for v in (g.above, g.below)):
            bad(where, f"tilt guard thresholds are degrees in [0, 180], got "
                       f"above={g.above} below={g.below}")
    return s


STIFFNESS = Path(__file__).with_name("stiffness.yaml")  # the named stiffness profiles


def named_stiffness(text: str, where: Path) -> str:
    """``text`` with every phase's ``stiffness: NAME`` replaced by the profile's vector
    (skills/stiffness.yaml); text without names comes back as it is."""
    import yaml

    raw = yaml.safe_load(text)
    phases = raw.get("phases") or [] if isinstance(raw, dict) else []
    targets = [t for ph in phases if isinstance(ph, dict)
               for t in (ph.get("arms") or {}).values() if isinstance(t, dict)]
    named = [t for t in targets if isinstance(t.get("stiffness"), str)]
    if not named:
        return text
    profiles = yaml.safe_load(STIFFNESS.read_text())
    for t in named:
        if t["stiffness"] not in profiles:
            raise ValueError(f"{where}: stiffness {t['stiffness']!r}: no such profile "
                             f"(known: {', '.join(profiles)})")
        t["stiffness"] = list(profiles[t["stiffness"]])
    return yaml.safe_dump(raw, sort_keys=False)


def load_skill(path: str | Path) -> Skill:
    """Read a skill YAML file; errors name the file and the problem."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"skill file not found: {path}")
    try:
        text = named_stiffness(resolve_extends(path), path)
        skill = yaml_load_typed(schema=Skill, data=text, defaults=Skill(name="_"))
    except (RuntimeError, ValueError, TypeError) as e:
        raise ValueError(f"{path}: {e}") from None
    if skill.name == "_":
        raise ValueError(f"{path}: skill has no 'name'")
    return validate_skill(skill)
