"""Preparatory skills on a fixed default book: rotate_90 / rotate_180, nothing, flip; and the
driver's `reobserve` phase flag. Ground-truth yaw is used only to check the outcome."""

import numpy as np
import pytest

from skills.library import get_skill
from skills.phases import ArmTarget, Phase, Program


def wrap_deg(a: float) -> float:
    return float((a + 180.0) % 360.0 - 180.0)


@pytest.fixture
def world(default_scenario):
    from skills.world import World

    return World(default_scenario)


def book_state(w):
    X = w.object_pose()
    tilt = np.degrees(np.arccos(np.clip(X.rotation().matrix()[2, 2], -1.0, 1.0)))
    return X.translation().copy(), w.object_yaw_deg(), float(tilt)


def assert_flat_on_table(w, p0=None, max_drift=0.03):
    p, _, tilt = book_state(w)
    assert tilt < 3.0, f"book not flat: tilted {tilt:.1f} deg"
    assert abs(p[2] - w.table_z) < 0.005, f"book not on the table: z={p[2]:.3f}"
    if p0 is not None:
        drift = np.linalg.norm(p[:2] - p0[:2])
        assert drift < max_drift, f"book moved {drift * 100:.1f} cm"


@pytest.mark.parametrize("name, turn", [("rotate_90", 90.0), ("rotate_180", 180.0)])
def test_rotation_turns_book(world, name, turn):
    p0, y0, _ = book_state(world)
    r = get_skill(name).run(world)
    assert r.healthy, r.reason
    _, y1, _ = book_state(world)
    err = wrap_deg(y1 - y0 - turn)
    assert abs(err) <= 15.0, f"{name}: turned {wrap_deg(y1 - y0):.1f} deg (error {err:.1f})"
    assert_flat_on_table(world, p0)


def test_nothing_leaves_book(world):
    p0, y0, _ = book_state(world)
    r = get_skill("nothing").run(world)
    assert r.healthy, r.reason
    _, y1, _ = book_state(world)
    assert abs(wrap_deg(y1 - y0)) <= 2.0
    assert_flat_on_table(world, p0, max_drift=0.005)


def test_flip_runs_and_keeps_book_on_table(world):
    r = get_skill("flip").run(world)
    assert r.healthy, r.reason
    p, _, _ = book_state(world)
    # on the table top (not thrown off, not fallen through), within the table's area
    assert abs(p[2] - world.table_z) < 0.2
    assert 0.25 < p[0] < 0.95 and abs(p[1]) < 0.4


def test_shipped_preparatory_skills():
    for n, rep in (("rotate_90", 1), ("rotate_180", 2), ("rotate_270", 3)):
        s = get_skill(n)
        assert s.kind == "preparatory" and s.repeat == rep
        # each 90 deg unit starts by re-reading the camera
        assert s.phases[0].reobserve
        assert len(s.program().phases) == rep * len(s.phases)
    assert get_skill("nothing").kind == "preparatory"
    assert get_skill("flip").kind == "preparatory"


@pytest.mark.parametrize("reobserve", [False, True])
def test_reobserve_rereads_camera(world, reobserve):
    """A phase with reobserve re-reads the object pose; without it the first reading stays."""
    x0, y0 = world.object_pose().translation()[:2]
    prog = Program([
        Phase(name="wait", duration=0.2, arms={"left": ArmTarget(hold=True)}),
        Phase(name="go", duration=0.3, reobserve=reobserve,
              arms={"left": ArmTarget(xyz=[0.0, 0.25, 0.2])}),
    ])
    d = world.driver
    d.start(world._driver_ctx, prog)
    world.simulator.AdvanceTo(world.context.get_time() + 0.05)  # object read at the first tick
    world.set_object_pose(x0, y0 + 0.05, 0.0)  # the supervisor moves the book
    world.simulator.AdvanceTo(world.context.get_time() + 0.6)
    m = d.memory(world._driver_ctx)
    assert m["done"]
    seen_y = m["object"][1]
    target_y = m["cmd"]["left"]["pose"][5]
    if reobserve:
        assert seen_y == pytest.approx(y0 + 0.05, abs=2e-3)
        assert target_y == pytest.approx(y0 + 0.05 + 0.25, abs=2e-3)
    else:
        assert seen_y == pytest.approx(y0, abs=2e-3)
        assert target_y == pytest.approx(y0 + 0.25, abs=2e-3)
