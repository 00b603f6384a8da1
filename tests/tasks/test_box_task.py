"""The box task as data: it loads, its fake model learns, and bad box tasks fail clearly."""

import pytest

from learning.config import PlayConfig, PlayError
from tasks import TaskError, load_task, task_from_dict

BOX = load_task("box_place")


def test_box_task_uses_the_book_skills_and_its_own_complex_skill():
    book = load_task("book_grasp")
    assert BOX.world.object == "box" and BOX.state_names == ("open", "closed")
    assert [s.lid for s in BOX.states] == ["off", "on"]
    assert BOX.sensing == book.sensing and BOX.preparatory == book.preparatory
    assert BOX.complex_skill == "place_in_box" and BOX.reward.measure == "placed_in_box"
    assert not BOX.robot_preparation  # the supervisor prepares both states
    assert BOX.object_ranges().height == tuple(BOX.world.ranges["height"])


def test_box_database_is_supervisor_prepared_and_robot_mode_is_refused():
    assert PlayConfig.for_task(BOX).db_mode == "supervisor"
    assert PlayConfig.for_task(load_task("book_grasp")).db_mode == "robot"
    with pytest.raises(PlayError, match="no robot_preparation"):
        PlayConfig.for_task(BOX, db_mode="robot")


def _bad(edit):
    doc = BOX.to_dict()
    edit(doc)
    return doc


@pytest.mark.parametrize("edit, match", [
    (lambda d: d["world"]["ranges"].update(height=[0.01, 0.05]),
     r"world\.ranges\.height.*BoxParams\.height"),
    (lambda d: d["world"]["ranges"].update(mass=[0.1, 9.0]), r"world\.ranges\.mass"),
    (lambda d: d["world"]["ranges"].update(depth=[0.1, 0.2]), r"world\.ranges.*depth"),
    (lambda d: d["states"][0].update(lid=""), r"states\[0\]\.lid.*has a lid"),
    (lambda d: d["states"][1].update(lid="ajar"), r"states\[1\]\.lid"),
    (lambda d: d["world"].update(item=[0.5]), r"world\.item"),
    (lambda d: d["reward"]["placed"].update(max_force_N=-1.0), r"reward\.placed\.max_force_N"),
])
def test_bad_box_tasks_name_the_field(edit, match):
    with pytest.raises(TaskError, match=match):
        task_from_dict(_bad(edit))


def test_a_book_has_no_lid_and_cannot_be_placed_in_a_box():
    book = load_task("book_grasp").to_dict()
    book["states"][0]["lid"] = "on"
    with pytest.raises(TaskError, match=r"states\[0\]\.lid.*has no lid"):
        task_from_dict(book)
    book = load_task("book_grasp").to_dict()
    book["reward"]["measure"] = "placed_in_box"
    with pytest.raises(TaskError, match="needs a box"):
        task_from_dict(book)


def test_unknown_box_state_names_the_known_ones():
    with pytest.raises(TaskError, match="unknown state 'ajar'.*open, closed"):
        BOX.state("ajar")


def test_hierarchy_tasks_name_their_grasps():
    lean = load_task("lean_against_wall")
    assert lean.requires_grasp and lean.grasps == ["book_grasp_nominal", "handover_grasp_nominal"]
    assert lean.preparatory == [] and "(learned)" in lean.summary_line()
    doc = lean.to_dict()
    doc["grasps"] = []
    with pytest.raises(TaskError, match="names the grasp tasks"):
        task_from_dict(doc)
    doc = load_task("book_grasp").to_dict()
    doc["grasps"] = ["handover_grasp"]
    with pytest.raises(TaskError, match="only a task that requires a grasp"):
        task_from_dict(doc)
    doc = load_task("book_grasp").to_dict()
    doc["fake"]["grips"] = {"sideways": "spine"}
    with pytest.raises(TaskError, match=r"fake\.grips"):
        task_from_dict(doc)


def test_an_unknown_scene_names_the_known_ones():
    doc = load_task("drop_into_box").to_dict()
    doc["world"]["scene"] = "kitchen"
    with pytest.raises(TaskError, match=r"world\.scene.*kitchen.*bimanual_table"):
        task_from_dict(doc)
