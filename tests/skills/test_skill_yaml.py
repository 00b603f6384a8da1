"""Skills as data: loading, validation messages, the shipped library."""

import pytest

from skills.library import get_skill, skill_names
from skills.skill import load_skill


def test_shipped_sensing_skills():
    names = skill_names("sensing")
    for n in ("slide", "poke", "press", "weigh"):
        assert n in names
        s = get_skill(n)
        assert s.kind == "sensing" and s.phases
    assert any(p.log for p in get_skill("slide").phases)


def test_unknown_skill_lists_known():
    with pytest.raises(KeyError, match="unknown skill 'fly'.*slide"):
        get_skill("fly")


@pytest.mark.parametrize("text, msg", [
    ("name: a\nkind: magic\n", "kind: 'magic'"),
    ("name: a\nphases:\n- {arms: {middle: {}}}\n", "unknown arm 'middle'"),
    ("name: a\nphases:\n- {arms: {left: {hand: fist}}}\n", "unknown hand posture 'fist'"),
    ("name: a\nphases:\n- {arms: {left: {frame: moon}}}\n", "unknown frame 'moon'"),
    ("name: a\nphases:\n- {duration: -1}\n", "duration -1"),
    ("name: a\nphasez: []\n", "phasez"),
    ("kind: sensing\n", "no 'name'"),
    ("name: a\nphases:\n- {guard: {signal: smell}}\n", "unknown guard signal 'smell'"),
    ("name: a\nphases:\n- {guard: {signal: tilt, above: 200}}\n", "tilt guard thresholds"),
    ("name: a\nphases:\n- {when: taller}\n", "unknown phase condition 'taller'"),
    ("name: a\nphases:\n- {when: 'thinner:0.5'}\n", "thinner:0.5.*must be in"),
    ("name: a\nphases:\n- {when: 'thicker:abc'}\n", "thicker:abc.*must be in"),
    ("name: a\nprelude: {skill: a}\n", "must name another skill"),
    ("name: a\nprelude: {skill: rotate_90, when: rounder}\n", "unknown phase condition 'rounder'"),
])
def test_bad_skill_yaml(tmp_path, text, msg):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match=msg):
        load_skill(path)


def test_missing_skill_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="nope.yaml"):
        load_skill(tmp_path / "nope.yaml")


def test_user_skill_round_trip(tmp_path):
    path = tmp_path / "wave.yaml"
    path.write_text("name: wave\nkind: preparatory\nrepeat: 2\nphases:\n"
                    "- {name: up, duration: 0.5, arms: {left: {xyz: [0, 0.2, 0.2]}}}\n")
    s = load_skill(path)
    assert (s.name, s.kind, s.repeat) == ("wave", "preparatory", 2)
    assert s.phases[0].arms["left"].xyz == [0, 0.2, 0.2]
    assert len(s.program().phases) == 2
    assert s.program().total_duration() == pytest.approx(1.0)


@pytest.mark.parametrize("target, why", [
    ({"xyz": [0, 0, 0], "anchor": [0, 2.5, 0]}, "anchor"),
    ({"xyz": [0, 0, 0], "anchor": [0, 1]}, "anchor"),
    ({"xyz": [0, 0, 0], "frame": "start", "anchor": [0, 1, 0]}, "anchor needs frame 'object'"),
    ({"xyz": [0, 0, 0], "frame": "start_object", "per_depth": [3.5, 0, 0]}, "per_depth"),
    ({"xyz": [0, 0, 0], "frame": "start_object", "per_thickness": [1, 0]}, "per_thickness"),
    ({"xyz": [0, 0, 0], "frame": "world", "per_depth": [0.5, 0, 0]},
     "per_depth needs frame 'object'"),
])
def test_bad_anchor_is_refused_by_name(tmp_path, target, why):
    import yaml

    doc = {"name": "probe", "kind": "sensing", "phases": [
        {"name": "p", "duration": 1.0, "arms": {"right": target}}]}
    f = tmp_path / "probe.yaml"
    f.write_text(yaml.safe_dump(doc))
    with pytest.raises(ValueError, match=why):
        load_skill(f)


def test_prelude_runs_the_other_skills_phases_first_under_its_condition(tmp_path):
    path = tmp_path / "turn_then_poke.yaml"
    path.write_text("name: turn_then_poke\nkind: complex\n"
                    "prelude: {skill: rotate_90, when: deeper}\n"
                    "phases:\n- {name: poke, duration: 0.5}\n")
    phases = load_skill(path).program().phases
    turn = get_skill("rotate_90").program().phases
    assert [p.name for p in phases] == [p.name for p in turn] + ["poke"]
    assert all(p.when == "deeper" for p in phases[:-1]) and phases[-1].when == ""
    assert all(p.when == "" for p in turn)  # the other skill itself is unchanged


def test_an_include_phase_stands_for_the_other_skills_phases_under_its_condition(tmp_path):
    path = tmp_path / "feel_then_turn.yaml"
    path.write_text("name: feel_then_turn\nkind: complex\nphases:\n"
                    "- {name: feel, duration: 0.5, measure: true}\n"
                    "- {name: turn, include: rotate_90, when: 'uneven:0.001'}\n"
                    "- {name: poke, duration: 0.5}\n")
    phases = load_skill(path).program().phases
    turn = get_skill("rotate_90").program().phases
    assert [p.name for p in phases] == ["feel"] + [p.name for p in turn] + ["poke"]
    assert {p.when for p in phases[1:-1]} == {"uneven:0.001"}
    assert phases[0].measure and phases[-1].when == ""


@pytest.mark.parametrize("phase, msg", [
    ("{name: t, include: rotate_90, duration: 1, arms: {left: {xyz: [0, 0, 0]}}}",
     "include 'rotate_90' must name another skill and set nothing but name and when"),
    ("{name: t, include: a}", "include 'a' must name another skill"),
    ("{name: t, include: rotate_90, when: 'uneven:2'}", "height difference must be in"),
])
def test_bad_include_is_refused_by_name(tmp_path, phase, msg):
    path = tmp_path / "a.yaml"
    path.write_text(f"name: a\nphases:\n- {phase}\n")
    with pytest.raises(ValueError, match=msg):
        load_skill(path)


@pytest.mark.parametrize("phases, msg", [
    ("- {name: grip, arms: {left: {wrench_per_load: [0, 0, 0, 0, -1, 0]}}}",
     "wrench_per_load needs a 'measure' phase before it"),
    ("- {name: hang, measure: true}\n- {name: grip, arms: {left: {wrench_per_load: [0, -1]}}}",
     "wrench_per_load needs 6 values"),
    ("- {name: hang, measure: true}\n"
     "- {name: grip, arms: {left: {wrench_per_load: [0, 0, 0, 0, -9, 0]}}}",
     r"wrench_per_load needs 6 values in \[-5, 5\]"),
])
def test_bad_load_scaled_wrench_is_refused_by_name(tmp_path, phases, msg):
    path = tmp_path / "a.yaml"
    path.write_text(f"name: a\nphases:\n{phases}\n")
    with pytest.raises(ValueError, match=msg):
        load_skill(path)


def test_unknown_prelude_skill_is_named_when_the_program_is_built(tmp_path):
    path = tmp_path / "a.yaml"
    path.write_text("name: a\nprelude: {skill: levitate}\n")
    with pytest.raises(KeyError, match="unknown skill 'levitate'"):
        load_skill(path).program()


def test_every_shipped_skill_builds_its_program():
    for name in skill_names():
        assert get_skill(name).program().phases, name


def test_a_prelude_cycle_is_named(tmp_path, monkeypatch):
    import skills.library as library

    a = tmp_path / "a.yaml"
    a.write_text("name: a\nprelude: {skill: b}\nphases:\n- {name: pa}\n")
    b = tmp_path / "b.yaml"
    b.write_text("name: b\nprelude: {skill: a}\nphases:\n- {name: pb}\n")
    shipped = {s.name: s for s in (load_skill(a), load_skill(b))}
    monkeypatch.setattr(library, "_shipped", lambda: shipped)
    with pytest.raises(ValueError, match="prelude/include cycle a -> b -> a"):
        shipped["a"].program()


def test_named_stiffness_profiles_stand_for_their_vectors(tmp_path):
    import yaml

    from skills.skill import STIFFNESS, load_skill

    profiles = yaml.safe_load(STIFFNESS.read_text())
    phase = ("- name: hold\n  duration: 0.5\n  arms:\n"
             "    right: {{xyz: [0, 0, 0.1], stiffness: {}}}\n")
    head = "name: {}\nkind: preparatory\nphases:\n"
    for name, vector in profiles.items():
        (tmp_path / "a.yaml").write_text(head.format("a") + phase.format(name))
        (tmp_path / "b.yaml").write_text(head.format("a") + phase.format(vector))
        assert load_skill(tmp_path / "a.yaml") == load_skill(tmp_path / "b.yaml")
    (tmp_path / "c.yaml").write_text(head.format("c") + phase.format("squishy"))
    with pytest.raises(ValueError, match="stiffness 'squishy': no such profile"):
        load_skill(tmp_path / "c.yaml")
