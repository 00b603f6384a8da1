"""SkillDriver targets in each reference frame (no simulation: the goal computation)."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from diagrams.pose import pose_to_vector, vector_to_pose
from skills.driver import SkillDriver, outline_in_object_frame, robot_aligned_yaw
from skills.phases import ArmTarget

START = RigidTransform(RollPitchYaw(0, np.pi, 0.3), [0.5, 0.1, 0.9])


def goal(frame: str, xyz, object_yaw_deg: float) -> RigidTransform:
    driver = SkillDriver(["right"], np.full(6, 100.0))
    m = driver.idle_memory({"right": pose_to_vector(START)})
    m.object = np.array([0.58, 0.0, 0.75, np.deg2rad(object_yaw_deg)])
    return vector_to_pose(driver._goal(ArmTarget(xyz=list(xyz), frame=frame), m, "right"))


def test_start_frame_offsets_are_world_axes_and_keep_the_orientation():
    X = goal("start", [0.1, 0, 0], 30.0)
    np.testing.assert_allclose(X.translation(), [0.6, 0.1, 0.9], atol=1e-12)
    assert X.rotation().IsNearlyEqualTo(START.rotation(), 1e-12)


@pytest.mark.parametrize("yaw", [4.0, -7.0, 94.0, 184.0])
def test_start_object_offsets_follow_the_books_edges(yaw):
    """Offsets turn with the camera's yaw reduced modulo 90° (4°, 94°, 184° all give 4°)."""
    X = goal("start_object", [0.1, 0, 0.02], yaw)
    a = np.deg2rad((yaw + 45.0) % 90.0 - 45.0)
    np.testing.assert_allclose(X.translation(),
                               [0.5 + 0.1 * np.cos(a), 0.1 + 0.1 * np.sin(a), 0.92], atol=1e-12)
    assert X.rotation().IsNearlyEqualTo(START.rotation(), 1e-12)


def test_object_frame_points_the_hand_down_over_the_book():
    X = goal("object", [0, 0, 0.1], 0.0)
    np.testing.assert_allclose(X.translation(), [0.58, 0.0, 0.85], atol=1e-12)
    np.testing.assert_allclose(X.rotation().matrix()[:, 2], [0, 0, -1], atol=1e-12)


@pytest.mark.parametrize("camera_yaw_deg, swapped", [(3.0, False), (-40.0, False),
                                                     (60.0, True), (-80.0, True)])
def test_outline_extents_follow_the_object_frame(camera_yaw_deg, swapped):
    """The camera's body outline (x 0.2, y 0.3) along the skills' object frame: a frame turned
    by ±90° from the body swaps the x and y extents."""
    size = outline_in_object_frame([0.2, 0.3, 0.04], np.deg2rad(camera_yaw_deg))
    np.testing.assert_allclose(size, [0.3, 0.2, 0.04] if swapped else [0.2, 0.3, 0.04])


@pytest.mark.parametrize("yaw", [0.0, 10.0, 95.0])
def test_anchor_shifts_the_object_frame_to_the_outline(yaw):
    """anchor [0, 1, 0] puts the origin at the middle of the +y edge; [-1, 0, 2] on top of
    the robot-facing edge (the frame's origin is on the bottom face); offsets and orientation
    are then those of the object frame."""
    driver = SkillDriver(["right"], np.full(6, 100.0))
    m = driver.idle_memory({"right": pose_to_vector(START)})
    m.object = np.array([0.58, 0.0, 0.75, np.deg2rad(yaw)])
    m.object_size = outline_in_object_frame([0.16, 0.24, 0.03], m.object[3])
    a = robot_aligned_yaw(np.deg2rad(yaw))
    ex, ey = np.array([np.cos(a), np.sin(a), 0]), np.array([-np.sin(a), np.cos(a), 0])
    half = 0.5 * m.object_size
    for anchor, xyz, expected in [
        ([0, 1, 0], [0, 0.02, 0.05], [0.58, 0, 0.75] + (half[1] + 0.02) * ey + [0, 0, 0.05]),
        ([-1, 0, 2], [0, 0, 0], [0.58, 0, 0.75] - half[0] * ex + [0, 0, 2 * half[2]]),
    ]:
        X = vector_to_pose(driver._goal(ArmTarget(xyz=xyz, anchor=anchor), m, "right"))
        np.testing.assert_allclose(X.translation(), expected, atol=1e-12)
        np.testing.assert_allclose(X.rotation().matrix()[:, 2], [0, 0, -1], atol=1e-12)
    # books of either outline: the +y edge is at half the extent the frame sees along y
    assert half[1] == pytest.approx(0.12 if yaw < 45 else 0.08)


@pytest.mark.parametrize("yaw", [0.0, 95.0])
def test_anchor_in_start_object_adds_half_extents_to_the_offset(yaw):
    """start_object with anchor [0, 0.5, 0]: the offset grows by a quarter of the outline's
    extent along the object frame's y (whichever body axis that is)."""
    driver = SkillDriver(["right"], np.full(6, 100.0))
    m = driver.idle_memory({"right": pose_to_vector(START)})
    m.object = np.array([0.58, 0.0, 0.75, np.deg2rad(yaw)])
    m.object_size = outline_in_object_frame([0.16, 0.24, 0.03], m.object[3])
    a = robot_aligned_yaw(np.deg2rad(yaw))
    ey = np.array([-np.sin(a), np.cos(a), 0])
    X = vector_to_pose(driver._goal(
        ArmTarget(xyz=[0, 0.01, 0.02], anchor=[0, 0.5, 0], frame="start_object"), m, "right"))
    extent_y = 0.24 if yaw < 45 else 0.16
    np.testing.assert_allclose(X.translation(), START.translation() + (0.01 + extent_y / 4) * ey
                               + [0, 0, 0.02], atol=1e-12)
    assert X.rotation().IsNearlyEqualTo(START.rotation(), 1e-12)


@pytest.mark.parametrize("yaw", [0.0, 95.0])
@pytest.mark.parametrize("frame", ["start_object", "object"])
def test_offsets_grow_with_the_outlines_depth_and_thickness(yaw, frame):
    """per_depth [0.5, 0, 0.25] and per_thickness [1, 0, 0]: half the depth (the extent along
    the frame's x, whichever body axis that is) plus one thickness in, a quarter depth up."""
    driver = SkillDriver(["right"], np.full(6, 100.0))
    m = driver.idle_memory({"right": pose_to_vector(START)})
    m.object = np.array([0.58, 0.0, 0.75, np.deg2rad(yaw)])
    m.object_size = outline_in_object_frame([0.16, 0.24, 0.03], m.object[3])
    a = robot_aligned_yaw(np.deg2rad(yaw))
    ex = np.array([np.cos(a), np.sin(a), 0])
    depth = 0.16 if yaw < 45 else 0.24
    X = vector_to_pose(driver._goal(ArmTarget(
        xyz=[0.01, 0, 0], per_depth=[0.5, 0, 0.25], per_thickness=[1, 0, 0], frame=frame),
        m, "right"))
    origin = START.translation() if frame == "start_object" else np.array([0.58, 0, 0.75])
    np.testing.assert_allclose(X.translation(), origin + (0.01 + depth / 2 + 0.03) * ex
                               + [0, 0, depth / 4], atol=1e-12)
