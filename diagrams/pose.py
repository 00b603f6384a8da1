"""Pose vectors [qw, qx, qy, qz, x, y, z] used on the station's ports."""

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix


def pose_to_vector(X: RigidTransform) -> np.ndarray:
    """RigidTransform → [qw, qx, qy, qz, x, y, z]."""
    return np.concatenate([X.rotation().ToQuaternion().wxyz(), X.translation()])


def vector_to_pose(v) -> RigidTransform:
    """[qw, qx, qy, qz, x, y, z] → RigidTransform (the quaternion is normalised)."""
    v = np.asarray(v, float)
    q = v[:4] / np.linalg.norm(v[:4])
    return RigidTransform(Quaternion(q), v[4:7])


def pose_vector(xyz, rpy) -> np.ndarray:
    """Pose vector from a position (m) and roll-pitch-yaw angles (rad)."""
    return pose_to_vector(RigidTransform(RollPitchYaw(rpy), np.asarray(xyz, float)))


def rotation_error(R_d: np.ndarray, R: np.ndarray) -> np.ndarray:
    """Rotation vector (axis·angle, world axes) that turns R into R_d."""
    aa = RotationMatrix(R_d @ R.T).ToAngleAxis()
    return aa.axis() * aa.angle()


def yaw_of(X: RigidTransform) -> float:
    """Heading (rad) of a body's x axis projected on the horizontal plane; when the x axis
    is steeper than the y axis (e.g. a book stood up on its spine or fore-edge, whose x axis
    points up or down), the heading of the y axis minus 90°, so that the yaw stays what it
    was while the body turns about its y axis (and a top-down camera still sees it)."""
    R = X.rotation().matrix()
    x, y = R[:, 0], R[:, 1]
    if np.hypot(x[0], x[1]) < np.hypot(y[0], y[1]):
        return float(np.arctan2(-y[0], y[1]))  # y's heading - 90°, in [-π, π]
    return float(np.arctan2(x[1], x[0]))
