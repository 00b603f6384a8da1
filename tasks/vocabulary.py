"""What learning and skills share, written once (no Drake here).

- :data:`HapticLog`: a haptic time series per arm, ``{arm: {"t", "F", "T", "P": array}}``
  (time s, wrist force N and torque N·m in the sensor frame, TCP position m).
- :class:`SkillRun`: what running one skill returned (its log, health, timing).
- :func:`wrap_deg`, :func:`state_of_yaw`: yaw arithmetic and the experimenter's labelling of a
  measured yaw with the nearest perceptual state of a task.
- :class:`RewardThresholds`, :class:`Reward` and :func:`held_reward`: the force-measured
  reward rule ("is the object held?") on a haptic log; :func:`is_holding` (weighing).

The simulated robot (``robotplay.sim_robot``) and the physics-free stand-in
(``learning.fake_robot``) both apply :func:`held_reward` to the complex skill's log.
"""


import dataclasses as dc
import math
from collections.abc import Mapping
from pathlib import Path

import numpy as np

HapticLog = dict[str, dict[str, np.ndarray]]
ARMS = ("left", "right")
# The skill library: one YAML per skill (parsed by skills.library, which needs Drake); its
# names are what any robot, the physics-free fake included, can run.
SKILL_LIBRARY = Path(__file__).resolve().parents[1] / "skills" / "library"


def library_skill_names() -> frozenset[str]:
    """Names of the shipped skills (the file names of skills/library/*.yaml)."""
    return frozenset(p.stem for p in SKILL_LIBRARY.glob("*.yaml"))


@dc.dataclass
class SkillRun:
    """One skill's run. ``log``: world-frame haptic log of the skill's logged phases;
    ``object_log``: the same with positions in the camera's object frame (what a
    classifier reads; None when not computed); ``object_pose``: the camera's view of the
    object when the skill started ``[x, y, z, yaw mod pi]``; ``views_after``: what the
    cameras see when it ended (``{"object": [...], "item": [...]}``)."""

    name: str
    log: HapticLog
    healthy: bool = True
    reason: str = ""
    sim_seconds: float = 0.0
    wall_seconds: float = 0.0
    events: list = dc.field(default_factory=list)
    object_pose: list = dc.field(default_factory=list)
    object_log: HapticLog | None = None
    views_after: dict = dc.field(default_factory=dict)
    parts: list = dc.field(default_factory=list)  # a learned skill's own runs (summaries)

    @property
    def sensed_log(self) -> HapticLog:
        """The log a classifier reads: object frame when available."""
        return self.object_log if self.object_log is not None else self.log

    def summary(self) -> dict:
        out = {"skill": self.name, "healthy": self.healthy, "reason": self.reason,
               "sim_seconds": round(self.sim_seconds, 3),
               "wall_seconds": round(self.wall_seconds, 3)}
        if self.parts:  # a learned sub-skill: its runs and the choices it made
            out["parts"] = list(self.parts)
            out["choices"] = {k: v for k, v in self.events}
        return out


# ---- yaw ---------------------------------------------------------------------------------
def wrap_deg(angle: float) -> float:
    """``angle`` (deg) wrapped to [-180, 180)."""
    return float((angle + 180.0) % 360.0 - 180.0)


def yaw_diff(a: float, b: float) -> float:
    """Signed yaw change from ``a`` to ``b`` (deg), wrapped to [-180, 180)."""
    return wrap_deg(b - a)


def state_of_yaw(yaw_deg: float, state_yaws: Mapping[str, float]) -> str:
    """The state whose yaw is nearest to ``yaw_deg`` (experimenter's labelling); "unknown"
    for a non-finite yaw."""
    if not math.isfinite(yaw_deg):
        return "unknown"
    return min(state_yaws, key=lambda s: abs(yaw_diff(state_yaws[s], yaw_deg)))


# ---- the force-measured reward ------------------------------------------------------------
def _check_arm_and_positive(th, where: str, positive: tuple[str, ...]):
    """Check a thresholds' ``arm`` and its ``positive`` fields; returns its error raiser."""
    def bad(field: str, why: str):
        raise ValueError(f"{where}.{field} = {getattr(th, field)!r}: {why}")

    if th.arm not in ARMS:
        bad("arm", f"must be one of {list(ARMS)}")
    for f in positive:
        if not (math.isfinite(getattr(th, f)) and getattr(th, f) > 0):
            bad(f, "must be > 0")
    return bad


@dc.dataclass
class RewardThresholds:
    """When the wrist force says an object is held.

    Held: over the last ``hold_seconds`` of the log the ``arm``'s TCP is at least
    ``min_lift_m`` above where the log starts, and the wrist force magnitude lies between
    ``min_force_N`` and ``max_force_N`` in at least ``min_fraction`` of the samples. Weighing
    uses ``min_force_N`` alone. A load above ``max_force_N`` is no held object (a book weighs
    1.5-12 N): it is the hand jammed against the table or an object lying there.
    """

    arm: str = "right"
    min_force_N: float = 1.5
    max_force_N: float = 25.0
    min_lift_m: float = 0.03
    hold_seconds: float = 1.0
    min_fraction: float = 0.9

    def validate(self, where: str = "reward") -> "RewardThresholds":
        bad = _check_arm_and_positive(self, where, ("min_force_N", "hold_seconds"))
        if not (math.isfinite(self.min_lift_m) and self.min_lift_m >= 0):
            bad("min_lift_m", "must be >= 0")
        if not self.max_force_N > self.min_force_N:
            bad("max_force_N", "must be above min_force_N")
        if not 0.0 < self.min_fraction <= 1.0:
            bad("min_fraction", "must be in (0, 1]")
        return self


@dc.dataclass
class Reward:
    """A complex skill's measured outcome: success, why, and the measurements."""

    success: bool
    reason: str
    details: dict = dc.field(default_factory=dict)


def _arm_log(log: HapticLog, arm: str) -> dict:
    if arm not in log:
        raise ValueError(f"haptic log has no arm '{arm}' (has {sorted(log)})")
    d = log[arm]
    for key in ("t", "F", "P"):
        if key not in d:
            raise ValueError(f"haptic log of arm '{arm}' lacks '{key}'")
    return d


def held_reward(log: HapticLog, th: RewardThresholds) -> Reward:
    """Success when the hand is lifted by ``min_lift_m`` and the wrist reads the load of a
    held object (between ``min_force_N`` and ``max_force_N``) for ``min_fraction`` of the
    last ``hold_seconds``. ``details``: median force (N), lift (m), held fraction. A log
    without the arm or its signals raises ValueError."""
    d = _arm_log(log, th.arm)
    t, F, P = np.asarray(d["t"]), np.asarray(d["F"]), np.asarray(d["P"])
    if len(t) < 2:
        return Reward(False, "empty haptic log",
                      {"median_force_N": 0.0, "lift_m": 0.0, "held_fraction": 0.0})
    window = t >= t[-1] - th.hold_seconds
    force = np.linalg.norm(F[window], axis=1)
    lift = float(np.median(P[window, 2]) - P[0, 2])
    frac = float(np.mean((force > th.min_force_N) & (force < th.max_force_N)))
    med = float(np.median(force))
    details = {"median_force_N": med, "lift_m": lift, "held_fraction": frac}
    if lift < th.min_lift_m:
        return Reward(False, f"hand lifted {lift:.3f} m < {th.min_lift_m}", details)
    if frac < th.min_fraction and med >= th.max_force_N:
        return Reward(False, f"load {med:.0f} N above {th.max_force_N} N: the hand is jammed, "
                             f"not holding an object", details)
    if frac < th.min_fraction:
        return Reward(False, f"load above {th.min_force_N} N in {frac:.0%} of the hold",
                      details)
    return Reward(True, "object held", details)


def is_holding(log: HapticLog, th: RewardThresholds) -> bool:
    """Weighing: does the wrist of ``th.arm`` read a load (median |F| > min_force_N)?"""
    F = np.asarray(_arm_log(log, th.arm)["F"])
    return bool(len(F) and np.median(np.linalg.norm(F, axis=1)) > th.min_force_N)


# ---- the camera- and force-measured placement reward ---------------------------------------
@dc.dataclass
class PlacedThresholds:
    """When an item counts as placed in the box.

    Over the last ``hold_seconds`` of the log the ``arm``'s wrist reads no load (median
    |F| below ``max_force_N``: the hand let go), and the cameras' views when the skill ended
    show the item's centre inside the box's inner footprint (the outline shrunk by
    ``inset_m``) and at least ``below_rim_m`` below the rim.
    """

    arm: str = "right"
    max_force_N: float = 0.3
    hold_seconds: float = 0.5
    inset_m: float = 0.005
    below_rim_m: float = 0.005

    def validate(self, where: str = "reward.placed") -> "PlacedThresholds":
        bad = _check_arm_and_positive(self, where, ("max_force_N", "hold_seconds"))
        for f in ("inset_m", "below_rim_m"):
            if not (math.isfinite(getattr(self, f)) and 0 <= getattr(self, f) <= 0.05):
                bad(f, "must be in [0, 0.05] m")
        return self


def placed_reward(log: HapticLog, views: Mapping[str, list], th: PlacedThresholds,
                  names: tuple[str, str] = ("item", "box")) -> Reward:
    """Success when the wrist is empty at the end of ``log`` and ``views`` (the cameras when
    the skill ended: ``object`` [x, y, z, yaw], ``object_size`` [sx, sy, height] and
    ``object_up`` (cosine of its tilt) of the box, ``item`` [x, y, z, yaw] of the item) show
    the box upright and the item's centre inside its inner footprint and below its rim.
    ``details``: median force (N), the item's offsets in the box frame (m) and its height
    below the rim (m); ``names``: what and where, for the reasons."""
    what, where = names
    d = _arm_log(log, th.arm)
    t, F = np.asarray(d["t"]), np.asarray(d["F"])
    for key in ("object", "object_size", "object_up", "item"):
        if key not in views:
            raise ValueError(f"camera views lack '{key}' (have {sorted(views)})")
    if len(t) < 2:
        return Reward(False, "empty haptic log", {"median_force_N": 0.0})
    med = float(np.median(np.linalg.norm(F[t >= t[-1] - th.hold_seconds], axis=1)))
    bx, by, bz, yaw = (float(v) for v in views["object"])
    sx, sy, height = (float(v) for v in views["object_size"])
    ix, iy, iz = (float(v) for v in views["item"][:3])
    c, s = math.cos(yaw), math.sin(yaw)
    u, v = c * (ix - bx) + s * (iy - by), -s * (ix - bx) + c * (iy - by)
    below = bz + height - iz
    details = {"median_force_N": med, "item_u_m": u, "item_v_m": v, "below_rim_m": below}
    if float(views["object_up"]) < 0.9:
        return Reward(False, f"the {where} is not upright", details)
    if med >= th.max_force_N:
        return Reward(False, f"the wrist still reads {med:.2f} N: the {what} was not let go",
                      details)
    if abs(u) > sx / 2 - th.inset_m or abs(v) > sy / 2 - th.inset_m:
        return Reward(False, f"the {what} is outside the {where} footprint", details)
    if below < th.below_rim_m:
        return Reward(False, f"the {what} is {-below:+.3f} m above the rim: not in the {where}",
                      details)
    return Reward(True, f"{what} in the {where}", details)


def measured_reward(task, run: SkillRun) -> Reward:
    """The task's reward rule (``task.reward.measure``) applied to a complex skill's run;
    a run without the needed measurements, or an unhealthy one, is a failure with a reason."""
    spec = task.reward
    try:
        if spec.measure == "placed_in_box":
            rew = placed_reward(run.log, run.views_after, spec.placed)
        elif spec.measure == "in_bin":
            rew = in_bin_reward(run.log, run.views_after, spec.furniture, spec.placed)
        elif spec.measure == "stands_at_wall":
            rew = stands_at_wall_reward(run.log, run.views_after, spec.furniture, spec.placed,
                                        spec.stand)
        else:
            rew = held_reward(run.log, spec.held)
    except ValueError as e:
        return Reward(False, f"no reward: {e}")
    if not run.healthy:
        return Reward(False, run.reason or "unhealthy run", rew.details)
    return rew


# ---- placements with furniture: a bin, a wall ------------------------------------------------
@dc.dataclass
class FurnitureSpec:
    """Fixed furniture a placement uses (world frame, m): for a bin the centre of its floor
    (``x``, ``y``, ``z``), ``yaw_deg`` and inner ``size`` [sx, sy, rim height]; for a wall
    the plane ``x`` of its robot-facing face (``y`` its centre, ``size`` [0, width, height])."""

    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    yaw_deg: float = 0.0
    size: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])


@dc.dataclass
class StandThresholds:
    """When a released object stands at a wall: the wrist is empty (``placed.max_force_N``
    over ``placed.hold_seconds``), the object's tilt from vertical is at most
    ``max_tilt_deg`` (its covers upright) and its top edge (from the camera's frame of it,
    mid-height on one cover, its outline and tilt) is within ``max_gap_m`` of the wall's
    face, inside the wall's width."""

    max_tilt_deg: float = 35.0
    max_gap_m: float = 0.03

    def validate(self, where: str = "reward.stand") -> "StandThresholds":
        if not 0.0 < self.max_tilt_deg < 90.0:
            raise ValueError(f"{where}.max_tilt_deg = {self.max_tilt_deg!r}: not in (0, 90)")
        if not 0.0 <= self.max_gap_m <= 0.2:
            raise ValueError(f"{where}.max_gap_m = {self.max_gap_m!r}: not in [0, 0.2] m")
        return self


def in_bin_reward(log: HapticLog, views: Mapping[str, list], bin_: FurnitureSpec,
                  th: PlacedThresholds) -> Reward:
    """Success when the wrist is empty and the camera sees the object (``views["object"]``)
    inside the bin's inner footprint below its rim (:func:`placed_reward` with the fixed bin
    as the container and the object as the item)."""
    if "object" not in views:
        raise ValueError(f"camera views lack 'object' (have {sorted(views)})")
    container = {"object": [bin_.x, bin_.y, bin_.z, math.radians(bin_.yaw_deg)],
                 "object_size": list(bin_.size), "object_up": 1.0, "item": views["object"]}
    return placed_reward(log, container, th, ("book", "bin"))


def stands_at_wall_reward(log: HapticLog, views: Mapping[str, list], wall: FurnitureSpec,
                          th: PlacedThresholds, stand: StandThresholds) -> Reward:
    """Success when the wrist is empty and the cameras see the object upright (its covers
    within ``max_tilt_deg`` of vertical: ``|object_up|`` = sin(tilt) small) at the wall."""
    for key in ("object", "object_size", "object_up"):
        if key not in views:
            raise ValueError(f"camera views lack '{key}' (have {sorted(views)})")
    d = _arm_log(log, th.arm)
    t, F = np.asarray(d["t"]), np.asarray(d["F"])
    if len(t) < 2:
        return Reward(False, "empty haptic log", {"median_force_N": 0.0})
    med = float(np.median(np.linalg.norm(F[t >= t[-1] - th.hold_seconds], axis=1)))
    x, y = (float(v) for v in views["object"][:2])
    height, thickness = float(views["object_size"][0]), float(views["object_size"][2])
    up = min(1.0, abs(float(views["object_up"])))
    tilt = math.degrees(math.asin(up))
    # The camera's frame is mid-height on one cover; a book leaning on the wall touches it
    # at its top edge, (height / 2) sin(tilt) nearer the wall than the frame.
    gap = wall.x - x - thickness - height / 2 * up
    details = {"median_force_N": med, "tilt_deg": tilt, "gap_m": gap}
    if med >= th.max_force_N:
        return Reward(False, f"the wrist still reads {med:.2f} N: not let go", details)
    if tilt > stand.max_tilt_deg:
        return Reward(False, f"tilted {tilt:.0f} deg from vertical: it fell", details)
    if not (-0.01 - thickness <= gap <= stand.max_gap_m) or abs(y - wall.y) > wall.size[1] / 2:
        return Reward(False, f"standing {gap:+.3f} m from the wall: not at it", details)
    return Reward(True, "standing at the wall", details)
