"""Tasks as data: the shipped tasks load, and a bad task file fails naming file and field."""

import dataclasses as dc
from pathlib import Path

import pytest

from robotplay.cli import main
from tasks import TaskError, load_task, task_from_dict, task_names
from tasks.task import validate_task

BOOK = load_task("book_grasp")


def test_shipped_tasks_load_and_round_trip():
    assert "book_grasp" in task_names()
    assert {p.stem for p in NOMINAL_TASKS} == {"book_grasp_nominal", "handover_grasp_nominal"}
    for name in task_names():
        t = load_task(name)
        assert task_from_dict(t.to_dict()) == t
    assert BOOK.object_ranges().mass == tuple(BOOK.world.ranges["mass"])
    # a loaded task is a copy: changing it does not change the next load
    BOOK.world.ranges["mass"][0] = 99.0
    assert load_task("book_grasp").world.ranges["mass"][0] != 99.0
    BOOK.world.ranges["mass"][0] = load_task("book_grasp").world.ranges["mass"][0]


NOMINAL_TASKS = sorted((Path(__file__).resolve().parents[2] / "tasks").glob("*_nominal.yaml"))


@pytest.mark.parametrize("path", NOMINAL_TASKS, ids=lambda p: p.stem)
def test_nominal_task_variants_differ_from_their_task_only_in_the_books(path):
    """tasks/*_nominal.yaml: a shipped task on the books before its ranges were
    widened (its skills, states and learning unchanged; thickness 2-4 cm, width 15-19, length
    21-26, mass 0.35-0.8 kg); the shipped task spans the wider books of the hierarchy issue."""
    variant = load_task(path)
    base = load_task(path.stem.removesuffix("_nominal"))
    assert variant.complex_skill == base.complex_skill
    assert variant.state_names == base.state_names
    assert variant.learning == base.learning
    wide, narrow = base.world.ranges, variant.world.ranges
    keys = ("thickness", "width", "length", "mass")
    assert [wide[k] for k in keys] == [[0.012, 0.05], [0.12, 0.22], [0.18, 0.30], [0.15, 1.2]]
    assert [narrow[k] for k in keys] == [[0.02, 0.04], [0.15, 0.19], [0.21, 0.26], [0.35, 0.8]]
    assert {k: v for k, v in narrow.items() if k not in keys} == {
        k: v for k, v in wide.items() if k not in keys}


def _write(tmp_path, text):
    path = tmp_path / "t.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("text, where", [
    ("name: t\ncolour: red\n", "colour"),
    ("name: t\nworld: {objekt: book}\n", "objekt"),
    ("name: t\nlearning: {alpha: fast}\n", "alpha"),
])
def test_unknown_keys_and_bad_types_name_the_file_and_field(tmp_path, text, where):
    with pytest.raises(TaskError, match=rf"t\.yaml.*{where}|{where}.*t\.yaml"):
        load_task(_write(tmp_path, text))


@pytest.mark.parametrize("change, field", [
    ({"states": []}, "states"),
    ({"sensing": []}, "sensing"),
    ({"complex_skill": "slide"}, "complex_skill"),
    ({"world": {"object": "piano"}}, "world.object"),
    ({"world": {"ranges": {"masss": [0.1, 0.2]}}}, "world.ranges"),
    ({"world": {"ranges": {"mass": [0.9, 0.1]}}}, "world.ranges"),
    ({"world": {"placement": {"yaw_noise_deg": 90}}}, "world.placement.yaw_noise_deg"),
    ({"reward": {"measure": "smile"}}, "reward.measure"),
    ({"reward": {"held": {"max_force_N": 1.0}}}, "reward.held.max_force_N"),
    ({"learning": {"threshold": 1.5}}, "learning.threshold"),
    ({"fake": {"success_states": ["sideways"]}}, "fake.success_states"),
    ({"fake": {"sensing": {"slide": [0, 1]}}}, "fake.sensing.slide"),
])
def test_bad_values_name_the_field(tmp_path, change, field):
    import yaml

    doc = BOOK.to_dict()
    for key, value in change.items():
        if isinstance(value, dict) and isinstance(doc[key], dict):
            for k, v in value.items():
                if isinstance(v, dict) and isinstance(doc[key].get(k), dict):
                    doc[key][k] = {**doc[key][k], **v}
                else:
                    doc[key][k] = v
        else:
            doc[key] = value
    with pytest.raises(TaskError, match=rf"t\.yaml: {field.replace('.', chr(92) + '.')}"):
        load_task(_write(tmp_path, yaml.safe_dump(doc)))


def test_unknown_state_and_task_are_named():
    with pytest.raises(TaskError, match="unknown state 'sideways'.*binding, top, open, bottom"):
        BOOK.state("sideways")
    with pytest.raises(TaskError, match="unknown task 'nope' \\(known: book_grasp"):
        load_task("nope")
    with pytest.raises(TaskError, match="task file not found"):
        load_task("missing/task.yaml")
    with pytest.raises(TaskError, match="learning.window"):
        validate_task(dc.replace(BOOK, learning=dc.replace(BOOK.learning, window=0)))


def test_tasks_command_lists_each_task(capsys):
    assert main(["tasks"]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == len(task_names())
    assert lines[0].startswith("book_grasp: states binding, top, open, bottom; sensing slide")
