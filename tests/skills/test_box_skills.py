"""Physics of the book's skills on the nominal box, and the box task's complex skill.

Outcomes are measured (wrist forces, the cameras' views, the experimenter's look at the lid),
never looked up: poke meets the lid early, goes deep into the open box; place_in_box puts the
bar into the open box and leaves it on the lid of a closed one; flip takes the lid off.
"""

import numpy as np
import pytest

from diagrams.scenario import load_scenario
from models.box import BoxParams
from skills.haptics import object_frame_log
from skills.library import get_skill
from skills.sampling import nominal_draw, placed_scenario
from skills.setup import lid_on, observed_state, prepare_state
from skills.world import World
from tasks import load_task
from tasks.vocabulary import measured_reward

TASK = load_task("box_place")


def box_world(state: str) -> World:
    draw = nominal_draw(TASK)
    s = placed_scenario(load_scenario(), TASK, draw, state)
    w = World(s, draw.params)
    p = s.object_placement
    prepare_state(w, TASK, state, p.x, p.y, p.yaw_deg)
    assert observed_state(w, TASK) == state
    return w


def test_supervisor_puts_the_lid_on_or_aside():
    closed, opened = box_world("closed"), box_world("open")
    assert lid_on(closed) and not lid_on(opened)
    lid = opened.body_pose("box_lid").translation()
    assert np.allclose(lid[:2], TASK.world.aside, atol=1e-6)
    assert set(closed.views()) == {"object", "item", "object_size", "object_up"}


@pytest.fixture(scope="module")
def pokes():
    out = {}
    for state in ("open", "closed"):
        w = box_world(state)
        run = get_skill("poke").run(w)
        assert run.healthy, run.reason
        out[state] = object_frame_log(run.log, run.object_pose)["right"]
    return out


def test_poke_meets_the_lid_early_and_goes_deep_into_the_open_box(pokes):
    top = BoxParams().top_z()
    z_closed = float(np.median(pokes["closed"]["P"][:, 2]))
    z_open = float(np.median(pokes["open"]["P"][:, 2]))
    assert z_closed == pytest.approx(top + 0.012, abs=0.004)  # the 12 mm tip on the lid
    assert z_closed - z_open > 0.02  # the finger went down into the box
    # both pressed on something (the poke's 3 N feed-forward is met by a contact)
    for log in pokes.values():
        assert float(np.median(np.linalg.norm(log["F"], axis=1))) > 1.5


@pytest.mark.parametrize("state, success", [("open", True), ("closed", False)])
def test_place_in_box_works_only_in_the_open_box(state, success):
    w = box_world(state)
    run = get_skill("place_in_box").run(w)
    rew = measured_reward(TASK, run)
    assert rew.success is success, rew.reason
    if not success:
        assert "above the rim" in rew.reason  # the bar was let go on the lid
    assert rew.details["median_force_N"] < 0.3  # let go either way


def test_flip_takes_the_lid_off_a_closed_box():
    w = box_world("closed")
    run = get_skill("flip").run(w)
    assert run.healthy, run.reason
    assert observed_state(w, TASK) == "open"  # upright, lid away
