"""The force-measured reward (skills.reward.grasp_reward) on synthetic haptic logs."""

import dataclasses as dc

import numpy as np
import pytest

from diagrams.scenario import RewardThresholds
from skills.reward import grasp_reward

RATE = 100.0


def log(lift=0.06, force=(0.0, 0.0, -4.9), seconds=3.0, loaded_from=0.0, arm="right"):
    """A log of ``seconds``: the hand rises by ``lift`` over the first half, then holds.

    The wrist reads ``force`` from ``loaded_from`` s on (zero before).
    """
    t = np.arange(0.0, seconds, 1.0 / RATE)
    z = 0.80 + lift * np.clip(t / (seconds / 2), 0.0, 1.0)
    P = np.column_stack([np.full_like(t, 0.5), np.zeros_like(t), z])
    F = np.where((t >= loaded_from)[:, None], np.asarray(force, float), 0.0)
    return {arm: {"t": t, "F": F, "T": np.zeros_like(F), "P": P}}


TH = RewardThresholds()


def test_held_book_is_a_success():
    r = grasp_reward(log(), TH)
    assert r.success, r.reason
    assert r.median_force_N == pytest.approx(4.9, abs=1e-6)
    assert r.lift_m == pytest.approx(0.06, abs=1e-3)
    assert r.held_fraction == 1.0


def test_not_lifted_fails_even_with_a_load():
    r = grasp_reward(log(lift=0.01), TH)
    assert not r.success
    assert "lifted" in r.reason


def test_lifted_without_load_fails():
    r = grasp_reward(log(force=(0.0, 0.0, 0.0)), TH)
    assert not r.success
    assert "load" in r.reason and r.held_fraction == 0.0


def test_load_must_last_through_the_hold():
    # The load appears only for the last 0.4 s of the 1 s hold window: 40 % < 90 %.
    r = grasp_reward(log(loaded_from=2.6), TH)
    assert not r.success
    assert r.held_fraction == pytest.approx(0.4, abs=0.02)


def test_force_direction_does_not_matter():
    # |F| is used: the sensor frame turns with the hand.
    assert grasp_reward(log(force=(3.0, -2.0, 3.0)), TH).success


def test_a_jammed_hand_is_not_holding():
    # Roll-out 36 of the first paper-scale session: after the grasp had pushed the book along
    # the table, the lifted hand read 242 N (mostly horizontal) while the book lay flat.
    r = grasp_reward(log(force=(-191.3, -139.2, -46.7)), TH)
    assert not r.success and "jammed" in r.reason
    assert r.held_fraction == 0.0 and r.median_force_N == pytest.approx(241.2, abs=0.1)
    assert grasp_reward(log(force=(0, 0, 7.8)), TH).success  # the heaviest book, 0.8 kg


def test_thresholds_come_from_the_scenario():
    assert not grasp_reward(log(), dc.replace(TH, min_force_N=6.0)).success
    assert not grasp_reward(log(lift=0.06), dc.replace(TH, min_lift_m=0.08)).success
    assert grasp_reward(log(force=(0, 0, -1.2)), dc.replace(TH, min_force_N=1.0)).success


def test_empty_log_fails():
    empty = {"right": {k: np.zeros((0, 3)) for k in ("F", "T", "P")} | {"t": np.zeros(0)}}
    r = grasp_reward(empty, TH)
    assert not r.success and "empty" in r.reason


def test_log_without_the_reward_arm_is_an_error():
    with pytest.raises(ValueError, match="no arm 'right'"):
        grasp_reward(log(arm="left"), TH)


def test_log_missing_a_series_is_an_error():
    bad = log()
    del bad["right"]["F"]
    with pytest.raises(ValueError, match="lacks 'F'"):
        grasp_reward(bad, TH)
