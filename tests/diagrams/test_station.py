"""Station construction and physics: impedance accuracy, compliance, wrist F/T readings."""

import dataclasses as dc

import numpy as np
import pytest
from pydrake.common.schema import Transform
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.parsing import AddModel, AddWeld, LoadModelDirectives, ModelDirective
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from station_helpers import DOWN, Rig

import models
from diagrams.pose import pose_vector, vector_to_pose
from diagrams.scenario import Scenario

SUBSYSTEMS = [
    "plant", "scene_graph", "haptic_logger", "object_camera",
    "left_arm_controller", "right_arm_controller", "left_hand_desired_state",
    "right_hand_desired_state", "left_wrist_sensor", "right_wrist_sensor",
]


@pytest.fixture(scope="module")
def rig():
    return Rig(Scenario())


def test_subsystems_and_ports(rig):
    st = rig.station
    for name in SUBSYSTEMS:
        assert st.HasSubsystemNamed(name), name
    plant = st.GetSubsystemByName("plant")
    for inst in ("left_arm", "right_arm", "left_hand", "right_hand", "table", "book"):
        assert plant.HasModelInstanceNamed(inst), inst
    sizes_in = {"arm.pose_desired": 7, "arm.stiffness": 6, "arm.damping": 6,
                "arm.wrench_feedforward": 6, "hand.position_desired": 7}
    sizes_out = {"arm.ee_pose": 7, "arm.ee_velocity": 6, "arm.wrench": 6, "arm.state": 14,
                 "arm.torque_commanded": 7}
    for side in ("left", "right"):
        for key, n in sizes_in.items():
            part, port = key.split(".")
            assert st.GetInputPort(f"{side}_{part}.{port}").size() == n
        for key, n in sizes_out.items():
            part, port = key.split(".")
            assert st.GetOutputPort(f"{side}_{part}.{port}").size() == n
        hand = plant.GetModelInstanceByName(f"{side}_hand")
        assert plant.num_actuated_dofs(hand) == 7
        # the hand's joint impedance is the plant's own PD, tracking the exported targets
        for a in plant.GetJointActuatorIndices(hand):
            assert plant.get_joint_actuator(a).has_controller()
        n_hand = plant.num_positions(hand) + plant.num_velocities(hand)
        assert st.GetOutputPort(f"{side}_hand.state").size() == n_hand
        assert plant.num_actuated_dofs(plant.GetModelInstanceByName(f"{side}_arm")) == 7
    assert st.GetOutputPort("object.visible_pose").size() == 4


def _angle_deg(p, q):
    R = vector_to_pose(p).rotation().inverse() @ vector_to_pose(q).rotation()
    return np.rad2deg(R.ToAngleAxis().angle())


def test_reaches_cartesian_target_and_holds(rig):
    target = [0.55, 0.25, 1.0]
    rpy = [0.15, 2.95, 0.25]
    rig.reach("left", target, rpy)
    rig.advance(3.0)
    pose = rig.ee_pose("left")
    goal = pose_vector(target, rpy)
    assert np.linalg.norm(pose[4:] - target) < 0.005
    assert _angle_deg(pose, goal) < 2.0
    rig.advance(1.0)  # holds under gravity
    assert np.linalg.norm(rig.ee_pose("left")[4:] - pose[4:]) < 0.001


def test_free_hand_reads_zero_wrench(rig):
    for xyz, rpy in [([0.4, 0.3, 1.05], DOWN), ([0.5, 0.25, 0.95], [0.4, 2.6, -0.5]),
                     ([0.55, 0.4, 1.1], [0.0, np.pi / 2, 0.0])]:
        rig.reach("left", xyz, rpy)
        rig.advance(2.0)
        w = rig.out("left_arm.wrench")
        assert np.linalg.norm(w[3:]) < 0.5, w
        assert np.linalg.norm(w[:3]) < 0.1, w


def _deflection_under_load(k: float) -> float:
    """TCP deflection (m) along y under a 10 N push, with translational stiffness k."""
    s = Scenario(add_object=False, arms=["left"])
    s.arm_gains = dc.replace(s.arm_gains, stiffness=[60.0, 60.0, 60.0, k, k, k])
    r = Rig(s)
    r.reach("left", [0.45, 0.36, 1.0])
    r.advance(2.0)
    p0 = r.ee_pose("left")[4:]
    plant = r.station.GetSubsystemByName("plant")
    palm = plant.GetBodyByName("sdh_palm", plant.GetModelInstanceByName("left_hand"))
    f = ExternallyAppliedSpatialForce()
    f.body_index = palm.index()
    f.p_BoBq_B = [0.0, 0.0, s.tcp_offset]  # at the TCP (mount frame = palm frame)
    f.F_Bq_W = SpatialForce(np.zeros(3), [0.0, 10.0, 0.0])
    r.port("applied_spatial_force").FixValue(r.ctx, AbstractValue.Make([f]))
    r.advance(2.0)
    return float(r.ee_pose("left")[5] - p0[1])


def test_lower_stiffness_proportionally_larger_deflection():
    d_stiff = _deflection_under_load(1000.0)
    d_soft = _deflection_under_load(500.0)
    assert d_stiff == pytest.approx(10.0 / 1000.0, rel=0.15)
    assert d_soft / d_stiff == pytest.approx(2.0, rel=0.1)


def test_press_on_table_reads_commanded_force():
    s = Scenario(add_object=False, arms=["left"])
    r = Rig(s)
    r.port("left_hand.position_desired").FixValue(r.ctx, np.deg2rad([60, 60, 50, 60, 50, 60, 50]))
    r.reach("left", [0.62, 0.30, 0.95])
    r.advance(2.0)
    # Target below the table with no z stiffness: the feed-forward force is the push.
    r.reach("left", [0.62, 0.30, 0.70])
    r.port("left_arm.stiffness").FixValue(r.ctx, [60, 60, 60, 1500, 1500, 0.0])
    r.port("left_arm.wrench_feedforward").FixValue(r.ctx, [0, 0, 0, 0, 0, -10.0])
    r.advance(3.0)
    w = r.out("left_arm.wrench")
    # Sensor z points into the hand (down): the table's push reads along −z of the sensor.
    assert w[5] == pytest.approx(-10.0, rel=0.1)
    assert np.linalg.norm(w[3:5]) < 1.0


MASS_SDF = """<?xml version="1.0"?>
<sdf version="1.9"><model name="test_mass"><link name="mass">
<inertial><mass>{m}</mass><inertia><ixx>1e-3</ixx><iyy>1e-3</iyy><izz>1e-3</izz>
<ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia></inertial>
<visual name="v"><geometry><box><size>0.05 0.05 0.05</size></box></geometry></visual>
</link></model></sdf>
"""


@pytest.mark.parametrize("mass", [0.5, 1.2])
def test_hung_mass_reads_its_weight(tmp_path, mass):
    path = tmp_path / "mass.sdf"
    path.write_text(MASS_SDF.format(m=mass))
    scene = LoadModelDirectives(str(models.scene_path())).directives
    d1 = ModelDirective(add_model=AddModel(name="test_mass", file=f"file://{path}"))
    d2 = ModelDirective(add_weld=AddWeld(parent="left_hand::sdh_grasp", child="test_mass::mass",
                                         X_PC=Transform()))
    s = Scenario(add_object=False, arms=["left"], directives=list(scene) + [d1, d2])
    r = Rig(s)
    r.reach("left", [0.45, 0.36, 1.0])
    r.advance(2.5)
    w = r.out("left_arm.wrench")
    R = vector_to_pose(r.ee_pose("left")).rotation().matrix()
    f_world = R @ w[3:]
    assert f_world[2] == pytest.approx(-9.81 * mass, rel=0.1)
    assert np.linalg.norm(f_world[:2]) < 0.1 * 9.81 * mass


def test_camera_sees_yaw_modulo_half_turn():
    for yaw, expect in [(30.0, 30.0), (210.0, 30.0), (-100.0, 80.0)]:
        s = Scenario(arms=["left"])
        s.object_placement = dc.replace(s.object_placement, yaw_deg=yaw)
        r = Rig(s)
        seen = r.out("object.visible_pose")
        assert np.rad2deg(seen[3]) == pytest.approx(expect, abs=1e-6)
        plant = r.station.GetSubsystemByName("plant")
        X = plant.EvalBodyPoseInWorld(plant.GetMyContextFromRoot(r.ctx),
                                      plant.GetBodyByName("book"))
        assert seen[:2] == pytest.approx(X.translation()[:2])
