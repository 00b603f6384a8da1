"""The placement furniture: wall board and open bin load, the placements scene has them where
the README says, a book dropped into the bin comes to rest inside it and a book stood against
the wall's slot stays there."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.parsing import LoadModelDirectives, Parser, ProcessModelDirectives
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

import models
from models.book import BookParams, add_book

OBJECTS = models.MODELS_DIR / "objects"
TABLE_Z = 0.75
BIN_XY = (0.50, -0.47)
WALL_XY = (0.86, -0.42)


def plant_with(*files, scene=None):
    builder = DiagramBuilder()
    config = MultibodyPlantConfig(time_step=0.002, discrete_contact_approximation="lagged",
                                  contact_model="point")
    plant, _ = AddMultibodyPlant(config, builder)
    parser = Parser(plant)
    parser.SetStrictParsing()
    models.add_package(parser)
    if scene:
        ProcessModelDirectives(LoadModelDirectives(str(models.scene_path(scene))), plant,
                               parser)
    for f in files:
        parser.AddModels(str(OBJECTS / f))
    return builder, plant, parser


@pytest.mark.parametrize("file, body, n_collisions", [
    ("wall.sdf", "wall_board", 6), ("bin.sdf", "bin", 5)])
def test_furniture_loads_strictly(file, body, n_collisions):
    _, plant, _ = plant_with(file)
    plant.Finalize()
    b = plant.GetBodyByName(body)
    assert len(plant.GetCollisionGeometriesForBody(b)) == n_collisions
    assert b.default_mass() > 0


def test_placements_scene_has_the_furniture_welded():
    _, plant, _ = plant_with(scene="bimanual_table_placements")
    plant.Finalize()
    ctx = plant.CreateDefaultContext()
    assert plant.num_positions() == 2 * (7 + 8)  # two arms and hands; furniture is welded
    X_bin = plant.EvalBodyPoseInWorld(ctx, plant.GetBodyByName("bin"))
    assert np.allclose(X_bin.translation(), [*BIN_XY, TABLE_Z])
    X_wall = plant.EvalBodyPoseInWorld(ctx, plant.GetBodyByName("wall_board"))
    assert np.allclose(X_wall.translation(), [*WALL_XY, TABLE_Z])
    # the wall's front-face normal (its frame's +x) faces the robot (world -x)
    assert np.allclose(X_wall.rotation().matrix()[:, 0], [-1, 0, 0], atol=1e-9)


def settle(book: BookParams, X_book: RigidTransform, t: float):
    """Table + furniture (welded as in the scene) + a free book at X_book; simulate t s."""
    builder, plant, parser = plant_with(scene="bimanual_table_placements")
    add_book(parser, book)
    plant.Finalize()
    sim = Simulator(builder.Build())
    ctx = plant.GetMyMutableContextFromRoot(sim.get_mutable_context())
    body = plant.GetBodyByName("book")
    plant.SetFreeBodyPose(ctx, body, X_book)
    sim.AdvanceTo(t)
    X = plant.EvalBodyPoseInWorld(ctx, body)
    V = plant.EvalBodySpatialVelocityInWorld(ctx, body)
    return X, V


def test_book_dropped_into_the_bin_rests_inside():
    # the largest book of the task, released standing on its fore-edge 3 cm above the floor
    # and slightly tipped (as drop_into_box lets go of it)
    book = BookParams(width=0.19, length=0.26, thickness=0.04, mass=0.8)
    R = RollPitchYaw(0.0, np.deg2rad(80.0), 0.0)  # book x (binding->fore-edge) pointing down
    X0 = RigidTransform(R, [BIN_XY[0] + 0.06, BIN_XY[1], TABLE_Z + 0.01 + 0.03 + 0.19 / 2])
    X, V = settle(book, X0, 2.0)
    com = X @ np.array([0.0, 0.0, book.thickness / 2])
    u, v = com[0] - BIN_XY[0], com[1] - BIN_XY[1]
    assert abs(u) < 0.14 and abs(v) < 0.18, (u, v)  # inside the inner footprint
    assert TABLE_Z + 0.01 < com[2] < TABLE_Z + 0.14  # above the floor, below the rim
    assert np.linalg.norm(V.translational()) < 0.01
    assert np.linalg.norm(V.rotational()) < 0.2


def test_book_stood_on_its_fore_edge_against_the_wall_stays():
    # a book standing on its fore-edge, its cover 2 mm from the wall, tipped 5 deg towards it:
    # it falls onto the boards and stays there, leaning slightly
    book = BookParams()
    R = RollPitchYaw(0.0, np.deg2rad(90.0 - 5.0), 0.0)  # front cover (book +z) faces the wall
    # the front cover's top edge (binding end, book x = -w/2, z = t) 2 mm from the wall
    top = R.ToRotationMatrix().matrix() @ np.array([-book.width / 2, 0.0, book.thickness])
    z0 = TABLE_Z + 0.001 + book.width / 2 * np.cos(np.deg2rad(5.0))
    X0 = RigidTransform(R, [WALL_XY[0] - 0.002 - top[0], WALL_XY[1], z0])
    X, V = settle(book, X0, 1.5)
    tilt = np.degrees(np.arccos(np.clip(-X.rotation().matrix()[2, 0], -1, 1)))
    assert tilt < 10.0
    # the book's corner nearest the wall touches it (the bumpers stand out 0.5 mm)
    far = max((X @ np.array([sx * book.width / 2, sy * book.length / 2, book.thickness]))[0]
              for sx in (-1, 1) for sy in (-1, 1))
    assert WALL_XY[0] - 0.003 < far < WALL_XY[0] + 0.001, far
    assert np.linalg.norm(V.translational()) < 0.01
