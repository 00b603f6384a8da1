"""The complex skill book_grasp: lifts the book at the binding, not after a half turn.

Success is the force-measured reward (tasks.vocabulary.held_reward with the task's
thresholds); the book's true height is the experimenter's ground truth (tests only).
"""

import pytest

from models.book import BookParams
from skills.book_grasp import run_trial
from skills.library import get_skill
from skills.sampling import ObjectDraw
from tasks import load_task

TASK = load_task("book_grasp")


def trial(state, book, noise=(0.0, 0.0, 0.0)):
    return run_trial(TASK, state, ObjectDraw(book, *noise))


def test_book_grasp_is_a_data_skill_on_camera_and_forces():
    s = get_skill("book_grasp")
    assert s.kind == "complex" and s.produces_grasp and not s.requires_grasp
    frames = {t.frame for ph in s.phases for t in ph.arms.values()}
    # camera's object frame and relative moves along the book's axes only
    assert frames == {"object", "start_object"}
    logged = [ph.name for ph in s.phases if ph.log]
    assert logged == ["lift", "hold"]
    assert any(ph.guard is not None for ph in s.phases)


@pytest.mark.slow
def test_grasp_lifts_the_book_at_the_binding():
    r = trial("binding", BookParams())
    assert r["healthy"]
    assert r["success"], r["reason"]
    # The wrist carries the book's weight (0.5 kg), not a hand-hand or table contact.
    assert r["median_force_N"] == pytest.approx(0.5 * 9.81, rel=0.25)
    assert r["lift_m"] >= 0.05
    assert r["book_z_rise_m"] > 0.05  # ground truth: the book left the table


@pytest.mark.slow
def test_grasp_fails_after_a_half_turn():
    r = trial("open", BookParams())
    assert r["healthy"]
    assert not r["success"], r
    assert r["median_force_N"] < 0.5
    assert abs(r["book_z_rise_m"]) < 0.01  # the book lies on the table


@pytest.mark.slow
def test_grasp_lifts_a_wide_heavy_book():
    # A single straight tilt-up push slid such a book 2-3 cm into the backstop at ~80 deg and
    # it fell back (a failure of the first robot-mode sense study); the arc does not.
    book = BookParams(thickness=0.0316, width=0.186, length=0.235, mass=0.728,
                      cover_thickness=0.002, overhang=0.0045, spine_radius=0.014,
                      mu_cover=0.356, mu_pages=0.352, mu_spine=0.394)
    r = trial("binding", book, noise=(-0.0024, -0.0003, 2.68))
    assert r["healthy"]
    assert r["success"], r["reason"]
    assert r["book_z_rise_m"] > 0.05


# A thin, light book lying 4 degrees off (play session seed 0, roll-out 45): with relative
# moves along world axes it toppled over the backstop; along the book's axes it is lifted.
BOOK_45 = BookParams(width=0.1678, length=0.2201, thickness=0.02232, cover_thickness=0.00213,
                     overhang=0.00487, spine_radius=0.01015, mass=0.4678, mu_cover=0.3808,
                     mu_pages=0.3388, mu_spine=0.4738)


@pytest.mark.slow
def test_grasp_lifts_a_book_lying_a_few_degrees_off():
    r = trial("binding", BOOK_45, noise=(0.006, -0.002, 4.0))
    assert r["healthy"]
    assert r["success"], r["reason"]
    assert r["book_z_rise_m"] > 0.05


# The thickest, heaviest kind of the task's books (benchmarks/grasp.py --seed 0, book 7):
# with cover boards running the full width they stood ~1 cm out in front of its spine near
# the table, the tips pressed the book down and the roll never lifted it; the boards now end
# at the spine's axis. Its fore-edge (state open) must still fail at the retract test.
BOOK_THICK = BookParams(width=0.2064, length=0.2977, thickness=0.0488, cover_thickness=0.0029,
                        overhang=0.0033, spine_radius=0.0168, mass=1.171, mu_cover=0.572,
                        mu_pages=0.373, mu_spine=0.47)


@pytest.mark.slow
@pytest.mark.parametrize("state, held", [("binding", True), ("open", False)])
def test_a_thick_heavy_book_is_lifted_only_at_the_binding(state, held):
    r = trial(state, BOOK_THICK, noise=(-0.0054, 0.006, 4.24))
    assert r["healthy"]
    assert r["success"] == held, r["reason"]
    assert (r["book_z_rise_m"] > 0.05) == held
