"""Reward and weighing measured from the wrist force (never looked up).

The paper: "the reward was estimated automatically by measuring the force on the
end-effector". A complex skill succeeded when, at its end, the hand is lifted and the wrist
reads a load for a while (see :class:`diagrams.scenario.RewardThresholds`).
"""

import dataclasses as dc

import numpy as np

from diagrams.scenario import RewardThresholds


@dc.dataclass
class RewardReport:
    success: bool
    median_force_N: float
    lift_m: float
    held_fraction: float
    reason: str


def _arm_log(log: dict, arm: str) -> dict:
    if arm not in log:
        raise ValueError(f"haptic log has no arm '{arm}' (has {sorted(log)})")
    d = log[arm]
    for key in ("t", "F", "P"):
        if key not in d:
            raise ValueError(f"haptic log of arm '{arm}' lacks '{key}'")
    return d


def grasp_reward(log: dict, th: RewardThresholds) -> RewardReport:
    """Success when the hand is lifted by ``min_lift_m`` and the wrist reads a load of a held
    object (between ``min_force_N`` and ``max_force_N``)."""
    d = _arm_log(log, th.arm)
    t, F, P = np.asarray(d["t"]), np.asarray(d["F"]), np.asarray(d["P"])
    if len(t) < 2:
        return RewardReport(False, 0.0, 0.0, 0.0, "empty haptic log")
    window = t >= t[-1] - th.hold_seconds
    force = np.linalg.norm(F[window], axis=1)
    lift = float(np.median(P[window, 2]) - P[0, 2])
    frac = float(np.mean((force > th.min_force_N) & (force < th.max_force_N)))
    med = float(np.median(force))
    if lift < th.min_lift_m:
        return RewardReport(False, med, lift, frac, f"hand lifted {lift:.3f} m < {th.min_lift_m}")
    if frac < th.min_fraction and med >= th.max_force_N:
        return RewardReport(False, med, lift, frac,
                            f"load {med:.0f} N above {th.max_force_N} N: the hand is jammed, "
                            f"not holding an object")
    if frac < th.min_fraction:
        return RewardReport(False, med, lift, frac,
                            f"load above {th.min_force_N} N in {frac:.0%} of the hold")
    return RewardReport(True, med, lift, frac, "object held")


def is_holding(log: dict, th: RewardThresholds) -> bool:
    """Weighing: does the wrist of ``th.arm`` read a load (median |F| > min_force_N)?"""
    d = _arm_log(log, th.arm)
    F = np.asarray(d["F"])
    return bool(len(F) and np.median(np.linalg.norm(F, axis=1)) > th.min_force_N)
