"""The playing and execution pathways with the physics-free fake robot (learning.fake_robot):
the scheduler's logic, determinism, resume, divergence handling, parallel database."""

import dataclasses as dc
import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from learning.config import PlayConfig, PlayError
from learning.execution import execute
from learning.fake_robot import FakeRobotFactory
from learning.policy import dominant_sensing, learned_mapping, success_curve
from learning.session import play
from robotplay.parallel import run_tasks
from robotplay.store import ExperimentStore
from tasks import load_task

TASK = load_task("book_grasp")
TRUTH = {"binding": "nothing", "top": "rotate_270", "open": "rotate_180",
         "bottom": "rotate_90"}


def run_play(tmp_path, name="run", factory=None, task=TASK, **cfg):
    cfg.setdefault("samples_per_state", 5)
    cfg.setdefault("rollouts", 30)
    cfg.setdefault("seed", 3)
    config = PlayConfig.for_task(task, **cfg)
    store = ExperimentStore.create(tmp_path / name, config.to_dict(), task.to_dict())
    out = play(task, config, factory or FakeRobotFactory(task), store, progress=False)
    return config, store, out


@pytest.fixture(scope="module")
def learned(tmp_path_factory):
    """One longer session shared by several tests."""
    return run_play(tmp_path_factory.mktemp("learned"), samples_per_state=6, rollouts=90,
                    seed=1)


def test_session_learns_the_fake_physics(learned):
    config, store, out = learned
    assert out.rollouts_done == 90
    assert dominant_sensing(out.ecm) == "slide"
    assert learned_mapping(out.ecm) == TRUTH
    assert out.learned and out.learned_at is not None
    assert store.get_meta("learned_at") == out.learned_at
    assert out.trained["slide"].cv_accuracy == 1.0
    assert out.trained["press"].score < out.trained["slide"].score
    assert out.trained["poke"].score < out.trained["slide"].score
    # the database: 6 books x 4 states x 3 actions, robot-prepared after the first
    samples = store.samples()
    assert len(samples) == 6 * 4 * 3
    assert {x.prepared_by for x in samples if x.step == 0} == {"supervisor"}
    assert {x.prepared_by for x in samples if x.step > 0} == {"robot"}
    assert [p.skill for p in store.preps()] == ["rotate_90"] * 6 * 3
    rolls = store.rollouts()
    assert [r.index for r in rolls] == list(range(90))
    assert np.mean([r.success for r in rolls[-20:]]) >= 0.8
    # the experimenter's records: perception against the measured state
    assert np.mean([r.predicted_state == r.measured_state for r in rolls]) == 1.0
    assert all(r.updated and r.healthy for r in rolls)


def test_initial_ecm_from_scores_and_config(tmp_path):
    config, store, out = run_play(tmp_path, rollouts=0, h_init=50.0, alpha=10.0,
                                  reward_success=500.0, reward_failure=-7.0, gamma=0.01)
    ecm = store.ecm_snapshot(0)
    assert ecm.h_init == 50.0
    assert (ecm.reward_success, ecm.reward_failure, ecm.gamma) == (500.0, -7.0, 0.01)
    for a, t in out.trained.items():
        assert ecm.root_weights()[a] == pytest.approx(np.exp(10.0 * max(0, t.cv_accuracy
                                                                         - 0.25)))
    assert ecm.preparatory_skills == tuple(TASK.preparatory)
    assert all(w == 50.0 for w in ecm.weights("slide", "top").values())


def test_too_few_books_to_cross_validate_store_no_confusion(tmp_path):
    _, _, out = run_play(tmp_path, samples_per_state=1, rollouts=0)
    for t in out.trained.values():
        assert t.n_splits == 0 and t.confusion == [] and t.cv_accuracy == 0.25


def test_same_seed_same_ecm_other_seed_differs(tmp_path):
    a = run_play(tmp_path, "a", rollouts=15)[1].ecm_json()
    b = run_play(tmp_path, "b", rollouts=15)[1].ecm_json()
    c = run_play(tmp_path, "c", rollouts=15, seed=4)[1].ecm_json()
    assert a == b
    assert a != c


def test_resume_in_process_gives_the_uninterrupted_result(tmp_path):
    config = PlayConfig.for_task(TASK, samples_per_state=4, rollouts=25, seed=5)
    ref = run_play(tmp_path, "ref", samples_per_state=4, rollouts=25, seed=5)[1]
    store = ExperimentStore.create(tmp_path / "cut", config.to_dict(), TASK.to_dict())
    play(TASK, config, FakeRobotFactory(TASK), store, stop_after=7, progress=False)
    assert store.n_rollouts() == 7
    store.close()
    store = ExperimentStore.open(tmp_path / "cut")
    play(store.task(), config, FakeRobotFactory(TASK), store, progress=False)
    assert store.ecm_json() == ref.ecm_json()
    assert [r.meta() | {"wall_seconds": 0} for r in store.rollouts()] == \
        [r.meta() | {"wall_seconds": 0} for r in ref.rollouts()]


def test_resume_may_extend_the_rollouts(tmp_path):
    short = PlayConfig.for_task(TASK, samples_per_state=3, rollouts=5, seed=6)
    store = ExperimentStore.create(tmp_path / "ext", short.to_dict(), TASK.to_dict())
    play(TASK, short, FakeRobotFactory(TASK), store, progress=False)
    play(TASK, dc.replace(short, rollouts=9), FakeRobotFactory(TASK), store, progress=False)
    ref = run_play(tmp_path, "ref", samples_per_state=3, rollouts=9, seed=6)[1]
    assert store.ecm_json() == ref.ecm_json()


def test_diverged_rollout_is_a_stored_failure_and_the_session_goes_on(tmp_path):
    config, store, out = run_play(tmp_path, rollouts=8,
                                  factory=FakeRobotFactory(TASK, diverge_rollouts=(2, 5)))
    rolls = store.rollouts()
    assert len(rolls) == 8
    for i in (2, 5):
        r = rolls[i]
        assert not r.healthy and not r.success and not r.updated
        assert "diverged" in r.failure_reason and r.failure_reason.startswith("book_grasp")
        assert r.sensing and r.preparatory  # the walk got that far
    assert len(out.ecm.history) == 6  # diverged roll-outs do not update the ECM
    # the snapshot after a diverged roll-out keeps the weights but not the generator state
    before, after = store.ecm_snapshot(2).to_dict(), store.ecm_snapshot(3).to_dict()
    assert before["weights"] == after["weights"] and before["rng"] != after["rng"]


class _Broken(FakeRobotFactory):
    """A robot whose complex skill has a programming error."""

    def __call__(self, seed, record=False):
        robot = super().__call__(seed, record)
        robot.reward = lambda run: 1 / 0
        return robot


def test_a_programming_error_in_a_rollout_raises(tmp_path):
    with pytest.raises(ZeroDivisionError):
        run_play(tmp_path, rollouts=3, factory=_Broken(TASK))


def test_missing_skills_give_clear_errors(tmp_path):
    with pytest.raises(PlayError, match=r"skill\(s\) \['book_grasp'\] not in the skill library"):
        run_play(tmp_path, "a", factory=FakeRobotFactory(TASK, without=("book_grasp",)))
    # without rotate_90 the robot cannot prepare the database states itself...
    no_rot = dc.replace(TASK, robot_preparation="", preparatory=["rotate_180", "nothing"],
                        fake=dc.replace(TASK.fake, transitions={}))
    with pytest.raises(PlayError, match="no robot_preparation.*supervisor"):
        run_play(tmp_path, "b", task=no_rot, db_mode="robot")
    # ...but a supervisor can (the default for such a task)
    _, store, out = run_play(tmp_path, "c", task=no_rot, rollouts=3)
    assert out.ecm.preparatory_skills == ("rotate_180", "nothing")
    assert {x.prepared_by for x in store.samples()} == {"supervisor"}
    with pytest.raises(PlayError, match="unknown field"):
        PlayConfig.from_dict({"lambda": 3})
    with pytest.raises(PlayError, match="db_mode"):
        PlayConfig(db_mode="robots")


def test_stop_when_learned(tmp_path):
    config, store, out = run_play(tmp_path, samples_per_state=4, rollouts=400,
                                  stop_when_learned=True, window=10, threshold=0.9)
    assert out.learned
    assert out.rollouts_done == out.learned_at + 1 < 400
    assert out.ecm.success_rate(10) >= 0.9


def test_process_pool_database_equals_serial(tmp_path):
    config = PlayConfig.for_task(TASK, samples_per_state=3, rollouts=4, seed=8)
    serial = ExperimentStore.create(tmp_path / "serial", config.to_dict(), TASK.to_dict())
    play(TASK, config, FakeRobotFactory(TASK), serial, progress=False)
    pool = ExperimentStore.create(tmp_path / "pool", config.to_dict(), TASK.to_dict())
    play(TASK, config, FakeRobotFactory(TASK), pool, runner=run_tasks, workers=2,
         progress=False)
    a, b = serial.samples(), pool.samples()
    assert [(x.book, x.step, x.action, x.label) for x in a] == \
        [(x.book, x.step, x.action, x.label) for x in b]
    for x, y in zip(a, b, strict=True):
        for arm in x.log:
            for key in x.log[arm]:
                np.testing.assert_array_equal(x.log[arm][key], y.log[arm][key])
    assert serial.ecm_json() == pool.ecm_json()


def test_execution_pathway_on_the_stored_model(learned):
    config, store, _ = learned
    ecm, trained = store.latest_ecm(), store.load_classifiers()
    steps = []
    fake = FakeRobotFactory(TASK)
    for state in TRUTH:
        rec = execute(ecm, trained, fake, TASK, config, seed=11, state=state, greedy=True,
                      on_step=lambda kind, info: steps.append(kind))
        assert (rec.sensing, rec.predicted_state, rec.preparatory) == \
            ("slide", state, TRUTH[state])
        assert rec.measured_state == state and rec.state_after_prep == "binding"
        assert rec.success and not rec.updated
    assert steps[:5] == ["sensing", "perceived", "preparatory", "reward", "sensing"]
    assert len(store.latest_ecm().history) == 90  # execution learns nothing
    a = execute(ecm, trained, fake, TASK, config, seed=4)
    b = execute(ecm, trained, fake, TASK, config, seed=4)
    assert a.meta() | {"wall_seconds": 0} == b.meta() | {"wall_seconds": 0}
    with pytest.raises(PlayError, match="unknown state"):
        execute(ecm, trained, fake, TASK, config, state="upside-down")
    with pytest.raises(PlayError, match="not in the skill library"):
        execute(ecm, trained, FakeRobotFactory(TASK, without=("rotate_90",)), TASK, config)


def test_success_curve():
    assert success_curve([1, 0, 1, 1], window=2) == [1.0, 0.5, 0.5, 1.0]
    assert success_curve([0, 1, 1], window=20) == [0.0, 0.5, pytest.approx(2 / 3)]


def test_pathways_import_without_pydrake():
    code = textwrap.dedent("""
        import sys

        class BlockDrake:
            def find_spec(self, name, path=None, target=None):
                if name == "pydrake" or name.startswith("pydrake."):
                    raise ModuleNotFoundError("pydrake is blocked", name=name)

        sys.meta_path.insert(0, BlockDrake())
        import learning.classifiers, learning.execution, learning.fake_robot, learning.session
        import tasks, tasks.vocabulary
        assert not [m for m in sys.modules if m.startswith("pydrake")]
        print("ok")
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_config_round_trip_and_task_defaults():
    c = PlayConfig.for_task(TASK, gamma=0.001, reward_success=10000.0)
    assert PlayConfig.from_dict(json.loads(json.dumps(c.to_dict()))) == c
    assert c.alpha == TASK.learning.alpha and c.task == "book_grasp"


def test_batched_rollouts_learn_and_do_not_depend_on_the_runner(tmp_path):
    _, serial, out = run_play(tmp_path, "serial", rollouts=40, batch=4, samples_per_state=4)
    assert learned_mapping(out.ecm)["binding"] == "nothing"
    assert all(r.updated for r in serial.rollouts() if r.healthy)
    config = PlayConfig.for_task(TASK, samples_per_state=4, rollouts=40, seed=3, batch=4)
    pool = ExperimentStore.create(tmp_path / "pool", config.to_dict(), TASK.to_dict())
    play(TASK, config, FakeRobotFactory(TASK), pool, runner=run_tasks, workers=2,
         progress=False)
    assert pool.ecm_json() == serial.ecm_json()
    # roll-outs of one batch walk on the same snapshot: the 4 walks of batch 1 start from
    # the ECM after roll-out 3, whatever roll-outs 4..6 did
    first = [r.meta() | {"wall_seconds": 0} for r in serial.rollouts()[4:8]]
    assert first == [r.meta() | {"wall_seconds": 0} for r in pool.rollouts()[4:8]]
    # batch 1 differs from sequential play (the walks are drawn from other streams)
    _, seq, _ = run_play(tmp_path, "seq", rollouts=40, samples_per_state=4)
    assert seq.ecm_json() != serial.ecm_json()


def test_batched_session_resumed_mid_batch_gives_the_uninterrupted_result(tmp_path):
    config = PlayConfig.for_task(TASK, samples_per_state=3, rollouts=20, seed=9, batch=4)
    ref = ExperimentStore.create(tmp_path / "ref", config.to_dict(), TASK.to_dict())
    play(TASK, config, FakeRobotFactory(TASK), ref, progress=False)
    cut = ExperimentStore.create(tmp_path / "cut", config.to_dict(), TASK.to_dict())
    play(TASK, config, FakeRobotFactory(TASK), cut, stop_after=6, progress=False)
    assert cut.n_rollouts() == 6  # in the middle of batch 1 (roll-outs 4..7)
    play(TASK, config, FakeRobotFactory(TASK), cut, progress=False)
    assert cut.ecm_json() == ref.ecm_json()
    assert [r.meta() | {"wall_seconds": 0} for r in cut.rollouts()] == \
        [r.meta() | {"wall_seconds": 0} for r in ref.rollouts()]


def test_active_agent_explores_learns_and_resumes_exactly(tmp_path):
    config = PlayConfig.for_task(TASK, samples_per_state=4, rollouts=60, seed=2,
                                 agent="active")
    ref = ExperimentStore.create(tmp_path / "ref", config.to_dict(), TASK.to_dict())
    out = play(TASK, config, FakeRobotFactory(TASK), ref, progress=False)
    rolls = ref.rollouts()
    assert learned_mapping(out.ecm)["binding"] == "nothing"
    explored = [r for r in rolls if r.exploration]
    assert explored  # bored at a learned state: an exploration path ran
    moves = TASK.to_dict()["fake"]["transitions"]
    for r in explored:  # each step of the path was sensed again
        skills = [s["skill"] for s in r.steps]
        assert skills.count(r.sensing) >= len(r.exploration) + 1
        state = r.measured_state  # the final sensing saw the state the path led to
        for skill in r.exploration:
            state = moves.get(skill, {}).get(state, state)
        assert r.sensed_state == state
    assert all(r.sensed_state == r.measured_state for r in rolls if not r.exploration)
    assert any(r.sensed_state != r.measured_state for r in explored)
    model = ref.get_meta("active_agent")["environment_model"]
    assert model and ref.get_meta("active_agent")["ecm"] == out.ecm.to_dict()
    cut = ExperimentStore.create(tmp_path / "cut", config.to_dict(), TASK.to_dict())
    play(TASK, config, FakeRobotFactory(TASK), cut, stop_after=25, progress=False)
    cut.close()
    cut = ExperimentStore.open(tmp_path / "cut")
    play(TASK, config, FakeRobotFactory(TASK), cut, progress=False)
    assert cut.ecm_json() == ref.ecm_json()
    assert cut.get_meta("active_agent") == ref.get_meta("active_agent")
    with pytest.raises(PlayError, match="batch must be 1"):
        PlayConfig.for_task(TASK, agent="active", batch=2)
