"""Reading a learned ECM: the dominant sensing action, the learned state -> preparation
mapping, and the success curve over roll-outs."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from learning.ecm import ECM


def dominant_sensing(ecm: ECM) -> str:
    """The sensing action the root most probably hops to."""
    probs = ecm.probabilities()
    return max(probs, key=probs.__getitem__)


def not_holding(ecm: ECM) -> bool | None:
    """The weighing result to read a learned policy with: a skill that requires a grasp is
    read for an object not yet held (held, it runs directly); others take none."""
    return False if ecm.requires_grasp else None


def learned_mapping(ecm: ECM, sensing: str | None = None) -> dict[str, str | None]:
    """Each state of ``sensing`` (default: the dominant one) -> most probable preparation
    (None while all its preparations are equally likely: a state not learned yet; a single
    eligible preparation is the mapping)."""
    sensing = sensing or dominant_sensing(ecm)
    out: dict[str, str | None] = {}
    for s in ecm.states(sensing):
        p = ecm.probabilities(sensing, s, holding=not_holding(ecm))
        out[s] = ecm.best_preparatory(sensing, s, holding=not_holding(ecm)) \
            if len(p) == 1 or max(p.values()) > min(p.values()) \
            else None
    return out


def success_curve(successes: Sequence[bool], window: int = 20) -> list[float]:
    """Success rate over the last ``window`` roll-outs (fewer at the start)."""
    s = np.asarray(successes, float)
    c = np.concatenate([[0.0], np.cumsum(s)])
    idx = np.arange(1, s.size + 1)
    lo = np.maximum(0, idx - window)
    return [float(v) for v in (c[idx] - c[lo]) / (idx - lo)]
