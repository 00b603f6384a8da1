"""A diverging simulation makes the skill run unhealthy with a reason (no exception), and
the world refuses further skills instead of simulating garbage."""

import numpy as np
from pydrake.multibody.math import SpatialVelocity

from skills.library import get_skill
from skills.world import World


def test_diverged_world_reports_a_reason(default_scenario):
    world = World(default_scenario)
    book = world.plant.GetBodyByName("book")
    # a book flung at 1 km/s: the state leaves any physical range within one step
    world.plant.SetFreeBodySpatialVelocity(
        world._plant_ctx, book, SpatialVelocity(np.zeros(3), np.array([1000.0, 0, 0])))
    res = get_skill("nothing").run(world)
    assert not res.healthy and "diverged" in res.reason
    again = get_skill("slide").run(world)
    assert not again.healthy and again.reason.startswith("world unhealthy")
    assert again.log == {}
