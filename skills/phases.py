"""Data-driven skill programs: a sequence of phases of setpoints for both arms and hands.

A phase moves each named arm's TCP target (min-jerk) to a pose given in a reference frame,
sets stiffness, feed-forward wrench and hand posture, and lasts ``duration`` seconds or until
a force guard fires. Reference frames: ``world``; ``object`` (from the camera's view of the
object when the skill starts: its centre, and its yaw reduced modulo 90° so that the frame's
−x side is the edge facing the robot, whichever edge that is); ``object_axes`` (its centre
with the robot's axes: the object frame turned to the nearest axis, to square a book);
``item`` (the same for the item a skill carries, e.g. the box task's cube); ``start`` (the
arm's target when the phase starts; offsets in world axes); ``start_object`` (the same,
offsets along the object frame's axes, so a book lying a few degrees off still gets pushed
along its own edges). A target in the ``object`` (or ``object_axes``) frame may be anchored
on the camera's outline of the object (``anchor``: multiples of its half extents); in
``start_object`` the anchor adds that many half extents to the offset. In these frames
``per_depth`` and ``per_thickness`` add multiples of the outline's depth and thickness to the
offset, so one program serves books of different sizes.
A phase with ``when`` runs only if the outline meets that condition (``deeper``, ``wider``,
``thinner:<m>``, ``thicker:<m>``) or what the fingertips last felt does (``uneven:<m>``,
``level:<m>``: the heights the two TCPs came to rest at in the last ``measure`` phase) or
what the camera saw the object turn between its last two reads does (``short_turn:<deg>``;
see :func:`phase_condition`); otherwise the driver passes over it. Positions are metres, angles
degrees. A phase with ``include`` stands for another skill's phases.
"""

import dataclasses as dc

import numpy as np

IDLE_HAND = "open"  # the posture of a hand no skill commands
HAND_POSTURES = {
    # knuckle, f1 prox, f1 dist, f2 prox, f2 dist, f3 prox, f3 dist (deg)
    "open": [0, -10, 10, -10, 10, -10, 10],
    "flat": [0, 0, 0, 0, 0, 0, 0],
    # thumb (finger 2) straight down, fingers 1 and 3 bent back out of the way
    "point": [0, -85, -30, 0, 0, -85, -30],
    "hook": [60, 40, 60, 40, 60, 40, 60],
    "closed": [0, 75, 60, 75, 60, 75, 60],
}


@dc.dataclass
class ArmTarget:
    """Where one arm goes in a phase."""

    xyz: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])
    # TCP orientation as roll-pitch-yaw in the reference frame (deg); empty: pointing down
    # (pitch 180°: hand x towards the robot, joint 7 near 0) in the world/object frames,
    # unchanged in the start frame.
    rpy: list[float] = dc.field(default_factory=list)
    frame: str = "object"
    # Frame ``object``: shift the frame's origin by these multiples of the camera outline's
    # half extents along the object axes, e.g. [0, 1, 0]: the middle of the edge on the object
    # frame's +y side; [-1, 0, 2]: the top of the robot-facing edge (the frame's origin is the
    # object's body origin, for the book the centre of its bottom face; entries in [-2, 2]).
    # Frame ``start_object``: add them to the offset (e.g. [0, 1, 0]: half the extent along
    # +y further).
    anchor: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])
    # Offsets that grow with the outline (frames ``object`` and ``start_object``, object
    # axes): these multiples of the object's depth (its extent along the frame's x, from the
    # robot-facing edge to the far one) and of its thickness (extent along z) are added to
    # ``xyz``, e.g. per_depth [0.5, 0, 0.5]: half a book width in and up (entries in [-3, 3]).
    per_depth: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])
    per_thickness: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])
    # [rot x3 (N·m/rad), trans x3 (N/m)], world axes; empty: keep the previous phase's.
    stiffness: list[float] = dc.field(default_factory=list)
    # Feed-forward wrench the TCP applies [N·m x3, N x3], world axes.
    wrench: list[float] = dc.field(default_factory=lambda: [0.0] * 6)
    # Added to ``wrench`` per newton of the load the hands carried when the last ``measure``
    # phase ended (6 values; empty: none), e.g. a squeeze that grows with the book's weight.
    wrench_per_load: list[float] = dc.field(default_factory=list)
    # Hand posture name (see HAND_POSTURES) or 7 joint angles (deg); empty: keep.
    hand: str = ""
    hand_deg: list[float] = dc.field(default_factory=list)
    # Don't move this arm in this phase (hold the last target).
    hold: bool = False


GUARD_SIGNALS = ("force", "tilt")
# Phase conditions (see ``Phase.when``): on the camera's outline (extents along the object
# frame), these names, or "thinner:<m>" / "thicker:<m>" with a thickness in metres; on what the
# fingertips felt, "uneven:<m>" / "level:<m>" with a height difference in metres; on the camera's
# last two reads, "short_turn:<deg>" with an angle in degrees.
WHEN_CONDITIONS = ("", "deeper", "wider")
THICKNESS_CONDITIONS = ("thinner", "thicker")
FELT_CONDITIONS = ("uneven", "level")
TURN_CONDITIONS = ("short_turn",)
# (upper limit, whether it is allowed, what the number is, its unit); the lower limit is 0,
# excluded. A turn never exceeds 45 deg modulo 90 deg, so short_turn:45 could never hold.
_LIMITS = {**{k: (0.2, True, "thickness", "m") for k in THICKNESS_CONDITIONS},
           **{k: (0.05, True, "height difference", "m") for k in FELT_CONDITIONS},
           **{k: (45.0, False, "angle", "deg") for k in TURN_CONDITIONS}}


def condition_error(when: str) -> str:
    """Why ``when`` is not a phase condition ("" if it is one)."""
    if when in WHEN_CONDITIONS:
        return ""
    kind, sep, value = when.partition(":")
    if kind in _LIMITS and sep:
        top, closed, what, unit = _LIMITS[kind]
        try:
            number = float(value)
        except ValueError:
            number = float("nan")
        if 0.0 < number < top or (closed and number == top):
            return ""
        return (f"condition '{when}': the {what} must be in (0, {top:g}{']' if closed else ')'}"
                f" {unit}")
    return (f"unknown phase condition '{when}' (one of {list(WHEN_CONDITIONS[1:])}, "
            f"'thinner:<m>', 'thicker:<m>', 'uneven:<m>', 'level:<m>' or 'short_turn:<deg>')")


def phase_condition(when: str, size, felt: dict | None = None,
                    turn: float | None = None) -> bool:
    """Whether a phase with condition ``when`` runs for an outline of extents ``size`` (object
    frame: x away from the robot, y along the robot-facing edge, z up): ``deeper``, the outline
    reaches further away from the robot than along its robot-facing edge; ``wider``, not;
    ``thinner:0.025``, its height (a lying book's thickness) is below 2.5 cm; ``thicker:0.025``,
    not. The outline is the one last observed (the skill's start or a later ``reobserve``).
    ``uneven:0.004``: the heights in ``felt`` ({arm: TCP z, m}, from the last ``measure``
    phase) differ by more than 4 mm; ``level:0.004``: not (ValueError if nothing was felt).
    ``short_turn:12``: ``turn`` (deg), the change of the camera's yaw between its last two
    reads reduced modulo 90° to [−45°, 45°), is above 12°: a +90° turn between the two reads
    left the book 12° to 45° counter-clockwise of where it started, i.e. it turned the book
    only that far (a nearly full turn leaves it a few degrees either side; squaring a book
    turned less than 45° takes it back). False before the camera was read twice."""
    error = condition_error(when)
    if error:
        raise ValueError(error)
    if not when:
        return True
    if when in ("deeper", "wider"):
        return (float(size[0]) > float(size[1])) == (when == "deeper")
    kind, _, value = when.partition(":")
    if kind in TURN_CONDITIONS:
        return turn is not None and turn > float(value)
    if kind in FELT_CONDITIONS:
        if not felt:
            raise ValueError(f"condition '{when}' needs a 'measure' phase before it")
        spread = max(felt.values()) - min(felt.values())
        return (spread > float(value)) == (kind == "uneven")
    return (float(size[2]) < float(value)) == (kind == "thinner")


@dc.dataclass
class Guard:
    """End a phase early when a measurement crosses a threshold: ``signal`` ``force``, an arm's
    wrist force along a world axis (N); ``tilt``, the camera's slant of the object's face from
    level (deg; 0 lying, 90 standing on an edge; ``arm`` and ``axis`` unused). When a force
    guard fires, the guarded arm's target becomes where that arm is; every other target stays
    where its interpolation had got to, so a lagging arm still travels on by its tracking lag
    (a phase of 0.1 s guarded on that arm at ``above: -1000`` re-syncs it)."""

    arm: str = "right"
    axis: int = 2
    above: float | None = None
    below: float | None = None
    signal: str = "force"


@dc.dataclass
class Phase:
    """One segment of a skill."""

    name: str = ""
    duration: float = 1.0
    arms: dict[str, ArmTarget] = dc.field(default_factory=dict)
    guard: Guard | None = None
    # Record the haptic log during this phase (sensing skills mark their probing phases).
    log: bool = False
    # Re-read the camera when this phase starts: the "object" frame of this and later phases
    # is the object's pose now (e.g. the first phase of a repeated push, after the object moved).
    reobserve: bool = False
    # Run only if the camera's outline (or what the tips felt, or the turn the camera saw
    # between its last two reads) meets this condition (see phase_condition; checked when the
    # phase starts, after any reobserve); "" always runs.
    when: str = ""
    # When the phase ends, remember each arm's TCP height (measured, not commanded), which the
    # conditions uneven/level compare (e.g. where two fingertips came to rest on a book), and
    # the load the hands carry together (minus the wrists' summed world-z force, N), which
    # ``wrench_per_load`` scales with.
    measure: bool = False
    # Stand for another (shipped) skill's phases, each under this phase's ``when`` (which
    # replaces theirs); its other fields must be left empty. Expanded by Skill.program().
    include: str = ""


@dc.dataclass
class Program:
    """A skill's phases, run in order."""

    phases: list[Phase] = dc.field(default_factory=list)

    def __deepcopy__(self, memo):
        # Treated as immutable once running: the driver's state shares it instead of copying
        # it on every update (Drake clones abstract state values with deepcopy).
        return self

    def total_duration(self) -> float:
        return float(sum(p.duration for p in self.phases))


def min_jerk(s: float) -> float:
    """Min-jerk time scaling of s in [0, 1]."""
    s = float(np.clip(s, 0.0, 1.0))
    return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
