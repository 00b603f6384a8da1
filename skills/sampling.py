"""Randomised objects with placement noise, drawn from a task's world (seeded)."""

import dataclasses as dc

import numpy as np


@dc.dataclass
class ObjectDraw:
    """One randomised object (``models.book.BookParams``, ``models.box.BoxParams``) and
    where it is put (offsets from the nominal placement)."""

    params: object
    dx: float
    dy: float
    dyaw_deg: float


def draw_object(rng: np.random.Generator, task) -> ObjectDraw:
    """An object from the task's ranges with its placement noise (uniform ±noise): the
    object's parameters first, then (dx, dy), then the yaw offset — one stream, in this
    order (for the book exactly the draws of the earlier book-only sampler)."""
    from models.objects import object_kind

    params = object_kind(task.world.object).sample(rng, task.object_ranges())
    p = task.world.placement
    dx, dy = rng.uniform(-p.position_noise_m, p.position_noise_m, 2)
    dyaw = rng.uniform(-p.yaw_noise_deg, p.yaw_noise_deg)
    return ObjectDraw(params, float(dx), float(dy), float(dyaw))


def nominal_draw(task) -> ObjectDraw:
    """The task's object with default parameters and no placement noise."""
    from models.objects import object_kind

    return ObjectDraw(object_kind(task.world.object).params(), 0.0, 0.0, 0.0)


def placed_scenario(scenario, task, draw: ObjectDraw, state: str):
    """``scenario`` with the object at the task's placement plus ``draw``'s offsets, in
    ``state`` (its yaw plus the draw's yaw offset), the item at the task's spot, and the
    task's scene if it names one."""
    p, item = task.world.placement, task.world.item
    if task.world.scene:  # the task's own scene (e.g. with its furniture)
        from pydrake.multibody.parsing import LoadModelDirectives

        import models

        path = models.scene_path(task.world.scene)
        scenario = dc.replace(scenario, directives=LoadModelDirectives(str(path)).directives)
    return dc.replace(
        scenario,
        object_placement=dc.replace(scenario.object_placement, x=p.x + draw.dx,
                                    y=p.y + draw.dy,
                                    yaw_deg=task.state(state).yaw_deg + draw.dyaw_deg),
        item_placement=dc.replace(scenario.item_placement, x=item[0], y=item[1]))
