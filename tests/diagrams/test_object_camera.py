"""ObjectCamera on its own: the face's slant (visible_tilt) from a body pose."""

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw

from diagrams.object_camera import ObjectCamera


@pytest.mark.parametrize("rpy_deg, tilt", [
    ((0, 0, 37), 0.0),      # lying on its bottom face, any yaw
    ((0, -65, 0), 65.0),    # tilted up on an edge
    ((0, -90, 20), 90.0),   # standing on an edge
    ((-100, 0, 90), 100.0),  # past vertical
    ((180, 0, 0), 180.0),   # upside down
])
def test_visible_tilt_is_the_faces_slant_from_level(rpy_deg, tilt):
    cam = ObjectCamera(body_index=1, size=(0.17, 0.24, 0.03))
    ctx = cam.CreateDefaultContext()
    X = RigidTransform(RollPitchYaw(np.deg2rad(rpy_deg)), [0.6, 0.0, 0.8])
    cam.get_input_port(0).FixValue(ctx, AbstractValue.Make([RigidTransform(), X]))
    assert cam.GetOutputPort("visible_tilt").Eval(ctx)[0] == pytest.approx(tilt, abs=1e-6)
    np.testing.assert_allclose(cam.GetOutputPort("visible_size").Eval(ctx), [0.17, 0.24, 0.03])


@pytest.mark.parametrize("pitch_deg", [0.0, 45.0, 80.0, 89.9, 90.0, 100.0])
def test_visible_yaw_survives_standing_the_book_up(pitch_deg):
    # Turning about its own y axis (tipped onto its far edge), the book keeps its yaw: a
    # top-down camera still sees the same heading of its outline, also when standing.
    cam = ObjectCamera(body_index=1, size=(0.17, 0.24, 0.03))
    ctx = cam.CreateDefaultContext()
    X = RigidTransform(RollPitchYaw(np.deg2rad([0.0, pitch_deg, 20.0])), [0.6, 0.0, 0.8])
    cam.get_input_port(0).FixValue(ctx, AbstractValue.Make([RigidTransform(), X]))
    seen = cam.GetOutputPort("visible_pose").Eval(ctx)
    assert np.rad2deg(seen[3]) == pytest.approx(20.0, abs=1e-6)
    np.testing.assert_allclose(seen[:3], [0.6, 0.0, 0.8])
