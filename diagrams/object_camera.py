"""What a camera gives of an object: its pose up to the object's visible symmetry."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import BasicVector, LeafSystem

from diagrams.pose import yaw_of


def wrap_half_turn(angle: float) -> float:
    """Wrap an angle (rad) into [−π/2, π/2): a rectangle looks the same after a half turn."""
    return float((angle + np.pi / 2) % np.pi - np.pi / 2)


class ObjectCamera(LeafSystem):
    """A top-down camera's estimate of a box-like object: position and yaw modulo 180°.

    It cannot tell the book's binding from its fore-edge (nor head from tail): a rectangle
    looks the same after a half turn, and the cover hides which long edge is the spine.

    Input ports:
        body_poses (abstract): the plant's body poses in world.
    Output ports:
        visible_pose (4): [x, y, z (m) of the object's frame origin, yaw mod π (rad) in
            [−π/2, π/2)].
        visible_size (3): the outline's extent along the body's x, y, z (m), as the camera
            measures it on the object lying flat (constant).
        visible_tilt (1): the angle (deg) between the object's body z axis (a book's cover
            normal) and the world's up: 0 lying on its bottom face, 90 standing on an edge,
            180 upside down (what a depth camera sees of the face's slant).
    """

    def __init__(self, body_index: int, size=(0.0, 0.0, 0.0)):
        super().__init__()
        self._body = int(body_index)
        self._size = np.asarray(size, float)
        self.DeclareAbstractInputPort("body_poses", AbstractValue.Make([RigidTransform()]))
        self.DeclareVectorOutputPort("visible_pose", 4, self._calc)
        self.DeclareVectorOutputPort("visible_size", 3, self._calc_size,
                                     {self.nothing_ticket()})
        self.DeclareVectorOutputPort("visible_tilt", 1, self._calc_tilt)

    def _calc(self, context, output: BasicVector):
        X = self.get_input_port(0).Eval(context)[self._body]
        p = X.translation()
        output.SetFromVector([p[0], p[1], p[2], wrap_half_turn(yaw_of(X))])

    def _calc_size(self, context, output: BasicVector):
        output.SetFromVector(self._size)

    def _calc_tilt(self, context, output: BasicVector):
        X = self.get_input_port(0).Eval(context)[self._body]
        up = float(np.clip(X.rotation().matrix()[2, 2], -1.0, 1.0))
        output.SetFromVector([np.degrees(np.arccos(up))])
