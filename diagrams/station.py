"""The bimanual station: plant + scene graph, controllers, wrist sensors, logger, visualizer.

Built by :func:`make_station` from a :class:`~diagrams.scenario.Scenario`. Skills sit above
the station and drive its exported input ports; the station never imports a skill.

Exported ports, for each arm ``a`` in ``scenario.arms`` (``left``/``right``):

====================  ======  =====================================================
``a_arm.pose_desired``  in 7   TCP target [qw, qx, qy, qz, x, y, z] (world, m)
``a_arm.stiffness``     in 6   optional [rot (N·m/rad) ×3, trans (N/m) ×3], world axes
``a_arm.damping``       in 6   optional, N·m·s/rad and N·s/m (default: critical)
``a_arm.wrench_feedforward`` in 6  optional wrench applied by the TCP [N·m ×3, N ×3]
``a_arm.state``         out 14  q (rad), v (rad/s)
``a_arm.torque_commanded`` out 7  N·m
``a_arm.ee_pose``       out 7   measured TCP pose
``a_arm.ee_velocity``   out 6   TCP spatial velocity [ω, v]
``a_arm.wrench``        out 6   wrist F/T [torque N·m, force N] in the sensor frame
``a_hand.position_desired`` in 7  actuated hand joints (rad); the plant's own joint PD
                              (``scenario.hand_gains``, effort-limited) tracks them
``a_hand.state``        out     the hand instance's plant state [q, v]
====================  ======  =====================================================

plus ``object.visible_pose`` (camera: [x, y, z, yaw mod π] of the object's body, e.g. the book
or the box), ``object.visible_size`` (its outline's extent along the body axes) and
``object.visible_tilt`` (its face's slant from level, deg) when an object is present,
``item.visible_pose`` (the same for the object's item, e.g. the box task's bar) when it has
one, ``body_poses`` and ``contact_results`` (for experimenters' ground truth, not for
skills), and the optional input ``applied_spatial_force`` (external disturbances, e.g. in
tests).
"""


import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.parsing import (
    LoadModelDirectives,
    ModelDirectives,
    Parser,
    ProcessModelDirectives,
)
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant
from pydrake.multibody.tree import (
    JointActuatorIndex,
    JointIndex,
    ModelInstanceIndex,
    PdControllerGains,
)
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import MatrixGain

import models
from diagrams.cartesian_impedance import CartesianImpedanceController
from diagrams.control_plant import make_arm_control_plant
from diagrams.haptic_logger import HapticLogger
from diagrams.object_camera import ObjectCamera
from diagrams.scenario import Scenario, arm_posture, validate_scenario
from diagrams.wrist_sensor import WristWrenchSensor


def _set_hand_pd_gains(plant: MultibodyPlant, scenario) -> None:
    """Joint impedance of every hand actuator as the plant's own PD controller: u = −K (q − qd)
    − D v, clamped to the actuator's effort limit (before Finalize)."""
    gains = PdControllerGains(p=scenario.hand_gains.stiffness, d=scenario.hand_gains.damping)
    hands = {plant.GetModelInstanceByName(f"{name}_hand") for name in scenario.arms}
    for i in range(plant.num_actuators()):  # (per-instance lookups need a finalized plant)
        actuator = plant.get_mutable_joint_actuator(JointActuatorIndex(i))
        if actuator.model_instance() in hands:
            actuator.set_controller_gains(gains)


def _find_weld(plant: MultibodyPlant, hand: ModelInstanceIndex) -> JointIndex:
    mount = plant.GetFrameByName("sdh_mount", hand).body().index()
    for j in plant.GetJointIndices():
        joint = plant.get_joint(j)
        if joint.type_name() == "weld" and joint.child_body().index() == mount:
            return j
    raise RuntimeError(f"no weld joint found for the hand {plant.GetModelInstanceName(hand)}")


def _filter_wrist_self_collisions(plant, scene_graph, arms) -> None:
    """Hand vs. the arm's wrist links: the real arm's joint limits keep these apart."""
    from pydrake.geometry import CollisionFilterDeclaration, GeometrySet

    manager = scene_graph.collision_filter_manager()
    for name in arms:
        arm = plant.GetModelInstanceByName(f"{name}_arm")
        hand = plant.GetModelInstanceByName(f"{name}_hand")
        bodies = [plant.GetBodyByName(f"lwr_link_{i}", arm) for i in (5, 6, 7)]
        bodies += [plant.get_body(b) for b in plant.GetBodyIndices(hand)]
        ids = [g for b in bodies for g in plant.GetCollisionGeometriesForBody(b)]
        manager.Apply(CollisionFilterDeclaration().ExcludeWithin(GeometrySet(ids)))


def table_height(plant: MultibodyPlant, context=None) -> float:
    """World z of the table's top surface (m)."""
    context = context or plant.CreateDefaultContext()
    body = plant.GetBodyByName("table_top")
    return float(plant.EvalBodyPoseInWorld(context, body).translation()[2])


def _set_default_object_poses(plant, ctx, scenario: Scenario, kind, params) -> None:
    """The object at ``scenario.object_placement`` on the table; a lid on it, an item at
    ``scenario.item_placement`` (its centre half its size above the table)."""
    p, z = scenario.object_placement, table_height(plant, ctx)
    X_WO = RigidTransform(RotationMatrix.MakeZRotation(np.deg2rad(p.yaw_deg)),
                          [p.x, p.y, z + 1e-4])
    plant.SetDefaultFloatingBaseBodyPose(plant.GetBodyByName(kind.body), X_WO)
    if kind.lid:
        X_OL = RigidTransform([0.0, 0.0, params.lid_set_z()])
        plant.SetDefaultFloatingBaseBodyPose(plant.GetBodyByName(kind.lid), X_WO @ X_OL)
    if kind.item:
        q = scenario.item_placement
        plant.SetDefaultFloatingBaseBodyPose(
            plant.GetBodyByName(kind.item),
            RigidTransform([q.x, q.y, z + params.item_set_z()]))


def make_station(
    scenario: Scenario, meshcat=None, object_params=None
) -> Diagram:
    """Build the station Diagram (see the module docstring for its ports).

    ``meshcat``: a ``pydrake.geometry.Meshcat`` to visualize in (None: no visualizer).
    ``object_params``: the object to add when ``scenario.add_object``: its parameters
    (``models.book.BookParams``, ``models.box.BoxParams``; default the nominal book) say
    which kind (``models.objects``).
    """
    from models.book import BookParams
    from models.objects import object_kind

    validate_scenario(scenario)
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(scenario.plant_config, builder)
    plant.set_name("plant")
    parser = Parser(plant)
    models.add_package(parser)
    directives = scenario.directives or LoadModelDirectives(str(models.scene_path())).directives
    ProcessModelDirectives(ModelDirectives(directives=directives), plant, parser)
    kind = None
    if scenario.add_object:
        object_params = object_params if object_params is not None else BookParams()
        kind = object_kind(object_params)
        kind.add(parser, object_params)
    _set_hand_pd_gains(plant, scenario)
    plant.Finalize()
    _filter_wrist_self_collisions(plant, scene_graph, scenario.arms)
    ctx = plant.CreateDefaultContext()
    if kind is not None:
        _set_default_object_poses(plant, ctx, scenario, kind, object_params)

    g = scenario.arm_gains
    logger = builder.AddNamedSystem(
        "haptic_logger", HapticLogger(scenario.arms, scenario.haptic_rate)
    )
    for name in scenario.arms:
        arm = plant.GetModelInstanceByName(f"{name}_arm")
        hand = plant.GetModelInstanceByName(f"{name}_hand")
        posture = arm_posture(g, name)
        plant.SetDefaultPositions(arm, posture)
        X_WBase = plant.EvalBodyPoseInWorld(ctx, plant.GetBodyByName("lwr_link_0", arm))
        flange = plant.GetFrameByName("lwr_flange", arm)
        mount = plant.GetFrameByName("sdh_mount", hand)
        M_hand = plant.CalcSpatialInertia(ctx, flange, plant.GetBodyIndices(hand))
        X_FM = plant.CalcRelativeTransform(ctx, flange, mount)
        control_plant = make_arm_control_plant(
            X_WBase, M_hand, X_FM.translation()[2] + scenario.tcp_offset
        )
        ctrl = builder.AddNamedSystem(
            f"{name}_arm_controller",
            CartesianImpedanceController(
                control_plant, g.stiffness, g.damping_ratio, posture,
                g.nullspace_stiffness, g.nullspace_damping, g.dynamics_rate,
            ),
        )
        builder.Connect(plant.get_state_output_port(arm), ctrl.GetInputPort("estimated_state"))
        builder.Connect(ctrl.GetOutputPort("torque"), plant.get_actuation_input_port(arm))
        for port in ("pose_desired", "stiffness", "damping", "wrench_feedforward"):
            builder.ExportInput(ctrl.GetInputPort(port), f"{name}_arm.{port}")
        builder.ExportOutput(plant.get_state_output_port(arm), f"{name}_arm.state")
        builder.ExportOutput(ctrl.GetOutputPort("torque"), f"{name}_arm.torque_commanded")
        builder.ExportOutput(ctrl.GetOutputPort("ee_pose"), f"{name}_arm.ee_pose")
        builder.ExportOutput(ctrl.GetOutputPort("ee_velocity"), f"{name}_arm.ee_velocity")

        # Hand joints: the plant's PD (gains set before Finalize) tracks [qd, vd = 0].
        n_act = plant.num_actuators(hand)
        hand_xd = builder.AddNamedSystem(
            f"{name}_hand_desired_state",
            MatrixGain(np.vstack([np.eye(n_act), np.zeros((n_act, n_act))])),
        )
        builder.Connect(hand_xd.get_output_port(), plant.get_desired_state_input_port(hand))
        builder.ExportInput(hand_xd.get_input_port(), f"{name}_hand.position_desired")
        builder.ExportOutput(plant.get_state_output_port(hand), f"{name}_hand.state")

        weld = _find_weld(plant, hand)
        sensor = builder.AddNamedSystem(
            f"{name}_wrist_sensor", WristWrenchSensor(plant, weld, hand)
        )
        builder.Connect(plant.get_reaction_forces_output_port(), sensor.get_input_port(0))
        builder.Connect(plant.get_body_poses_output_port(), sensor.get_input_port(1))
        builder.ExportOutput(sensor.get_output_port(), f"{name}_arm.wrench")
        builder.Connect(sensor.get_output_port(), logger.GetInputPort(f"{name}.wrench"))
        builder.Connect(ctrl.GetOutputPort("ee_pose"), logger.GetInputPort(f"{name}.ee_pose"))

    if kind is not None:
        for role, body in (("object", kind.body), ("item", kind.item)):
            if not body:
                continue
            size = kind.size(object_params) if role == "object" else (0.0, 0.0, 0.0)
            cam = builder.AddNamedSystem(
                f"{role}_camera", ObjectCamera(plant.GetBodyByName(body).index(), size))
            builder.Connect(plant.get_body_poses_output_port(), cam.get_input_port())
            builder.ExportOutput(cam.GetOutputPort("visible_pose"), f"{role}.visible_pose")
            if role == "object":  # (the item's outline is not used)
                builder.ExportOutput(cam.GetOutputPort("visible_size"), "object.visible_size")
                builder.ExportOutput(cam.GetOutputPort("visible_tilt"), "object.visible_tilt")
    builder.ExportInput(plant.get_applied_spatial_force_input_port(), "applied_spatial_force")
    builder.ExportOutput(plant.get_body_poses_output_port(), "body_poses")
    builder.ExportOutput(plant.get_contact_results_output_port(), "contact_results")

    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams

        MeshcatVisualizer.AddToBuilder(
            builder, scene_graph, meshcat, MeshcatVisualizerParams(publish_period=1 / 30)
        ).set_name("visualizer")

    station = builder.Build()
    station.set_name("station")
    return station
