"""Every model loads strictly, has the promised names/frames/masses, and simulates sanely."""

import math

import numpy as np
import pytest
import yaml
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.parsing import LoadModelDirectives, Parser, ProcessModelDirectives
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlant, MultibodyPlantConfig
from pydrake.solvers import Solve
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

import models
from models.book import BookParams, BookRanges, add_book, book_sdf, sample_book_params

TABLE_Z = 0.75
TABLE_XY = (0.65, 0.0)
ARM_JOINTS = [f"lwr_joint_{i}" for i in range(1, 8)]
HAND_JOINTS = [
    "sdh_knuckle_joint",
    "sdh_knuckle_mimic_joint",
    "sdh_finger_1_prox_joint",
    "sdh_finger_1_dist_joint",
    "sdh_finger_2_prox_joint",
    "sdh_finger_2_dist_joint",
    "sdh_finger_3_prox_joint",
    "sdh_finger_3_dist_joint",
]


def make(time_step=1e-3):
    """Builder, plant, scene graph and a strict parser with the package registered."""
    builder = DiagramBuilder()
    config = MultibodyPlantConfig(time_step=time_step, discrete_contact_approximation="lagged")
    plant, scene_graph = AddMultibodyPlant(config, builder)
    parser = Parser(plant)
    parser.SetStrictParsing()
    models.add_package(parser)
    return builder, plant, scene_graph, parser


def add_table(plant, parser):
    (table,) = parser.AddModels(url=models.TABLE_URL)
    plant.WeldFrames(
        plant.world_frame(),
        plant.GetFrameByName("table_top", table),
        RigidTransform([*TABLE_XY, TABLE_Z]),
    )
    return table


def simulate(builder, plant, t_final, set_state=None):
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    if set_state is not None:
        set_state(plant_context)
    simulator.AdvanceTo(t_final)
    x = plant.GetPositionsAndVelocities(plant_context)
    assert np.all(np.isfinite(x)), "state has NaN/inf"
    return plant_context


def cylinder_xy_radius(plant, plant_context, frame_name, instance):
    p = plant.GetFrameByName(frame_name, instance).CalcPoseInWorld(plant_context).translation()
    return math.hypot(p[0], p[1])


# --------------------------------------------------------------------------- package


def test_package_paths_and_registration():
    assert (models.MODELS_DIR / "package.xml").is_file()
    assert models.scene_path().name == "bimanual_table.dmd.yaml"
    assert models.scene_path("bimanual_table").is_file()
    with pytest.raises(FileNotFoundError, match="no_such_scene"):
        models.scene_path("no_such_scene")
    parser = Parser(MultibodyPlant(0.0))
    models.add_package(parser)
    models.add_package(parser)  # idempotent
    assert parser.package_map().GetPath("robotplay_models") == str(models.MODELS_DIR)


# --------------------------------------------------------------------------- LWR 4+


def test_lwr4plus_structure_and_kinematics():
    builder, plant, _, parser = make()
    (arm,) = parser.AddModels(url=models.LWR4PLUS_URL)
    assert plant.GetModelInstanceName(arm) == "lwr4plus"
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("lwr_link_0", arm))
    plant.Finalize()
    assert plant.num_positions() == 7 and plant.num_actuators() == 7
    for i in range(8):
        plant.GetBodyByName(f"lwr_link_{i}", arm)
    context = plant.CreateDefaultContext()
    mass = plant.CalcTotalMass(context)
    assert 14.0 <= mass <= 16.0
    X_WF = plant.GetFrameByName("lwr_flange", arm).CalcPoseInWorld(context)
    np.testing.assert_allclose(X_WF.translation(), [0, 0, 0.3105 + 0.40 + 0.39 + 0.078], atol=1e-9)
    np.testing.assert_allclose(X_WF.rotation().matrix(), np.eye(3), atol=1e-12)
    # Joint heights and axes at q = 0.
    heights = [0.1575, 0.3105, None, 0.7105, None, 1.1005, None]
    axes = [(0, 0, 1), (0, -1, 0), (0, 0, 1), (0, 1, 0), (0, 0, 1), (0, -1, 0), (0, 0, 1)]
    limits = [170, 120, 170, 120, 170, 120, 170]
    efforts = [176, 176, 100, 100, 100, 38, 38]
    velocities = [110, 110, 128, 128, 204, 184, 184]
    for k, name in enumerate(ARM_JOINTS):
        joint = plant.GetJointByName(name, arm)
        X_WJ = joint.frame_on_child().CalcPoseInWorld(context)
        if heights[k] is not None:
            assert X_WJ.translation()[2] == pytest.approx(heights[k], abs=1e-9)
        np.testing.assert_allclose(X_WJ.rotation() @ joint.revolute_axis(), axes[k], atol=1e-12)
        assert joint.position_upper_limits()[0] == pytest.approx(math.radians(limits[k]))
        assert joint.position_lower_limits()[0] == pytest.approx(-math.radians(limits[k]))
        assert joint.velocity_upper_limits()[0] == pytest.approx(math.radians(velocities[k]))
        assert joint.default_damping() > 0
        actuator = plant.GetJointActuatorByName(name, arm)
        assert actuator.effort_limit() == pytest.approx(efforts[k])
        assert actuator.default_reflected_inertia() >= 0.05


def test_lwr4plus_falls_under_gravity_without_nan():
    builder, plant, _, parser = make()
    (arm,) = parser.AddModels(url=models.LWR4PLUS_URL)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("lwr_link_0", arm))
    plant.Finalize()
    q0 = np.array([0.3, -0.5, 0.2, 1.2, 0.1, -0.6, 0.0])
    ctx = simulate(builder, plant, 1.0, lambda c: plant.SetPositions(c, q0))
    q = plant.GetPositions(ctx)
    assert not np.allclose(q, q0, atol=1e-2)  # it did fall
    upper = plant.GetPositionUpperLimits()
    assert np.all(np.abs(q) <= upper + math.radians(2.0))  # joint limits hold


# --------------------------------------------------------------------------- SDH-2


def _hand_plant(time_step=1e-3):
    builder, plant, sg, parser = make(time_step)
    (hand,) = parser.AddModels(url=models.SDH2_URL)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("sdh_mount", hand))
    plant.Finalize()
    return builder, plant, sg, hand


def test_sdh2_structure_frames_and_signs():
    _, plant, sg, hand = _hand_plant()
    assert plant.GetModelInstanceName(hand) == "sdh2"
    assert plant.num_positions() == 8  # 7 actuated + the mimic joint
    assert plant.num_actuators() == 7
    assert plant.num_constraints() == 1  # knuckle coupler (drake:mimic)
    assert not plant.HasJointActuatorNamed("sdh_knuckle_mimic_joint", hand)
    for name in HAND_JOINTS:
        plant.GetJointByName(name, hand)
    for i in (1, 2, 3):
        for part in ("base", "prox", "dist"):
            plant.GetBodyByName(f"sdh_finger_{i}_{part}", hand)
    context = plant.CreateDefaultContext()
    assert 1.8 <= plant.CalcTotalMass(context) <= 2.1
    effort = {a: plant.GetJointActuatorByName(a, hand).effort_limit() for a in HAND_JOINTS
              if a != "sdh_knuckle_mimic_joint"}
    assert effort["sdh_knuckle_joint"] == pytest.approx(1.4)
    assert all(1.5 <= effort[f"sdh_finger_{i}_dist_joint"] <= 2.0 for i in (1, 2, 3))
    assert all(2.0 <= effort[f"sdh_finger_{i}_prox_joint"] <= 3.0 for i in (1, 2, 3))
    grasp = plant.GetFrameByName("sdh_grasp", hand).CalcPoseInWorld(context).translation()
    np.testing.assert_allclose(grasp, [0, 0, 0.15], atol=1e-9)
    # Zero configuration: fingers straight along +z; bases on a 66 mm triangle.
    tips = [plant.GetFrameByName(f"sdh_finger_{i}_tip", hand) for i in (1, 2, 3)]
    p_tips = np.array([t.CalcPoseInWorld(context).translation() for t in tips])
    bases = np.array([
        plant.GetFrameByName(f"sdh_finger_{i}_base", hand).CalcPoseInWorld(context).translation()
        for i in (1, 2, 3)
    ])
    np.testing.assert_allclose(p_tips[:, :2], bases[:, :2], atol=1e-9)
    assert np.all(p_tips[:, 2] > 0.2)
    for a, b in ((0, 1), (1, 2), (0, 2)):
        assert np.linalg.norm(bases[a] - bases[b]) == pytest.approx(0.066, abs=2e-4)
    assert bases[1][0] < 0 and abs(bases[1][1]) < 1e-9  # finger 2 (thumb) at -x
    # Link lengths: proximal 86.5 mm, distal 68.5 mm (to the fingertip surface).
    for i in (1, 2, 3):
        prox = plant.GetFrameByName(f"sdh_finger_{i}_prox", hand).CalcPoseInWorld(context)
        dist = plant.GetFrameByName(f"sdh_finger_{i}_dist", hand).CalcPoseInWorld(context)
        assert dist.translation()[2] - prox.translation()[2] == pytest.approx(0.0865)
        tip = tips[i - 1].CalcPoseInWorld(context).translation()[2]
        assert tip + 0.012 - dist.translation()[2] == pytest.approx(0.0685)
    # Positive flexion closes the hand: at knuckle 0 fingers 1 and 3 curl towards -x (facing
    # the thumb), the thumb towards +x; every tip moves towards the palm axis.
    for i in (1, 2, 3):
        plant.GetJointByName(f"sdh_finger_{i}_prox_joint", hand).set_angle(context, 0.3)
        plant.GetJointByName(f"sdh_finger_{i}_dist_joint", hand).set_angle(context, 0.3)
    for i, tip in enumerate(tips):
        moved = tip.CalcPoseInWorld(context).translation()[:2] - p_tips[i][:2]
        direction = np.array([1.0, 0.0]) if i == 1 else np.array([-1.0, 0.0])
        np.testing.assert_allclose(moved / np.linalg.norm(moved), direction, atol=1e-9)
        assert np.linalg.norm(moved) > 0.05
    for i in (1, 2, 3):
        plant.GetJointByName(f"sdh_finger_{i}_prox_joint", hand).set_angle(context, 0.0)
        plant.GetJointByName(f"sdh_finger_{i}_dist_joint", hand).set_angle(context, 0.0)
    # Knuckle 60 deg (and mimic 60 deg): fingers 1 and 3 point at the palm axis.
    for name in ("sdh_knuckle_joint", "sdh_knuckle_mimic_joint"):
        plant.GetJointByName(name, hand).set_angle(context, math.radians(60))
    for i in (1, 3):
        plant.GetJointByName(f"sdh_finger_{i}_prox_joint", hand).set_angle(context, 0.3)
    for i, tip in ((1, tips[0]), (3, tips[2])):
        base = plant.GetFrameByName(f"sdh_finger_{i}_base", hand).CalcPoseInWorld(context)
        p = tip.CalcPoseInWorld(context).translation()
        inward = -base.translation()[:2] / np.linalg.norm(base.translation()[:2])
        d = (p - base.translation())[:2]
        assert np.dot(d, inward) / np.linalg.norm(d) > 0.999
    # Compliant fingertip pads vs the rigid-ish rest.
    inspector = sg.model_inspector()
    for i in (1, 2, 3):
        body = plant.GetBodyByName(f"sdh_finger_{i}_dist", hand)
        names = {}
        for gid in plant.GetCollisionGeometriesForBody(body):
            props = inspector.GetProximityProperties(gid)
            names[inspector.GetName(gid)] = (
                props.GetProperty("material", "point_contact_stiffness"),
                props.GetProperty("material", "coulomb_friction"),
            )
        k_tip, mu_tip = names[f"sdh2::sdh_finger_{i}_dist_tip_collision"]
        assert 2e3 <= k_tip <= 5e3
        assert 0.8 <= mu_tip.dynamic_friction() <= mu_tip.static_friction()


def test_sdh2_mimic_coupling_and_pd_closing():
    builder, plant, _, hand = _hand_plant()
    # Constant torques: knuckle to its upper limit, proximal joints outwards to theirs.
    u = np.zeros(plant.num_actuators())
    index = {plant.get_joint_actuator(a).name(): k
             for k, a in enumerate(plant.GetJointActuatorIndices())}
    u[index["sdh_knuckle_joint"]] = 0.3
    for i in (1, 2, 3):
        u[index[f"sdh_finger_{i}_prox_joint"]] = -0.3
    source = builder.AddSystem(ConstantVectorSource(u))
    builder.Connect(source.get_output_port(), plant.get_actuation_input_port())
    ctx = simulate(builder, plant, 0.5)
    knuckle = plant.GetJointByName("sdh_knuckle_joint", hand).get_angle(ctx)
    mimic = plant.GetJointByName("sdh_knuckle_mimic_joint", hand).get_angle(ctx)
    assert knuckle > math.radians(80)  # driven against its upper limit (90 deg)
    assert mimic == pytest.approx(knuckle, abs=math.radians(1.0))
    for i in (1, 2, 3):  # driven to the lower limit (-90 deg)
        angle = plant.GetJointByName(f"sdh_finger_{i}_prox_joint", hand).get_angle(ctx)
        assert angle == pytest.approx(-math.pi / 2, abs=math.radians(3))


# --------------------------------------------------------------------------- book


def test_book_params_validation():
    p = BookParams()
    assert p.spine_radius == pytest.approx(p.thickness / 2 - p.foot_height)
    for field, bad in [
        ("width", -0.1),
        ("length", 2.0),
        ("thickness", float("nan")),
        ("mass", 0.0),
        ("mu_pages", -0.2),
        ("spine_radius", 0.05),
        ("overhang", 0.5),
        ("cover_thickness", 0.014),
        ("name", "bad name"),
    ]:
        with pytest.raises(ValueError, match=field):
            BookParams(**{field: bad})
    with pytest.raises(ValueError, match="mass"):
        BookRanges(mass=(0.9, 0.3))


def test_book_geometry_profile():
    p = BookParams()
    w = p.width
    # Spine bulges beyond the covers at the binding; pages recessed at the fore-edge.
    assert p.spine_center_x() - p.spine_radius == pytest.approx(-w / 2 - p.spine_bulge)
    assert p.pages_x_range()[1] == pytest.approx(w / 2 - p.overhang)
    # The boards end at the spine's axis: nowhere do they stand out in front of the spine.
    assert p.boards_x_range() == pytest.approx((p.spine_center_x(), w / 2))
    thick = BookParams(thickness=0.05)
    assert thick.boards_x_range()[0] > -thick.width / 2 + 0.02
    text = book_sdf(p)
    board_size = f"{p.boards_x_range()[1] - p.boards_x_range()[0]:.9g} {p.length:.9g}"
    assert text.count(f"<box><size>{board_size} ") == 4  # 2 boards, collision + visual
    for name in ("bottom_cover", "top_cover", "pages", "spine"):
        assert f'<collision name="{name}">' in text
    rng = np.random.default_rng(7)
    for _ in range(50):
        q = sample_book_params(rng)
        r = BookRanges()
        assert r.width[0] <= q.width <= r.width[1]
        assert r.mass[0] <= q.mass <= r.mass[1]
        assert 0 < q.spine_radius <= q.thickness / 2


def _drop_book(params, yaw):
    builder, plant, _, parser = make()
    add_table(plant, parser)
    book = add_book(parser, params)
    plant.Finalize()
    body = plant.GetBodyByName(params.name, book)
    assert plant.num_bodies() == 3  # world, table, book: one rigid body
    assert body.default_mass() == pytest.approx(params.mass)
    X0 = RigidTransform(RollPitchYaw(0, 0, yaw), [0.58, 0.02, TABLE_Z + 0.01])
    ctx = simulate(builder, plant, 1.0, lambda c: plant.SetFreeBodyPose(c, body, X0))
    X = plant.EvalBodyPoseInWorld(ctx, body)
    V = plant.EvalBodySpatialVelocityInWorld(ctx, body)
    return X, V


@pytest.mark.parametrize("seed", [None, 0, 1, 2, 3, 4])
def test_book_rests_level_on_table(seed):
    if seed is None:
        params = BookParams()
    else:
        params = sample_book_params(np.random.default_rng(seed))
    X, V = _drop_book(params, yaw=0.4)
    assert X.translation()[2] == pytest.approx(TABLE_Z, abs=2e-3)
    z_axis = X.rotation().matrix()[:, 2]
    assert z_axis[2] > math.cos(math.radians(0.2))  # level
    assert np.linalg.norm(V.translational()) < 1e-3
    assert np.linalg.norm(V.rotational()) < 1e-2
    assert RollPitchYaw(X.rotation()).yaw_angle() == pytest.approx(0.4, abs=0.01)


# --------------------------------------------------------------------------- box, table


def test_box_with_lid_settles_with_lid_on():
    builder, plant, _, parser = make()
    add_table(plant, parser)
    (box,) = parser.AddModels(url=models.BOX_WITH_LID_URL)
    plant.Finalize()
    body = plant.GetBodyByName("box_body", box)
    lid = plant.GetBodyByName("box_lid", box)
    assert body.is_floating_base_body() and lid.is_floating_base_body()
    assert body.default_mass() == pytest.approx(0.4)
    assert lid.default_mass() == pytest.approx(0.1)
    X_place = RigidTransform(RollPitchYaw(0, 0, 0.3), [0.6, -0.1, TABLE_Z + 0.002])

    def place(c):
        for b in (body, lid):
            plant.SetFreeBodyPose(c, b, X_place @ plant.GetDefaultFloatingBaseBodyPose(b))

    ctx = simulate(builder, plant, 1.0, place)
    X_body = plant.EvalBodyPoseInWorld(ctx, body)
    X_lid = plant.EvalBodyPoseInWorld(ctx, lid)
    assert X_body.translation()[2] == pytest.approx(TABLE_Z, abs=2e-3)
    X_BL = X_body.inverse() @ X_lid
    np.testing.assert_allclose(X_BL.translation()[:2], [0, 0], atol=2e-3)
    assert X_BL.translation()[2] == pytest.approx(0.0815, abs=2e-3)
    assert X_BL.rotation().matrix()[2, 2] > math.cos(math.radians(0.5))
    for b in (body, lid):
        assert np.linalg.norm(plant.EvalBodySpatialVelocityInWorld(ctx, b).get_coeffs()) < 1e-2


# --------------------------------------------------------------------------- scene


def _scene():
    builder, plant, sg, parser = make()
    directives = LoadModelDirectives(str(models.scene_path()))
    ProcessModelDirectives(directives, plant, parser)
    plant.Finalize()
    return builder, plant, sg


def _nominal():
    return yaml.safe_load((models.MODELS_DIR / "scenes" / "nominal_postures.yaml").read_text())


def test_scene_loads_and_nominal_postures():
    builder, plant, _ = _scene()
    for name in ("left_arm", "right_arm", "left_hand", "right_hand", "table"):
        assert plant.HasModelInstanceNamed(name)
    assert plant.num_positions() == 2 * 7 + 2 * 8
    assert plant.num_actuators() == 2 * 7 + 2 * 7
    nominal = _nominal()

    def set_nominal(c):
        for arm, q in nominal.items():
            plant.SetPositions(c, plant.GetModelInstanceByName(arm), q)

    context = plant.CreateDefaultContext()
    set_nominal(context)
    for side, y in (("left", 0.15), ("right", -0.15)):
        arm = plant.GetModelInstanceByName(f"{side}_arm")
        hand = plant.GetModelInstanceByName(f"{side}_hand")
        X_WF = plant.GetFrameByName("lwr_flange", arm).CalcPoseInWorld(context)
        X_WM = plant.GetFrameByName("sdh_mount", hand).CalcPoseInWorld(context)
        assert X_WF.IsNearlyEqualTo(X_WM, 1e-9)  # hand welded at the flange, identity
        np.testing.assert_allclose(X_WF.translation(), [0.55, y, 1.05], atol=2e-3)
        z_F = X_WF.rotation().matrix()[:, 2]
        assert z_F[2] < -0.9999  # hand pointing down
        base = plant.GetFrameByName("lwr_link_0", arm).CalcPoseInWorld(context)
        assert base.translation()[2] == pytest.approx(TABLE_Z)
        # Elbow up: J4 above the shoulder J2.
        elbow = plant.GetFrameByName("lwr_link_4", arm).CalcPoseInWorld(context).translation()
        shoulder = plant.GetFrameByName("lwr_link_2", arm).CalcPoseInWorld(context).translation()
        assert elbow[2] > shoulder[2] + 0.2
    # Zero actuation from the nominal posture: the arms sag onto the table; no NaN.
    simulate(builder, plant, 1.0, set_nominal)


def test_scene_reach_over_book_area():
    """Each arm reaches the book area with the hand pointing down (IK on an arm-only plant)."""
    builder, scene, _ = _scene()
    ctx = scene.CreateDefaultContext()
    nominal = _nominal()
    for side in ("left", "right"):
        X_WB = scene.GetFrameByName(
            "lwr_link_0", scene.GetModelInstanceByName(f"{side}_arm")
        ).CalcPoseInWorld(ctx)
        plant = MultibodyPlant(0.0)
        parser = Parser(plant)
        models.add_package(parser)
        (arm,) = parser.AddModels(url=models.LWR4PLUS_URL)
        plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("lwr_link_0", arm), X_WB)
        plant.Finalize()
        F = plant.GetFrameByName("lwr_flange", arm)
        sign = 1.0 if side == "left" else -1.0
        # Everything but the far corner on the other arm's side.
        targets = [(x, sign * y, z) for x in (0.45, 0.6, 0.75) for y in (0.15, 0.0, -0.075)
                   for z in (0.85, 1.0)]
        for target in targets:
            ik = InverseKinematics(plant, with_joint_limits=True)
            ik.AddPositionConstraint(F, [0, 0, 0], plant.world_frame(),
                                     np.array(target) - 1e-3, np.array(target) + 1e-3)
            ik.AddAngleBetweenVectorsConstraint(plant.world_frame(), [0, 0, -1], F, [0, 0, 1],
                                                0.0, math.radians(2))
            ik.get_mutable_prog().SetInitialGuess(ik.q(), nominal[f"{side}_arm"])
            assert Solve(ik.prog()).is_success(), f"{side} arm cannot reach {target}"
