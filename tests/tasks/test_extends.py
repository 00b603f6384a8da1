"""``extends: NAME``: a skill or task file as a variant of another, key by key."""

import dataclasses as dc

import pytest

from tasks import TaskError, load_task
from tasks.typed_yaml import resolve_extends


def test_the_rotations_are_rotate_90_repeated():
    from skills.library import get_skill

    base = get_skill("rotate_90")
    for name, n in (("rotate_180", 2), ("rotate_270", 3)):
        s = get_skill(name)
        assert s == dc.replace(base, name=name, repeat=n, description=s.description)
        assert len(s.program().phases) == n * len(base.program().phases)


def test_the_nominal_tasks_are_their_tasks_on_the_former_ranges():
    for name in ("book_grasp", "handover_grasp"):
        base, nominal = load_task(name).to_dict(), load_task(f"{name}_nominal").to_dict()
        ranges = nominal["world"]["ranges"]
        assert ranges["width"] == [0.15, 0.19] and ranges["mass"] == [0.35, 0.8]
        assert ranges["length"] == [0.21, 0.26] and ranges["thickness"] == [0.02, 0.04]
        # everything else, the other ranges included, is the base task's
        base["world"]["ranges"].update({k: ranges[k] for k in
                                        ("width", "length", "thickness", "mass")})
        assert nominal == {**base, "name": f"{name}_nominal"}


def test_mappings_merge_and_everything_else_replaces(tmp_path):
    import yaml

    (tmp_path / "a.yaml").write_text("x: 1\nm: {p: 1, q: [1, 2]}\nl: [1, 2]\n")
    (tmp_path / "b.yaml").write_text("extends: a\nm: {q: [3]}\nl: [9]\n")
    (tmp_path / "c.yaml").write_text("extends: b\nx: 2\n")
    assert yaml.safe_load(resolve_extends(tmp_path / "c.yaml")) == {
        "x": 2, "m": {"p": 1, "q": [3]}, "l": [9]}


def test_a_missing_base_or_a_cycle_is_named(tmp_path):
    book = (tmp_path / "book_grasp.yaml")
    book.write_text("extends: nowhere\nname: x\n")
    with pytest.raises(TaskError, match="extends = 'nowhere': no nowhere.yaml beside it"):
        load_task(book)
    (tmp_path / "p.yaml").write_text("extends: q\n")
    (tmp_path / "q.yaml").write_text("extends: p\n")
    with pytest.raises(TaskError, match="a cycle"):
        load_task(tmp_path / "p.yaml")
