"""Physics of the sensing skills on a fixed (nominal) book."""

import dataclasses as dc

import numpy as np
import pytest

from diagrams.scenario import load_scenario
from models.book import BookParams
from skills.haptics import object_frame_log
from skills.library import get_skill
from skills.world import World
from tasks import load_task
from tasks.vocabulary import is_holding

HELD = load_task("book_grasp").reward.held


def world_at(yaw: float) -> World:
    s = load_scenario()
    s.object_placement = dc.replace(s.object_placement, yaw_deg=yaw)
    return World(s, BookParams())


def run(name: str, yaw: float):
    w = world_at(yaw)
    y0 = w.object_yaw_deg()
    res = get_skill(name).run(w)
    assert res.healthy, res.reason
    drift = abs((w.object_yaw_deg() - y0 + 180) % 360 - 180)
    return res, drift


@pytest.fixture(scope="module")
def slides():
    return {yaw: run("slide", yaw) for yaw in (0.0, 180.0)}


def test_slide_leaves_the_book(slides):
    for _, drift in slides.values():
        assert drift < 2.0


def test_slide_tells_spine_from_covers(slides):
    """The spine's curve pushes the fingertip up; the top cover's board edge pushes it down.

    The hand points down, so the sensor's z is world −z: up on the finger = negative F_z.
    """
    fz = {yaw: float(np.median(res.log["right"]["F"][:, 2])) for yaw, (res, _) in slides.items()}
    assert fz[0.0] < -0.2, fz
    assert fz[180.0] > 0.15, fz
    assert fz[180.0] - fz[0.0] > 0.4


def test_poke_presses_cover_without_moving_book():
    res, drift = run("poke", 90.0)
    assert drift < 1.0
    fz = np.median(res.log["right"]["F"][-20:, 2])
    assert fz == pytest.approx(-3.0, abs=0.5)  # 3 N down, reaction up = −sensor z


def test_press_measures_the_extent_across():
    """Long vs short edge across, but the same reading for head and tail towards the robot."""
    ext = {}
    for yaw in (0.0, 90.0, 270.0):
        res, drift = run("press", yaw)
        assert drift < 2.0
        log = object_frame_log(res.log, res.object_pose)
        ext[yaw] = float(np.median(log["left"]["P"][:, 1] - log["right"]["P"][:, 1]))
    b = BookParams()
    # Across the width one tip meets the spine's round (the boards end at its axis), which
    # the 12 mm tip sphere touches a few mm inside the width: the width reads 5 +- 3 mm short.
    assert ext[0.0] - ext[90.0] == pytest.approx(b.length - b.width + 0.005, abs=0.003)
    assert ext[90.0] == pytest.approx(ext[270.0], abs=0.0015)


def test_weigh_empty_hand_not_holding():
    w = world_at(0.0)
    res = get_skill("weigh").run(w)
    assert res.healthy
    assert not is_holding(res.log, HELD)


def test_weigh_reads_a_held_object(tmp_path):
    """A 0.6 kg mass welded into the right hand is 'held'; weighing sees it."""
    from pydrake.common.schema import Transform
    from pydrake.multibody.parsing import AddModel, AddWeld, LoadModelDirectives, ModelDirective

    import models

    s = load_scenario()
    path = tmp_path / "mass.sdf"
    path.write_text(
        '<?xml version="1.0"?><sdf version="1.9"><model name="m"><link name="m">'
        "<inertial><mass>0.6</mass><inertia><ixx>1e-4</ixx><iyy>1e-4</iyy><izz>1e-4</izz>"
        "<ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial></link></model></sdf>")
    extra = [ModelDirective(add_model=AddModel(name="m", file=f"file://{path}")),
             ModelDirective(add_weld=AddWeld(parent="right_hand::sdh_grasp", child="m::m",
                                             X_PC=Transform()))]
    s.directives = list(LoadModelDirectives(str(models.scene_path())).directives) + extra
    w = World(s, BookParams())
    res = get_skill("weigh").run(w)
    assert is_holding(res.log, HELD)
    assert np.median(np.linalg.norm(res.log["right"]["F"], axis=1)) == pytest.approx(
        0.6 * 9.81, rel=0.1)
