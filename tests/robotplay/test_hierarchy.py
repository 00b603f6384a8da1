"""Skill hierarchies on the fake robot: sub-skills first, one store per task, the learned
grasps joining each placement's ECM behind the weigh gate, resume and reuse, execution."""

import json

import numpy as np
import pytest

from robotplay.cli import main
from robotplay.store import ExperimentStore

ARGS = ["--robot", "fake", "--samples-per-state", "5", "--rollouts", "60", "--seed", "2",
        "--quiet", "--no-record"]


def hierarchy(out, *extra) -> int:
    return main(["hierarchy", "--goal", "lean_against_wall", "--goal", "drop_into_box",
                 *ARGS, *extra, "--out", str(out)])


@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    out = tmp_path_factory.mktemp("hierarchy")
    assert hierarchy(out) == 0
    return out


def test_grasps_are_learned_first_and_join_the_placements(tree):
    doc = json.loads((tree / "hierarchy.json").read_text())
    # the placements' grasp tasks: the grasps on the books the placements draw
    assert list(doc["tasks"]) == ["book_grasp_nominal", "handover_grasp_nominal",
                                  "lean_against_wall", "drop_into_box"]
    assert (tree / "hierarchy.png").is_file()
    for name in doc["tasks"]:
        assert (tree / name / "experiment.sqlite").is_file()
    assert doc["tasks"]["book_grasp_nominal"]["learned"]
    assert doc["tasks"]["handover_grasp_nominal"]["learned"]
    lean = doc["tasks"]["lean_against_wall"]
    # The tabletop grasp holds the book by its binding from every state; the handover grasp
    # off-centre (a grip no lean stands from), so lean learns the tabletop grasp everywhere
    # (the paper's Fig. 6), the drop either.
    assert set(lean["learned_mapping"].values()) == {"book_grasp"}
    for probs in lean["probabilities"].values():
        assert set(probs) == {"book_grasp", "handover_grasp"}  # the gate: grasps only
    with ExperimentStore.open(tree / "lean_against_wall") as store:
        recs = store.rollouts()
    rate = {g: np.mean([r.success for r in recs if r.preparatory == g])
            for g in ("book_grasp", "handover_grasp")}
    assert rate["book_grasp"] > rate["handover_grasp"]
    drop = doc["tasks"]["drop_into_box"]
    assert drop["success_last_20"] >= 0.8  # either grasp serves


def test_a_placement_rollout_weighs_then_runs_a_learned_grasp_pathway(tree):
    with ExperimentStore.open(tree / "lean_against_wall") as store:
        assert store.get_meta("joined") == ["book_grasp", "handover_grasp"]
        rec = store.rollout(10, with_logs=False)
    assert rec.holding is False and rec.preparatory in ("book_grasp", "handover_grasp")
    names = [s["skill"] for s in rec.steps]
    assert names[0] == "weigh" and names[-1] == "lean_against_wall"
    sub = next(s for s in rec.steps if s["skill"] == rec.preparatory)
    parts = [p["skill"] for p in sub["parts"]]  # its own sensing, preparation and grasp
    assert parts[0] in ("slide", "poke", "press") and parts[-1] == rec.preparatory
    assert set(sub["choices"]) >= {"sensing", "predicted_state", "preparatory", "grasped"}


def test_running_again_reuses_finished_tasks(tree):
    before = {n: ExperimentStore.open(tree / n).n_rollouts() for n in
              ("book_grasp_nominal", "lean_against_wall")}
    doc0 = json.loads((tree / "hierarchy.json").read_text())
    reports = {n: (tree / n / "summary.json").stat().st_mtime_ns for n in before}
    assert hierarchy(tree) == 0
    assert json.loads((tree / "hierarchy.json").read_text()) == doc0
    # reused as they are: their reports are not written again
    assert {n: (tree / n / "summary.json").stat().st_mtime_ns for n in before} == reports
    for n, k in before.items():
        assert ExperimentStore.open(tree / n).n_rollouts() == k


def _executions(tree, goal: str, capsys, *extra: str) -> list[dict]:
    runs = []
    for state in ("open", "top", "bottom", "binding"):
        for seed in (3, 4, 5):
            assert main(["execute", "--model", str(tree / goal), "--state", state, "--seed",
                         str(seed), "--json", *extra]) == 0
            runs.append(json.loads(capsys.readouterr().out))
    return runs


def test_execute_a_placement_runs_its_learned_grasp(tree, capsys):
    """Execution runs a learned grasp's own pathway before the placement: the tabletop
    grasp's preparation turns the binding to the robot; the fake handover grasp's
    off-centre pinch never lets the lean stand (as on the simulated robot), while the drop
    takes either grasp."""
    lean = _executions(tree, "lean_against_wall", capsys)
    assert any(r["success"] for r in lean if r["preparatory"] == "book_grasp")
    for r in lean:
        if r["preparatory"] == "book_grasp" and r["success"]:
            assert r["true_state_after_prep"] == "binding"
        if r["preparatory"] == "handover_grasp":
            assert not r["success"]
    drop = _executions(tree, "drop_into_box", capsys, "--greedy")  # its mapping uses both
    assert {r["preparatory"] for r in drop if r["success"]} == {"book_grasp", "handover_grasp"}


def test_a_new_task_can_start_with_another_sessions_database(tree, tmp_path, capsys):
    out = tmp_path / "lean_only"
    out.mkdir()
    for grasp in ("book_grasp_nominal", "handover_grasp_nominal"):  # finished: reused
        (out / grasp).symlink_to(tree / grasp)
    argv = ["hierarchy", "--goal", "lean_against_wall", *ARGS, "--out", str(out)]
    source = tree / "drop_into_box"  # the same book world, states, sensing and sizes
    assert main([*argv, "--database-from", f"lean_against_wall={source}"]) == 0
    with ExperimentStore.open(out / "lean_against_wall") as b, ExperimentStore.open(source) as a:
        assert b.get_meta("database_from")["path"] == source.name
        assert b.sample_keys() == a.sample_keys() and b.n_rollouts() == 60
    capsys.readouterr()
    assert main([*argv, "--database-from", f"box_place={source}"]) == 2
    assert "not a task these goals learn" in capsys.readouterr().err
    assert main([*argv, "--database-from", "nonsense"]) == 2
    assert "expected TASK=DIR" in capsys.readouterr().err


def test_a_goal_without_a_learned_grasp_is_skipped(tmp_path):
    out = tmp_path / "short"
    assert main(["hierarchy", "--goal", "drop_into_box", "--robot", "fake",
                 "--samples-per-state", "3", "--rollouts", "5", "--seed", "1", "--quiet",
                 "--no-record", "--out", str(out)]) == 0
    doc = json.loads((out / "hierarchy.json").read_text())
    assert "skipped" in doc["tasks"]["drop_into_box"]  # 5 roll-outs: no grasp reached 0.9
    assert not (out / "drop_into_box").exists()


def test_goal_must_require_a_grasp(tmp_path, capsys):
    assert main(["hierarchy", "--goal", "book_grasp", *ARGS, "--out", str(tmp_path)]) != 0
    assert "requires no grasp" in capsys.readouterr().err


def test_the_gate_runs_the_placement_directly_when_the_book_is_held():
    from learning.config import PlayConfig
    from learning.ecm import ECM
    from learning.fake_robot import FakeRobotFactory
    from learning.hierarchy import HierarchyFactory
    from learning.rollout import rollout
    from tasks import load_task

    goal, grasp = load_task("drop_into_box"), load_task("book_grasp")

    class HeldFactory(FakeRobotFactory):  # the supervisor hands the book over
        def __call__(self, seed, record=False):
            robot = super().__call__(seed, record)
            place = robot.place

            def place_held(state, rng):
                place(state, rng)
                robot.held = "spine"
            robot.place = place_held
            return robot

    ecm = ECM("drop_into_box", requires_grasp=True, seed=0)
    ecm.add_sensing_action("slide", goal.state_names, 10.0)
    grasp_ecm = ECM("book_grasp", grasps=True, window=1, threshold=0.5)
    grasp_ecm.history = [True]
    ecm.add_complex_skill(grasp_ecm)
    trained = {"slide": _ConstantClassifier("binding")}
    factory = HierarchyFactory(HeldFactory(goal, subtasks=(grasp,)), {})
    rec = rollout(0, ecm, trained, factory, goal, PlayConfig.for_task(goal))
    assert rec.holding is True and rec.preparatory is None
    assert [s["skill"] for s in rec.steps] == ["weigh", "slide", "drop_into_box"]
    assert rec.success


class _ConstantClassifier:
    def __init__(self, label):
        self.label = label

    def predict_log(self, log):
        assert np.asarray(log["right"]["F"]).ndim == 2
        return self.label


def test_a_grasp_whose_skill_is_missing_is_skipped_and_the_goal_uses_the_other(
        tmp_path, monkeypatch):
    """A grasp whose skill is not in the library (here: the library check is told that the
    handover skill is missing): the hierarchy says so and goes on with the tabletop grasp."""
    import robotplay.hierarchy as h

    real = h._missing_skills

    def missing(kind, task):
        return (["handover_grasp"] if task.name == "handover_grasp_nominal"
                else real(kind, task))

    monkeypatch.setattr(h, "_missing_skills", missing)
    assert main(["hierarchy", "--goal", "drop_into_box", *ARGS, "--out", str(tmp_path)]) == 0
    doc = json.loads((tmp_path / "hierarchy.json").read_text())
    assert "not in the skill library" in doc["tasks"]["handover_grasp_nominal"]["skipped"]
    with ExperimentStore.open(tmp_path / "drop_into_box") as store:
        assert store.get_meta("joined") == ["book_grasp"]
    assert set(doc["tasks"]["drop_into_box"]["learned_mapping"].values()) == {"book_grasp"}
