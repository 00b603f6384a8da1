"""The shared vocabulary: the force-measured reward (held_reward) on synthetic haptic logs,
weighing, yaw wrap and the experimenter's state labelling."""

import dataclasses as dc

import numpy as np
import pytest

from tasks.vocabulary import (
    FurnitureSpec,
    PlacedThresholds,
    RewardThresholds,
    StandThresholds,
    held_reward,
    in_bin_reward,
    is_holding,
    placed_reward,
    stands_at_wall_reward,
    state_of_yaw,
    wrap_deg,
)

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
    r = held_reward(log(), TH)
    assert r.success, r.reason
    assert r.details["median_force_N"] == pytest.approx(4.9, abs=1e-6)
    assert r.details["lift_m"] == pytest.approx(0.06, abs=1e-3)
    assert r.details["held_fraction"] == 1.0


def test_not_lifted_fails_even_with_a_load():
    r = held_reward(log(lift=0.01), TH)
    assert not r.success
    assert "lifted" in r.reason


def test_lifted_without_load_fails():
    r = held_reward(log(force=(0.0, 0.0, 0.0)), TH)
    assert not r.success
    assert "load" in r.reason and r.details["held_fraction"] == 0.0


def test_load_must_last_through_the_hold():
    # The load appears only for the last 0.4 s of the 1 s hold window: 40 % < 90 %.
    r = held_reward(log(loaded_from=2.6), TH)
    assert not r.success
    assert r.details["held_fraction"] == pytest.approx(0.4, abs=0.02)


def test_force_direction_does_not_matter():
    # |F| is used: the sensor frame turns with the hand.
    assert held_reward(log(force=(3.0, -2.0, 3.0)), TH).success


def test_a_jammed_hand_is_not_holding():
    # Roll-out 36 of the first paper-scale session: after the grasp had pushed the book along
    # the table, the lifted hand read 242 N (mostly horizontal) while the book lay flat.
    r = held_reward(log(force=(-191.3, -139.2, -46.7)), TH)
    assert not r.success and "jammed" in r.reason
    assert r.details["held_fraction"] == 0.0
    assert r.details["median_force_N"] == pytest.approx(241.2, abs=0.1)
    assert held_reward(log(force=(0, 0, 7.8)), TH).success  # the heaviest book, 0.8 kg


def test_thresholds_come_from_the_scenario():
    assert not held_reward(log(), dc.replace(TH, min_force_N=6.0)).success
    assert not held_reward(log(lift=0.06), dc.replace(TH, min_lift_m=0.08)).success
    assert held_reward(log(force=(0, 0, -1.2)), dc.replace(TH, min_force_N=1.0)).success


def test_empty_log_fails():
    empty = {"right": {k: np.zeros((0, 3)) for k in ("F", "T", "P")} | {"t": np.zeros(0)}}
    r = held_reward(empty, TH)
    assert not r.success and "empty" in r.reason


def test_log_without_the_reward_arm_is_an_error():
    with pytest.raises(ValueError, match="no arm 'right'"):
        held_reward(log(arm="left"), TH)


def test_log_missing_a_series_is_an_error():
    bad = log()
    del bad["right"]["F"]
    with pytest.raises(ValueError, match="lacks 'F'"):
        held_reward(bad, TH)


def test_weighing_reads_the_load_alone():
    assert is_holding(log(), TH)
    assert not is_holding(log(force=(0.0, 0.0, -0.3)), TH)


def test_yaw_wrap_and_state_labelling():
    assert wrap_deg(190.0) == -170.0 and wrap_deg(-180.0) == -180.0
    yaws = {"a": 0.0, "b": 90.0, "c": 180.0, "d": 270.0}
    assert state_of_yaw(-95.0, yaws) == "d" and state_of_yaw(178.0, yaws) == "c"
    assert state_of_yaw(float("nan"), yaws) == "unknown"


@pytest.mark.parametrize("field, value", [("max_force_N", 1.0), ("arm", "middle"),
                                          ("min_fraction", 0.0), ("hold_seconds", 0.0)])
def test_thresholds_validation_names_the_field(field, value):
    with pytest.raises(ValueError, match=f"reward.{field}"):
        dc.replace(TH, **{field: value}).validate()


# ---- the placed-in-box reward ---------------------------------------------------------------
def _placed_log(force_N: float) -> dict:
    t = np.linspace(0.0, 0.8, 81)
    F = np.tile([0.0, 0.0, force_N], (81, 1))
    return {"right": {"t": t, "F": F, "T": np.zeros((81, 3)), "P": np.zeros((81, 3))}}


def _views(item_xyz, yaw=0.0, up=1.0):
    # a 12 x 18 x 4.5 cm box on a table at z = 0.75, centred at (0.58, 0)
    return {"object": [0.58, 0.0, 0.75, yaw], "object_size": [0.12, 0.18, 0.045],
            "object_up": up, "item": [*item_xyz, 0.0]}


def test_placed_reward_scripted_success_and_failures():
    th = PlacedThresholds()
    ok = placed_reward(_placed_log(0.02), _views([0.60, 0.05, 0.775]), th)
    assert ok.success and ok.details["below_rim_m"] == pytest.approx(0.02)
    # on the lid (above the rim), beside the box, still in the hand, box upside down
    on_lid = placed_reward(_placed_log(0.02), _views([0.58, 0.0, 0.815]), th)
    assert not on_lid.success and "above the rim" in on_lid.reason
    beside = placed_reward(_placed_log(0.02), _views([0.58, 0.12, 0.767]), th)
    assert not beside.success and "outside" in beside.reason
    held = placed_reward(_placed_log(0.98), _views([0.58, 0.0, 0.775]), th)
    assert not held.success and "not let go" in held.reason
    tipped = placed_reward(_placed_log(0.02), _views([0.58, 0.0, 0.775], up=-1.0), th)
    assert not tipped.success and "upright" in tipped.reason


def test_placed_reward_uses_the_box_frame_yaw():
    th = PlacedThresholds()
    # 7 cm along world y is inside the 18 cm side at yaw 0, outside the 12 cm side at 90 deg
    assert placed_reward(_placed_log(0.0), _views([0.58, 0.07, 0.775]), th).success
    turned = placed_reward(_placed_log(0.0), _views([0.58, 0.07, 0.775], yaw=np.pi / 2), th)
    assert not turned.success and turned.details["item_u_m"] == pytest.approx(0.07)


def test_placed_reward_needs_the_camera_views():
    with pytest.raises(ValueError, match="item"):
        placed_reward(_placed_log(0.0), {"object": [0, 0, 0, 0], "object_size": [1, 1, 1],
                                         "object_up": 1.0}, PlacedThresholds())


# ---- placements at fixed furniture ----------------------------------------------------------
BIN = FurnitureSpec(x=0.5, y=-0.45, z=0.755, size=[0.34, 0.30, 0.15])
WALL = FurnitureSpec(x=0.95, y=0.0, z=0.75, size=[0.0, 0.6, 0.3])


def test_in_bin_reward_scripted():
    th = PlacedThresholds(max_force_N=0.5, inset_m=0.0, below_rim_m=0.0)
    inside = {"object": [0.55, -0.40, 0.80, 0.3]}
    assert in_bin_reward(_placed_log(0.1), inside, BIN, th).success
    beside = in_bin_reward(_placed_log(0.1), {"object": [0.55, -0.05, 0.76, 0.0]}, BIN, th)
    assert not beside.success and "outside" in beside.reason
    still = in_bin_reward(_placed_log(4.0), inside, BIN, th)
    assert not still.success and "not let go" in still.reason


def test_stands_at_wall_reward_scripted():
    th, stand = PlacedThresholds(max_force_N=0.5), StandThresholds()
    size = [0.17, 0.24, 0.03]
    upright = {"object": [0.92, 0.05, 0.83, 0.0], "object_size": size, "object_up": 0.1}
    ok = stands_at_wall_reward(_placed_log(0.1), upright, WALL, th, stand)
    assert ok.success and ok.details["tilt_deg"] == pytest.approx(5.74, abs=0.01)
    fell = dict(upright, object_up=0.95)
    bad = stands_at_wall_reward(_placed_log(0.1), fell, WALL, th, stand)
    assert not bad.success and "fell" in bad.reason
    away = dict(upright, object=[0.70, 0.05, 0.83, 0.0])
    bad = stands_at_wall_reward(_placed_log(0.1), away, WALL, th, stand)
    assert not bad.success and "from the wall" in bad.reason
