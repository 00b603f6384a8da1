"""The complex skill handover_grasp: held from a state where the book stands on its round
spine (the left hand's corner grip), from one that needs the turn (the spine felt sideways),
a book wider than long (the camera's outline turned it the wrong way), a thin, light
book that hangs too flat to stand up unless the hands roll it up, a book under 2 cm that
the left hand grips while it hangs (standing on its thin edge it fell over about its end),
a light narrow one that a fixed squeeze held flat, and narrow thick ones that landed too
flat to be stood up (set down slowly, then lifted about the edge they stand on).

Success is the force-measured reward (tasks.vocabulary.held_reward with the task's
thresholds); the book's true height is the experimenter's ground truth (tests only).
"""

import numpy as np
import pytest

from skills.book_grasp import run_trial
from skills.library import get_skill
from skills.sampling import draw_object
from tasks import load_task

TASK = load_task("handover_grasp")
NOMINAL = load_task("handover_grasp_nominal")


def benchmark_book(seed: int, index: int, task=TASK):
    """Book ``index`` (with its placement noise) as benchmarks/grasp.py --seed draws it."""
    rng = np.random.default_rng(seed)
    return [draw_object(rng, task) for _ in range(index + 1)][-1]


def assert_held(task, state: str, draw) -> None:
    """Run the task's handover on ``draw`` in ``state``: held by its measured weight, and (the
    experimenter's ground truth) off the table."""
    r = run_trial(task, state, draw)
    assert r["healthy"]
    assert r["success"], r["reason"]
    assert r["median_force_N"] == pytest.approx(draw.params.mass * 9.81, rel=0.25)
    assert r["book_z_rise_m"] > 0.05


def test_handover_feels_the_edges_and_turns_a_book_whose_spine_faces_sideways():
    s = get_skill("handover_grasp")
    assert s.kind == "complex" and s.produces_grasp and not s.requires_grasp
    assert s.prelude is None  # the camera's outline does not decide the turn any more
    phases = s.program().phases
    names = [p.name for p in phases]
    measured = [i for i, p in enumerate(phases) if p.measure]
    # after both tips landed; 3 cm into the lift; hanging
    assert [names[i] for i in measured] == ["probe_rest", "weigh", "hang"]
    assert names.index("probe_land_left") < names.index("probe_land_right") < measured[0]
    for n in ("probe_land_left", "probe_land_right"):  # each tip stops on contact
        g = phases[names.index(n)].guard
        assert g.signal == "force" and g.axis == 2 and g.arm == n.rsplit("_", 1)[1]
    turn = get_skill("rotate_90").program().phases
    first = names.index(turn[0].name)
    assert first > measured[0]
    assert [p.name for p in phases[first:first + len(turn)]] == [p.name for p in turn]
    assert {p.when for p in phases[first:first + len(turn)]} == {"uneven:0.001"}
    assert phases[first + len(turn)].reobserve  # the camera is re-read after a turn
    # a turn that the camera saw stop more than 45 deg short is made once more
    again = phases[first + len(turn):first + 2 * len(turn)]
    assert [p.name for p in again] == [p.name for p in turn]
    assert {p.when for p in again} == {"short_turn:12"}
    assert names.index("square_approach") == first + 2 * len(turn)
    square = [p for p in phases if p.name.startswith("square_")]  # the twirl may stop short
    assert square and {p.when for p in square} == {"uneven:0.001"}
    assert {t.frame for t in phases[names.index("square_twirl")].arms.values()} == {"object_axes"}
    assert names.index("square_lift") < names.index("approach", first + 2 * len(turn))
    assert [p.name for p in phases if p.log] == ["lift_book", "hold"]


def test_handover_rolls_the_hanging_book_up_and_pinches_where_the_camera_sees_it():
    phases = {p.name: p for p in get_skill("handover_grasp").program().phases}
    tip = phases["tip_up"]  # both hands pitch about the fingertip line until the face is steep
    assert tip.guard.signal == "tilt" and tip.guard.above < phases["stand_up"].guard.above
    assert tip.arms["left"].rpy == tip.arms["right"].rpy and tip.arms["left"].rpy[1] < 0
    over = phases["over_top"]  # the pinch follows the standing book's pose, not the hand's
    assert over.reobserve and over.arms["right"].frame == "object"


def test_thin_books_are_gripped_in_the_air_thick_ones_stood_up_first():
    program = get_skill("handover_grasp").program().phases
    names = [p.name for p in program]
    when = {p.name: p.when for p in program}
    air = [n for n in names if n.startswith("air_")]
    stand = names[names.index("stand_up"):names.index("restand") + 1]
    assert air and {when[n] for n in air} == {"thinner:0.025"}
    assert {when[n] for n in stand} == {"thicker:0.025"}  # the same threshold: one path runs
    # the corner grip closes before the set-down on the thin path, after it on the thick one
    assert names.index("air_grip") < names.index("set_down_thin") < names.index("set_down")
    assert names.index("set_down") < names.index("left_grip")
    assert when["set_down_thin"] == "thinner:0.025"
    by_name = {p.name: p for p in program}
    grip = by_name["air_grip"].arms["left"]
    assert grip.hand_deg[0] > 0  # the knuckle turned: finger 3 opposite the thumb, no twist
    # in the air thumb and finger 3 close softly (a firm grip turned heavy books in their
    # plane, out of the tips); they close firmly once the book stands on the table
    tight = by_name["air_tighten"].arms["left"]
    assert when["air_tighten"] == "thinner:0.025"
    settle = names.index("settle", names.index("set_down_thin"))  # (rotate_90 has one too)
    assert names.index("set_down_thin") < names.index("air_tighten") < settle
    soft, firm = (max(g.hand_deg[3], g.hand_deg[5]) for g in (grip, tight))
    assert soft <= 15 and firm >= 25
    assert tight.hand_deg[0] == grip.hand_deg[0]
    # the set-down ends when the right wrist stops carrying (the soft left grip carries too
    # little), then the left arm's target is put where its hand is (no push from its lag)
    assert by_name["set_down_thin"].guard.arm == "right"
    resync = by_name["set_down_resync_l"]
    assert resync.guard.arm == "left" and resync.guard.above < -100
    order = [names.index(n) for n in ("set_down_thin", "set_down_resync_l", "air_tighten")]
    assert order == sorted(order)
    assert by_name["hang"].measure  # the hands feel the hanging book's weight
    for n in ("air_yaw", "air_fingers_down", "air_grip"):  # the squeeze holds it meanwhile,
        left = by_name[n].arms["left"]  # harder the heavier the book
        assert left.wrench[4] == -12 and left.wrench_per_load[4] == -1
    right = by_name["air_yaw"].arms["right"]  # the right tip pushes back as hard
    assert right.wrench[4] == 12 and right.wrench_per_load[4] == 1


def test_the_squeeze_follows_the_weight_the_hands_feel_from_the_first_centimetres_of_lift():
    phases = get_skill("handover_grasp").program().phases
    names = [p.name for p in phases]
    weigh = names.index("weigh")  # (rotate_90's phases, included before, have a lift too)
    assert names[weigh - 2:weigh + 4] == ["squeeze", "lift_weigh", "weigh", "lift", "hang",
                                         "tip_up"]
    # the share of the weight the last measure felt: at least 60 % at "weigh", all at "hang"
    for i, felt in ((weigh + 1, 0.6), (weigh + 3, 1.0)):  # base + per newton, mirrored
        left, right = (phases[i].arms[a] for a in ("left", "right"))
        assert left.wrench[4] == -right.wrench[4] and 0 < right.wrench[4] < 14
        assert left.wrench_per_load[4] == -right.wrench_per_load[4] > -5
        assert right.wrench_per_load[4] > 0
        # the heaviest book of the ranges (1.2 kg) still gets at least the former 14 N
        assert right.wrench[4] + right.wrench_per_load[4] * felt * 1.2 * 9.81 >= 14


def test_thick_books_are_set_down_slowly_and_lifted_about_their_bottom_edge():
    by_name = {p.name: p for p in get_skill("handover_grasp").program().phases}
    near, slow = by_name["set_down_near"], by_name["set_down"]
    assert near.when == slow.when == "thicker:0.025"
    for arm in ("left", "right"):  # fast to just above where a vertical book would touch
        assert near.arms[arm].per_depth[2] > 0 and near.arms[arm].frame == "start_object"
        assert abs(slow.arms[arm].xyz[2]) / slow.duration <= 0.025  # then at 2.5 cm/s at most
    for p in (near, slow):
        assert p.guard.signal == "force" and p.guard.axis == 2 and p.guard.arm == "left"
    lift = by_name["raise"]  # force-controlled up, a share of the weight the hands felt
    assert lift.when == "thicker:0.025"
    assert lift.guard.signal == "tilt" and lift.guard.above < by_name["stand_up"].guard.above
    shares = [lift.arms[a].wrench_per_load[5] for a in ("left", "right")]
    assert shares[0] == shares[1] and 0.5 < sum(shares) < 1.0  # not enough to lift it off
    assert all(lift.arms[a].stiffness[5] == 0 for a in ("left", "right"))
    for arm in ("left", "right"):  # then each arm's target is put where its hand got to
        resync = by_name[f"raise_resync_{arm[0]}"]
        assert resync.guard.arm == arm and resync.guard.above < -100
    assert by_name["stand_up"].guard.above > 90  # past vertical: the restand takes it back


@pytest.mark.slow
@pytest.mark.parametrize("seed, index", [(2, 2), (2, 8)])
def test_handover_stands_up_a_narrow_thick_book(seed, index):
    """benchmarks/grasp.py --task handover_grasp --seed 2, books 2 (3.0 cm, 13.1 cm wide,
    0.86 kg) and 8 (4.7 cm, 12.6 cm wide, 0.22 kg), state binding: the first landed at 63
    deg, sagged to 42 and the stand-up pushed it along the table; the second swung between
    35 and 68 deg from the tips, touched down at the flat end of a swing and lay flat."""
    draw = benchmark_book(seed, index)
    assert draw.params.thickness > 0.025 and draw.params.width < 0.135
    assert_held(TASK, "binding", draw)


@pytest.mark.slow
@pytest.mark.parametrize("state", ["binding", "top"])
def test_handover_lifts_the_book(state):
    """binding: stood up on its spine, which cannot stand alone; top: the squeeze would meet
    the spine without the turn (0 of 20 held before it). The book: 2.6 cm, 1.1 kg,
    longer than wide (benchmarks/grasp.py --task handover_grasp --seed 0, book 3)."""
    draw = benchmark_book(0, 3)
    assert draw.params.thickness == pytest.approx(0.0256, abs=1e-3)
    r = run_trial(TASK, state, draw)
    assert r["healthy"]
    assert r["success"], r["reason"]
    assert r["median_force_N"] == pytest.approx(draw.params.mass * 9.81, rel=0.25)
    assert r["book_z_rise_m"] > 0.05  # ground truth: the book left the table


@pytest.mark.slow
@pytest.mark.parametrize("state, turns", [("binding", False), ("top", True)])
def test_the_fingertips_feel_the_spine_and_only_then_the_book_is_turned(state, turns):
    """Book 3 of the seed-0 sample (2.6 cm): in state top its spine faces right, and the right
    tip lands on the spine's shoulder lower than the left one on the head's board."""
    from diagrams.scenario import load_scenario
    from skills.phases import Program
    from skills.sampling import placed_scenario
    from skills.world import World

    draw = benchmark_book(0, 3)
    world = World(placed_scenario(load_scenario(), TASK, draw, state), draw.params)
    phases = get_skill("handover_grasp").program().phases
    names = [p.name for p in phases]
    yaw0 = world.object_yaw_deg()  # ground truth (tests only)
    end = names.index("probe_lift") + 1 + len(get_skill("rotate_90").program().phases)
    run = world.run(Program(phases[:end]), "feel")  # the feeling and the turn
    felt = world.driver.memory(world._driver_ctx).felt
    spread = felt["left"] - felt["right"]
    assert run.healthy
    assert (spread > 0.002) if turns else abs(spread) < 0.0005
    events = [n for n, _ in run.events]
    assert ("skip:twirl" in events) is not turns and ("twirl" in events) is turns
    turned = (world.object_yaw_deg() - yaw0 + 180.0) % 360.0 - 180.0
    assert turned == pytest.approx(90.0 if turns else 0.0, abs=12.0)


@pytest.mark.slow
@pytest.mark.parametrize("state", ["top", "bottom"])
def test_handover_lifts_a_nearly_square_book_whose_spine_faces_sideways(state):
    """Book 13 of the seed-0 sample (3.1 cm, 21.9 x 21.8 cm, 1.0 kg). top: the camera's
    outline (turn when the book reaches further away than across) did not turn it, the
    squeeze met the spine and the book slid out of it as it swung up (0 of 4 states).
    bottom: the twirl turned it only 38 deg (a tip rode onto the top board above the spine),
    squaring took it back and the squeeze met the spine; the camera now sees the short turn
    and it is turned again."""
    draw = benchmark_book(0, 13)
    assert abs(draw.params.width - draw.params.length) < 0.002
    assert_held(TASK, state, draw)


@pytest.mark.slow
def test_handover_lifts_a_heavy_thin_book_after_the_turn():
    """A 1.9 cm, 1.07 kg book in state bottom (benchmarks/grasp.py --task handover_grasp --seed
    1, book 4): it slid out of a 14 N squeeze while the left hand gripped it in the air; the
    squeeze now grows with the weight the hands felt while it hung (12 N + 1 N per N). (In
    state top, also turned, the right palm met the left arm's wrist over the top of this 19
    cm long book until the pinch moved from 5 to 3.5 cm in from the book's end.)"""
    draw = benchmark_book(1, 4)
    assert draw.params.thickness < 0.02 and draw.params.mass > 1.0
    assert_held(TASK, "bottom", draw)


@pytest.mark.slow
def test_handover_lifts_a_heavy_thin_wide_book_gripped_softly_in_the_air():
    """A 1.6 cm, 0.87 kg, 18.5 x 25.3 cm book in state top (benchmarks/grasp.py --task
    handover_grasp --seed 1, book 19): the left hand's firm grip in the air turned it in its
    own plane and its end faces slid off the tips (lost at binding, top and bottom)."""
    draw = benchmark_book(1, 19)
    assert draw.params.thickness < 0.02 and draw.params.mass > 0.85
    assert_held(TASK, "top", draw)


@pytest.mark.slow
def test_handover_lifts_a_book_thinner_than_two_centimetres():
    """A 1.45 cm, 0.74 kg book (benchmarks/grasp.py --task handover_grasp --seed 0, book 9):
    stood on its edge, it leant, twisted about the left hand's corner grip and fell over."""
    draw = benchmark_book(0, 9)
    assert draw.params.thickness == pytest.approx(0.0145, abs=1e-3)
    assert_held(TASK, "binding", draw)


@pytest.mark.slow
def test_handover_lifts_a_light_narrow_book_that_the_fixed_squeeze_held_flat():
    """A 1.7 cm, 0.32 kg, 12.7 cm wide, 28.4 cm long book (benchmarks/grasp.py --task
    handover_grasp --seed 0, book 17; 0 of 4 states with the constant 14 N squeeze): it hung
    at 15 deg, held by the friction of each tip's two contacts, and fell from the left hand."""
    draw = benchmark_book(0, 17)
    assert draw.params.mass < 0.35 and draw.params.width < 0.13
    assert_held(TASK, "open", draw)


@pytest.mark.slow
def test_handover_lifts_a_thin_light_narrow_book():
    """A 2.25 cm, 0.42 kg, 15.3 cm wide book (benchmarks/grasp.py --task
    handover_grasp_nominal --seed 0, book 17): it hung at 58 deg, landed flatter and was
    pushed along the table instead of standing up before the hands rolled it upright."""
    draw = benchmark_book(0, 17, NOMINAL)
    assert draw.params.thickness == pytest.approx(0.0225, abs=1e-3)
    assert draw.params.mass == pytest.approx(0.42, abs=0.01)
    assert_held(NOMINAL, "binding", draw)
