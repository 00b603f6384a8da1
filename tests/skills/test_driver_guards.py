"""SkillDriver guards and phase conditions on their own (fixed inputs, no plant): force and
camera-tilt signals, phases that run only for a deeper or a wider outline, for what the
fingertips felt (the heights a measure phase recorded) or for a turn the camera saw stop
short (its last two reads)."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.analysis import Simulator

from diagrams.pose import pose_to_vector
from skills.driver import SkillDriver
from skills.phases import ArmTarget, Guard, Phase, Program, phase_condition

START = pose_to_vector(RigidTransform(RollPitchYaw(0, np.pi, 0), [0.5, -0.2, 0.9]))


def fixed_driver(poses: dict, force_z: float = 0.0, object_pose=(0.58, 0, 0.75, 0),
                 size=(0.17, 0.24, 0.03), tilt_deg: float = 0.0):
    """A driver for the arms in ``poses`` (measured TCP poses), its inputs fixed: each wrist
    reads ``force_z`` along the hand's z, the camera the given object pose, outline and tilt.
    Returns (driver, simulator, context), the driver idle at ``poses``."""
    driver = SkillDriver(list(poses), np.full(6, 100.0))
    sim = Simulator(driver)
    ctx = sim.get_mutable_context()
    for arm, pose in poses.items():
        driver.GetInputPort(f"{arm}_arm.ee_pose").FixValue(ctx, pose)
        driver.GetInputPort(f"{arm}_arm.wrench").FixValue(ctx, [0, 0, 0, 0, 0, force_z])
    driver.GetInputPort("object_pose").FixValue(ctx, list(object_pose))
    driver.GetInputPort("item_pose").FixValue(ctx, np.zeros(4))
    driver.GetInputPort("object_size").FixValue(ctx, list(size))
    driver.GetInputPort("object_tilt").FixValue(ctx, [tilt_deg])
    ctx.get_mutable_abstract_state(0).set_value(driver.idle_memory(poses))
    return driver, sim, ctx


def run(guard: Guard | None, tilt_deg: float, force_z: float = 0.0, seconds: float = 0.3,
        when: str = "", size=(0.17, 0.24, 0.03)):
    """Run a 1 s phase with ``guard`` (and condition ``when``) then a hold; return the memory
    after ``seconds``."""
    driver, sim, ctx = fixed_driver({"right": START}, force_z, size=size, tilt_deg=tilt_deg)
    driver.start(ctx, Program([
        Phase("push", 1.0, {"right": ArmTarget(xyz=[0.1, 0, 0], frame="start")}, guard=guard,
              when=when),
        Phase("after", 1.0, {"right": ArmTarget(hold=True)})]))
    sim.AdvanceTo(seconds)
    return driver.memory(ctx)


@pytest.mark.parametrize("tilt, fires", [(89.5, True), (70.0, False)])
def test_tilt_guard_ends_the_phase_when_the_camera_sees_the_slant(tilt, fires):
    m = run(Guard(signal="tilt", above=88.0), tilt)
    names = [n for n, _ in m.events]
    assert ("guard:push" in names) is fires
    assert m.phase == (1 if fires else 0)
    if fires:  # a tilt guard stops the motion where its target got to; no arm is re-synced
        assert m.cmd["right"].pose[4] < START[4] + 0.01


def test_tilt_guard_ignores_the_wrist_and_force_guard_ignores_the_camera():
    assert run(Guard(signal="tilt", below=10.0), 45.0, force_z=50.0).phase == 0
    # the wrench is in the (pointing-down) hand's frame: +50 N along its z is -50 N in world z
    m = run(Guard(arm="right", axis=2, below=-5.0), 0.0, force_z=50.0)
    assert m.phase == 1 and "guard:push" in [n for n, _ in m.events]


@pytest.mark.parametrize("when, size, runs", [
    ("deeper", (0.17, 0.24, 0.03), False),  # the camera yaw 0: depth 0.17 along x, 0.24 along y
    ("deeper", (0.30, 0.20, 0.03), True),
    ("wider", (0.17, 0.24, 0.03), True),
    ("", (0.30, 0.20, 0.03), True),
    ("thinner:0.025", (0.17, 0.24, 0.015), True),  # z: the lying book's thickness
    ("thinner:0.025", (0.17, 0.24, 0.03), False),
    ("thicker:0.025", (0.17, 0.24, 0.03), True),
    ("thicker:0.025", (0.17, 0.24, 0.015), False),
])
def test_a_phase_runs_only_if_the_outline_meets_its_condition(when, size, runs):
    m = run(None, 0.0, when=when, size=size)
    names = [n for n, _ in m.events]
    assert ("push" in names) is runs and ("skip:push" in names) is not runs
    assert m.phase == (0 if runs else 1)  # a skipped phase is passed over at once
    assert bool(m.cmd["right"].pose[4] > START[4] + 1e-4) is runs  # only a run phase moves


def test_unknown_condition_is_refused_by_name():
    assert phase_condition("deeper", [0.3, 0.2, 0.03])
    assert not phase_condition("deeper", [0.2, 0.2, 0.03])
    with pytest.raises(ValueError, match="unknown phase condition 'rounder'"):
        phase_condition("rounder", [0.3, 0.2, 0.03])
    with pytest.raises(ValueError, match="thickness must be in"):
        phase_condition("thinner:-1", [0.3, 0.2, 0.03])


def run_two_arms(z_left: float, z_right: float, when: str, seconds: float = 0.5):
    """A ``measure`` phase (0.1 s) with the two TCPs held at the given heights, then a 1 s
    phase under ``when``; return the memory after ``seconds``."""
    driver, sim, ctx = fixed_driver({
        arm: pose_to_vector(RigidTransform(RollPitchYaw(0, np.pi, 0), [0.5, 0.2, z]))
        for arm, z in (("left", z_left), ("right", z_right))})
    hold = {a: ArmTarget(hold=True) for a in ("left", "right")}
    driver.start(ctx, Program([
        Phase("land", 0.1, hold, measure=True),
        Phase("turn", 1.0, {"left": ArmTarget(xyz=[0.1, 0, 0], frame="start")}, when=when)]))
    sim.AdvanceTo(seconds)
    return driver.memory(ctx)


@pytest.mark.parametrize("z_right, when, runs", [
    (0.790, "uneven:0.001", True),   # the right tip came to rest 2 mm lower: a round edge
    (0.7915, "uneven:0.001", False),  # 0.5 mm apart: two flat edges
    (0.790, "level:0.001", False),
    (0.7915, "level:0.001", True),
])
def test_a_measure_phase_records_the_tcp_heights_that_later_conditions_compare(
        z_right, when, runs):
    m = run_two_arms(0.792, z_right, when)
    assert m.felt == pytest.approx({"left": 0.792, "right": z_right})  # measured, not commanded
    names = [n for n, _ in m.events]
    assert ("turn" in names) is runs and ("skip:turn" in names) is not runs


def test_felt_conditions_need_a_measure_phase_and_a_sane_threshold():
    size = [0.2, 0.2, 0.03]
    assert phase_condition("uneven:0.001", size, {"left": 0.79, "right": 0.788})
    assert phase_condition("level:0.001", size, {"left": 0.79, "right": 0.7895})
    with pytest.raises(ValueError, match="needs a 'measure' phase"):
        phase_condition("uneven:0.001", size)
    with pytest.raises(ValueError, match="height difference must be in"):
        phase_condition("uneven:0.5", size, {"left": 0.79, "right": 0.788})


@pytest.mark.parametrize("frame, yaw_deg", [("object", 20.0), ("object_axes", 0.0)])
def test_object_axes_is_the_object_frame_squared_to_the_robots_axes(frame, yaw_deg):
    """A book seen 20 deg askew: a target in ``object`` turns with it, one in ``object_axes``
    keeps the robot's axes about the same centre (a twirl there squares the book)."""
    driver, sim, ctx = fixed_driver({"right": START},
                                    object_pose=(0.58, 0.01, 0.75, np.deg2rad(20.0)))
    driver.start(ctx, Program([Phase("reach", 0.2, {"right": ArmTarget(
        xyz=[0.0, 0.1, 0.05], rpy=[0, 180, 0], frame=frame)})]))
    sim.AdvanceTo(0.3)
    pose = driver.memory(ctx).cmd["right"].pose
    X = RigidTransform(RollPitchYaw(0, np.pi, 0), [0, 0, 0])
    yaw = np.deg2rad(yaw_deg)
    expected = [0.58 - 0.1 * np.sin(yaw), 0.01 + 0.1 * np.cos(yaw), 0.80]
    np.testing.assert_allclose(pose[4:], expected, atol=1e-9)
    R = RollPitchYaw(0, 0, yaw).ToRotationMatrix() @ X.rotation()
    np.testing.assert_allclose(abs(np.dot(pose[:4], R.ToQuaternion().wxyz())), 1.0, atol=1e-9)


def test_a_measure_phase_records_the_load_and_a_squeeze_can_grow_with_it():
    """Both wrists pulled down by 4 N (hand frame pointing down: +4 N along its z): the hands
    carry 8 N; a squeeze of 12 N + 1 N per newton of load then pushes 20 N."""
    driver, sim, ctx = fixed_driver({"left": START, "right": START}, force_z=4.0)
    squeeze = ArmTarget(frame="start", wrench=[0, 0, 0, 0, -12, 0],
                        wrench_per_load=[0, 0, 0, 0, -1, 0])
    driver.start(ctx, Program([
        Phase("hang", 0.1, {"left": ArmTarget(hold=True)}, measure=True),
        Phase("grip", 1.0, {"left": squeeze})]))
    sim.AdvanceTo(0.3)
    m = driver.memory(ctx)
    assert m.load == pytest.approx(8.0)
    np.testing.assert_allclose(m.cmd["left"].W, [0, 0, 0, 0, -20.0, 0])


@pytest.mark.parametrize("yaw_after, runs", [
    (30.0, True),    # a +90 deg turn that stopped 60 deg short: squaring would undo it
    (85.0, False),   # 5 deg short of a full turn
    (96.0, False),   # 6 deg past it
    (60.0, False),   # 30 deg short: squaring completes it
])
def test_short_turn_compares_the_cameras_last_two_reads_modulo_90_deg(yaw_after, runs):
    """The camera reads yaw 0 when the skill starts; the book is then seen at ``yaw_after``
    when a phase re-reads it. Phases under ``short_turn:12`` run when the change, modulo
    90 deg in [-45, 45), is above 12 deg, and all of them decide alike (no re-read between)."""
    driver, sim, ctx = fixed_driver({"right": START})
    hold = {"right": ArmTarget(hold=True)}
    driver.start(ctx, Program([
        Phase("wait", 0.2, hold),
        Phase("again", 0.2, hold, reobserve=True, when="short_turn:12"),
        Phase("again_2", 0.2, hold, when="short_turn:12")]))
    sim.AdvanceTo(0.1)
    assert driver.memory(ctx).turn is None  # one read so far
    driver.GetInputPort("object_pose").FixValue(ctx, [0.58, 0, 0.75, np.deg2rad(yaw_after)])
    sim.AdvanceTo(0.8)
    m = driver.memory(ctx)
    expected = (yaw_after + 45.0) % 90.0 - 45.0
    assert m.turn == pytest.approx(expected)
    names = [n for n, _ in m.events]
    for phase in ("again", "again_2"):
        assert (phase in names) is runs and (f"skip:{phase}" in names) is not runs


def test_short_turn_needs_an_angle_below_45_deg_and_two_reads():
    size = [0.2, 0.2, 0.03]
    assert not phase_condition("short_turn:12", size, turn=None)
    assert phase_condition("short_turn:12", size, turn=20.0)
    with pytest.raises(ValueError, match=r"angle must be in \(0, 45\) deg"):
        phase_condition("short_turn:45", size, turn=20.0)
