"""models/box.py: parameter checks, seeded sampling, and the box, lid and bar in contact."""

import dataclasses as dc

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    ExternallyAppliedSpatialForce,
    MultibodyPlantConfig,
)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource

import models
from models.box import BoxParams, BoxRanges, add_box, bar_sdf, box_sdf, sample_box_params

GRAVITY = 9.81


@pytest.mark.parametrize(
    "field, bad",
    [
        ("length", -0.18),
        ("width", float("nan")),
        ("height", 0.009),  # < 2 * wall + 5 mm
        ("wall", 0.06),  # leaves nothing inside
        ("mass", -0.2),
        ("lid_mass", 0.0),
        ("item_mass", float("inf")),
        ("mu_lid", -0.1),
        ("lid_wall", 0.001),  # its feet would poke through the top board
        ("skirt_gap", 0.041),  # >= height - 5 mm
        ("item_size", 0.11),  # >= inner width - 1 cm
        ("foot_height", 0.01),
        ("contact_stiffness", True),
    ],
)
def test_params_validation_names_field(field, bad):
    with pytest.raises(ValueError, match=rf"^BoxParams\.{field} = "):
        BoxParams(**{field: bad})


def test_derived_geometry():
    p = BoxParams()
    assert p.lid_rest_z() == pytest.approx(p.height)
    assert p.top_z() == pytest.approx(p.height + p.foot_height + p.lid_wall)
    assert p.lid_outer() == pytest.approx((0.125 + 0.008, 0.18 + 0.008))
    assert p.inner() == pytest.approx((0.117, 0.172))
    text = box_sdf(p)
    for name in ("box_body", "box_lid"):
        assert f'<link name="{name}">' in text
    assert "<joint" not in text and 'name="skirt_px"' in text
    assert '<model name="bar">' in bar_sdf(p)


@pytest.mark.parametrize("bad", [(0.2, 0.1), (0.1, float("nan")), "ab", (0.1,)])
def test_ranges_validation(bad):
    with pytest.raises(ValueError, match=r"^BoxRanges\.height = "):
        BoxRanges(height=bad)


def test_sampler_is_seeded_and_inside_ranges():
    r = BoxRanges()
    a = sample_box_params(np.random.default_rng(3))
    assert a == sample_box_params(np.random.default_rng(3))
    assert a != sample_box_params(np.random.default_rng(4))
    rng = np.random.default_rng(0)
    for _ in range(200):
        q = sample_box_params(rng, r)
        for f in dc.fields(BoxRanges):
            lo, hi = getattr(r, f.name)
            assert lo <= getattr(q, f.name) <= hi
        assert q.wall == BoxParams.wall and q.lid_wall == BoxParams.lid_wall


# --------------------------------------------------------------------------- simulation


def _world(params, lid_force=0.0):
    """Box and bar on the table (surface z = 0); optional constant upward force on the lid."""
    builder = DiagramBuilder()
    config = MultibodyPlantConfig(
        time_step=0.002, discrete_contact_approximation="lagged", contact_model="point"
    )
    plant, scene_graph = AddMultibodyPlant(config, builder)
    parser = Parser(plant)
    parser.SetStrictParsing()
    models.add_package(parser)
    (table,) = parser.AddModels(url=models.TABLE_URL)
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("table_top", table))
    box, bar = add_box(parser, params)
    plant.Finalize()
    bodies = [plant.GetBodyByName(n, i) for n, i in
              (("box_body", box), ("box_lid", box), ("bar", bar))]
    assert all(b.is_floating_base_body() for b in bodies)
    assert [b.default_mass() for b in bodies] == pytest.approx(
        [params.mass, params.lid_mass, params.item_mass])
    if lid_force:
        force = ExternallyAppliedSpatialForce()
        force.body_index = bodies[1].index()
        force.p_BoBq_B = bodies[1].default_com()
        force.F_Bq_W = SpatialForce([0, 0, 0], [0, 0, lid_force])
        source = builder.AddSystem(ConstantValueSource(AbstractValue.Make([force])))
        builder.Connect(source.get_output_port(), plant.get_applied_spatial_force_input_port())
    return builder.Build(), plant, scene_graph, bodies


def _run(params, poses, t_final, lid_force=0.0):
    """Simulate from ``poses`` (body, lid, bar); return the final poses and speeds."""
    diagram, plant, _, bodies = _world(params, lid_force)
    simulator = Simulator(diagram)
    ctx = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    for b, X in zip(bodies, poses, strict=True):
        plant.SetFreeBodyPose(ctx, b, X)
    simulator.AdvanceTo(t_final)
    assert np.all(np.isfinite(plant.GetPositionsAndVelocities(ctx)))
    X = [plant.EvalBodyPoseInWorld(ctx, b) for b in bodies]
    V = [plant.EvalBodySpatialVelocityInWorld(ctx, b) for b in bodies]
    return X, [np.linalg.norm(v.translational()) for v in V], [
        np.linalg.norm(v.rotational()) for v in V]


def _closed(p, bar_xy=(0.0, 0.17)):
    """Body at the origin, lid 0.5 mm above its rest (off centre by 0.5 mm), bar 1 mm above
    the table beside the box (as the station places them)."""
    return [RigidTransform(), RigidTransform([5e-4, -5e-4, p.lid_rest_z() + 5e-4]),
            RigidTransform([*bar_xy, p.item_size / 2 + 1e-3])]


@pytest.mark.parametrize("seed", [None, 5])
def test_lid_stays_on_and_everything_rests(seed):
    p = BoxParams() if seed is None else sample_box_params(np.random.default_rng(seed))
    X, speed, spin = _run(p, _closed(p), 1.0)
    body, lid, bar = X
    assert body.translation() == pytest.approx([0, 0, 0], abs=1e-3)
    X_BL = body.inverse() @ lid
    assert X_BL.translation()[:2] == pytest.approx([0, 0], abs=2e-3)
    assert X_BL.translation()[2] == pytest.approx(p.lid_rest_z(), abs=2e-3)
    assert X_BL.rotation().matrix()[2, 2] > np.cos(np.radians(0.5))
    assert bar.translation()[2] == pytest.approx(p.item_size / 2 + p.foot_height, abs=1e-3)
    assert max(speed) < 1e-2, speed
    assert max(spin) < 0.1, spin


def test_lid_lifts_straight_off():
    p = BoxParams()
    lift = p.lid_mass * GRAVITY + 2.0
    X, _, _ = _run(p, _closed(p), 0.5, lid_force=lift)
    body, lid, _ = X
    assert lid.translation()[2] - p.lid_rest_z() > 0.02
    assert lid.translation()[:2] == pytest.approx([0, 0], abs=2e-3)
    assert body.translation()[2] < 2e-3
    assert body.rotation().matrix()[2, 2] > np.cos(np.radians(0.5))


def test_cube_dropped_into_open_box_rests_inside():
    p = BoxParams()
    floor = p.foot_height + p.wall  # top of the bottom board
    # The lid set down beside the box, standing on its rim feet.
    lid_aside = RigidTransform([0.0, 0.3, p.height - p.skirt_gap + p.foot_height])
    bar = RigidTransform([0.01, -0.02, floor + p.foot_height + p.item_size / 2 + 0.01])
    X, speed, spin = _run(p, [RigidTransform(), lid_aside, bar], 1.0)
    body, _, bar = X
    p_BC = (body.inverse() @ bar).translation()
    half = np.array(p.inner()) / 2 - p.item_size / 2
    assert np.all(np.abs(p_BC[:2]) <= half), p_BC
    assert p_BC[2] < p.height
    assert p_BC[2] == pytest.approx(floor + p.foot_height + p.item_size / 2, abs=1e-3)
    assert max(speed) < 1e-2, speed
    assert max(spin) < 0.1, spin


def test_fingertip_at_14_mm_meets_the_skirt():
    """Squeezing the closed box from any side 14 mm above the table touches the lid's skirt."""
    p = BoxParams()
    diagram, plant, scene_graph, bodies = _world(p)
    context = diagram.CreateDefaultContext()
    ctx = plant.GetMyMutableContextFromRoot(context)
    plant.SetFreeBodyPose(ctx, bodies[1], RigidTransform([0, 0, p.lid_rest_z()]))
    plant.SetFreeBodyPose(ctx, bodies[2], RigidTransform([0, 0.3, 0.1]))
    query = plant.get_geometry_query_input_port().Eval(ctx)
    inspector = query.inspector()
    ox, oy = p.lid_outer()
    for side, point in (("px", (ox / 2 + 1e-3, 0)), ("nx", (-ox / 2 - 1e-3, 0)),
                        ("py", (0, oy / 2 + 1e-3)), ("ny", (0, -oy / 2 - 1e-3))):
        hits = query.ComputeSignedDistanceToPoint([*point, 0.014], 0.0015)
        assert [inspector.GetName(h.id_G) for h in hits] == [f"box::skirt_{side}"]
        assert hits[0].distance == pytest.approx(1e-3)
