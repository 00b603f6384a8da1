"""The supervisor's hands and the experimenter's eyes on a :class:`~skills.world.World`.

:func:`prepare_state` puts the task's object down in a perceptual state (the book with a
state's yaw; the box with its lid on or put aside, and the item at its spot).
:func:`observed_state` labels what is on the table now (the experimenter's ground truth,
stored for evaluation; never shown to a skill or the learner).
"""

from __future__ import annotations

import numpy as np
from pydrake.math import RigidTransform

from tasks.vocabulary import state_of_yaw

LID_ON_XY_M = 0.01  # the lid counts as on when its centre is this close to the box's...
LID_ON_Z_M = 0.005  # ...and it rests this close to its seat


def prepare_state(world, task, state: str, x: float, y: float, yaw_deg: float) -> None:
    """The object at (x, y) with ``yaw_deg``, flat and at rest, in ``state`` of ``task``."""
    kind, spec = world.kind, task.state(state)
    X_WO = world.on_table(x, y, yaw_deg)
    poses = {kind.body: X_WO}
    p = world.object_params
    if kind.lid:
        if spec.lid == "on":
            poses[kind.lid] = X_WO @ RigidTransform([0.0, 0.0, p.lid_set_z()])
        else:
            ax, ay = task.world.aside
            poses[kind.lid] = world.on_table(ax, ay, 0.0, p.lid_aside_z())
    if kind.item:
        ix, iy = task.world.item
        poses[kind.item] = world.on_table(ix, iy, 0.0, p.item_set_z())
    world.set_body_poses(poses)


def lid_on(world) -> bool:
    """Experimenter: does the lid sit on the box (centred on it, resting on its walls)?"""
    kind = world.kind
    X_OL = world.object_pose().inverse() @ world.body_pose(kind.lid)
    d = X_OL.translation()
    return bool(np.hypot(d[0], d[1]) < LID_ON_XY_M
                and abs(d[2] - world.object_params.lid_rest_z()) < LID_ON_Z_M)


def observed_state(world, task) -> str:
    """The experimenter's label of the object now: for the book the state whose yaw is
    nearest; for the box ``closed``/``open`` by where the lid is (the task's state whose
    ``lid`` is on/off), ``tipped`` when the box does not stand upright."""
    kind = world.kind
    if not kind.lid:
        return state_of_yaw(world.object_yaw_deg(), task.state_yaws())
    if world.object_pose().rotation().matrix()[2, 2] < 0.9:
        return "tipped"
    want = "on" if lid_on(world) else "off"
    for s in task.states:
        if s.lid == want:
            return s.name
    return f"lid {want}"
