"""The placements on top of the tabletop grasp, scored by the tasks' measured rewards (the
camera's view of the book and the empty wrist), and the tasks' furniture where the scene
puts it."""

import numpy as np
import pytest
from pydrake.multibody.parsing import LoadModelDirectives

import models
from diagrams.scenario import load_scenario
from skills.library import get_skill
from skills.sampling import nominal_draw, placed_scenario
from skills.world import World
from tasks import load_task
from tasks.vocabulary import measured_reward


def _weld(name: str) -> np.ndarray:
    path = models.scene_path("bimanual_table_placements")
    for d in LoadModelDirectives(str(path)).directives:
        if d.add_weld and d.add_weld.child.startswith(f"{name}::"):
            return np.asarray(d.add_weld.X_PC.translation)
    raise AssertionError(f"no weld of {name} in the scene")


def test_task_furniture_is_where_the_scene_welds_it():
    wall, bin_ = load_task("lean_against_wall"), load_task("drop_into_box")
    assert np.allclose(_weld("wall")[:2], [wall.reward.furniture.x, wall.reward.furniture.y])
    assert np.allclose(_weld("bin")[:2], [bin_.reward.furniture.x, bin_.reward.furniture.y])
    assert bin_.reward.furniture.z == pytest.approx(_weld("bin")[2] + 0.01)  # floor board


@pytest.mark.parametrize("name", ["drop_into_box", "lean_against_wall"])
def test_placement_after_the_tabletop_grasp_is_measured_a_success(name):
    task = load_task(name)
    draw = nominal_draw(task)
    world = World(placed_scenario(load_scenario(), task, draw, "binding"), draw.params)
    grasp = get_skill("book_grasp").run(world)
    assert measured_reward(load_task("book_grasp"), grasp).success
    run = get_skill(name).run(world)
    rew = measured_reward(task, run)
    assert rew.success, rew.reason
    assert rew.details["median_force_N"] < 0.5  # let go


def test_placement_without_a_held_book_fails():
    task = load_task("drop_into_box")
    draw = nominal_draw(task)
    world = World(placed_scenario(load_scenario(), task, draw, "binding"), draw.params)
    rew = measured_reward(task, get_skill("drop_into_box").run(world))
    assert not rew.success and "outside" in rew.reason  # the book still on the table
