"""``robotplay play`` / ``execute``: outputs, errors, kill -9 + --resume, Ray and process-pool
runners (fake robot), and one small end-to-end session on the simulated robot."""

import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from robotplay.cli import main
from robotplay.store import FILENAME, ExperimentStore

FAKE = ["play", "--robot", "fake", "--quiet"]


def play_cli(*argv) -> int:
    return main([*FAKE, *map(str, argv)])


@pytest.fixture(scope="module")
def model(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli") / "run"
    assert play_cli("--samples-per-state", 5, "--rollouts", 70, "--seed", 1, "--out", out) == 0
    return out


def test_play_writes_store_summary_figures_recordings(model):
    s = json.loads((model / "summary.json").read_text())
    for key in ("success_last_20", "success_curve", "dominant_sensing", "learned_mapping",
                "wall_seconds", "learned", "rollouts_done"):
        assert key in s
    assert s["dominant_sensing"] == "slide"
    assert s["learned_mapping"] == {"binding": "nothing", "top": "rotate_270",
                                    "open": "rotate_180", "bottom": "rotate_90"}
    assert s["success_last_20"] >= 0.8 and len(s["success_curve"]) == 70
    assert set(s["wall_seconds"]) >= {"database", "training", "rollouts", "total"}
    for f in ("experiment.sqlite", "ecm.json", "success.png", "ecm.png", "profiles_slide.png",
              "confusion.png", "rollout_first.html", "rollout_last.html"):
        assert (model / f).is_file(), f
    assert s["recordings"]["first"] == {"rollout": 0, "live": True,
                                        "path": "rollout_first.html"}
    assert s["task"] == "book_grasp" and s["complex_skill"] == "book_grasp"
    assert str(model) not in json.dumps(s)  # no absolute paths in the results
    assert s["recordings"]["last"]["rollout"] == 69 and s["recordings"]["last"]["live"]
    assert json.loads((model / "ecm.json").read_text())["skill"] == "book_grasp"


def test_execute_prints_each_step(model, capsys, tmp_path):
    rec = tmp_path / "exec.html"
    assert main(["execute", "--model", str(model), "--state", "top", "--seed", "2",
                 "--greedy", "--record", str(rec)]) == 0
    out = capsys.readouterr().out
    assert "sensing action:    slide" in out and "predicted state:   top" in out
    assert "preparatory skill: rotate_270" in out and "reward:            success" in out
    assert rec.is_file()
    assert main(["execute", "--model", str(model), "--seed", "5", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    truth = {"binding": "nothing", "top": "rotate_270", "open": "rotate_180",
             "bottom": "rotate_90"}
    assert doc["sensing"] == "slide" and doc["predicted_state"] == doc["true_state"]
    assert doc["preparatory"] == truth[doc["predicted_state"]] and doc["success"]


def test_user_errors(model, tmp_path, capsys):
    def err(argv):
        assert main(argv) == 2
        return capsys.readouterr().err

    assert "unknown task 'nope' (known: book_grasp" in err([*FAKE, "--task", "nope", "--out",
                                                            str(tmp_path / "a")])
    assert not (tmp_path / "a" / FILENAME).exists()
    assert "task file not found" in err([*FAKE, "--task", str(tmp_path / "t.yaml"), "--out",
                                         str(tmp_path / "a")])
    bad_task = _write(tmp_path / "bad.yaml", "name: x\nstates: [{name: a}, {name: b}]\n"
                                             "colour: red\n")
    assert "bad.yaml" in err([*FAKE, "--task", str(bad_task), "--out", str(tmp_path / "a")])
    assert "already holds a session" in err([*FAKE, "--out", str(model)])
    assert "differ from the stored run: seed=9" in err([*FAKE, "--resume", "--seed", "9",
                                                        "--out", str(model)])
    assert "holds no experiment store" in err([*FAKE, "--resume", "--out", str(tmp_path)])
    assert "does not exist" in err(["execute", "--model", str(tmp_path / "missing")])
    bad = tmp_path / "bad"
    bad.mkdir()
    (bad / FILENAME).write_bytes(b"garbage" * 1000)
    assert "not a robotplay experiment store" in err(["execute", "--model", str(bad)])
    assert "not a state of task 'book_grasp'" in err(["execute", "--model", str(model),
                                                      "--state", "sideways"])
    assert "unknown field" in err([*FAKE, "--config", str(_write(tmp_path / "c.json",
                                                                 '{"lamda": 1}')),
                                   "--out", str(tmp_path / "c")])


def test_database_from_reuses_the_samples_and_runs_training_and_rollouts_anew(
        model, tmp_path, capsys):
    out = tmp_path / "reuse"
    assert play_cli("--samples-per-state", 5, "--rollouts", 12, "--seed", 4,
                    "--database-from", model, "--no-record", "--out", out) == 0
    assert "haptic database of 5 books taken from" in capsys.readouterr().out
    with ExperimentStore.open(model) as a, ExperimentStore.open(out) as b:
        assert b.sample_keys() == a.sample_keys()
        for x, y in zip(a.samples(), b.samples(), strict=True):
            np.testing.assert_array_equal(x.log["right"]["F"], y.log["right"]["F"])
        assert b.preps() == a.preps()
        prov = b.get_meta("database_from")
        assert prov["books"] == 5 and prov["source_seed"] == 1
        assert prov["path"] == model.name
        assert b.n_rollouts() == 12 and b.has_training()
        assert "database" not in b.get_meta("wall_seconds")  # nothing simulated here
    assert json.loads((out / "summary.json").read_text())["database"]["taken_from"] == prov

    def err(argv):
        assert main(argv) == 2
        return capsys.readouterr().err

    e = err([*FAKE, "--samples-per-state", "4", "--database-from", str(model),
             "--out", str(tmp_path / "other")])
    assert "made with other settings: samples_per_state=4 (source 5)" in e
    other_task = _write(tmp_path / "poke_only.yaml", _task_yaml(sensing=["poke"]))
    e = err([*FAKE, "--task", str(other_task), "--samples-per-state", "5", "--database-from",
             str(model), "--out", str(tmp_path / "other")])
    assert "task.sensing" in e
    assert not (tmp_path / "other" / FILENAME).exists()  # nothing half-made is left
    assert "does not exist" in err([*FAKE, "--database-from", str(tmp_path / "nope"),
                                    "--out", str(tmp_path / "x")])
    assert "cannot be combined with --resume" in err([*FAKE, "--resume", "--database-from",
                                                      str(model), "--out", str(out)])


def test_database_from_an_older_store_whose_task_lacks_fields_added_since(model, tmp_path):
    """A store written before a task field existed (here world.scene/item/aside and the
    states' lid) is read with today's defaults, so its database stays reusable."""
    import shutil
    old = tmp_path / "old"
    shutil.copytree(model, old)
    with ExperimentStore.open(old) as st:
        task = st.get_meta("task")
        for k in ("scene", "item", "aside"):
            task["world"].pop(k)
        for state in task["states"]:
            state.pop("lid")
        st.set_meta("task", task)
    out = tmp_path / "reuse_old"
    assert play_cli("--samples-per-state", 5, "--rollouts", 3, "--seed", 4,
                    "--database-from", old, "--no-record", "--out", out) == 0
    with ExperimentStore.open(out) as b:
        assert b.get_meta("database_from")["books"] == 5


def _write(path: Path, text: str) -> Path:
    path.write_text(text)
    return path


def _task_yaml(**changes) -> str:
    """The book_grasp task with some fields changed, as a YAML document."""
    import yaml

    from tasks import load_task

    doc = load_task("book_grasp").to_dict()
    doc.update(changes)
    if "sensing" in changes:
        doc["fake"]["sensing"] = {a: g for a, g in doc["fake"]["sensing"].items()
                                  if a in changes["sensing"]}
    return yaml.safe_dump(doc)


def _count(out: Path, table: str) -> int:
    try:
        con = sqlite3.connect(f"file:{out / FILENAME}?mode=ro", uri=True, timeout=5)
        try:
            return con.execute(f"SELECT count(*) FROM {table}").fetchone()[0]
        finally:
            con.close()
    except sqlite3.Error:
        return 0


def _start(argv) -> subprocess.Popen:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    return subprocess.Popen([sys.executable, "-m", "robotplay.cli", *map(str, argv)], env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)


def _kill_when(proc: subprocess.Popen, cond, timeout: float = 60.0) -> None:
    t0 = time.monotonic()
    while not cond():
        assert proc.poll() is None, proc.stderr.read().decode()
        assert time.monotonic() - t0 < timeout, "condition not reached"
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait()


def test_kill9_during_database_and_rollouts_then_resume(tmp_path):
    args = ["--samples-per-state", 6, "--rollouts", 40, "--seed", 7, "--no-record"]
    ref = tmp_path / "ref"
    assert play_cli(*args, "--out", ref) == 0
    cut = tmp_path / "cut"
    base = [*FAKE, *args, "--out", cut]
    # the database on a process pool, as the simulated robot runs it
    p = _start([*base, "--workers", 2, "--fake-options", '{"delay": 0.03}'])
    _kill_when(p, lambda: _count(cut, "books") >= 2)
    assert 2 <= _count(cut, "books") < 6 and _count(cut, "rollouts") == 0
    p = _start([*base, "--resume"])
    _kill_when(p, lambda: _count(cut, "rollouts") >= 10)
    assert 10 <= _count(cut, "rollouts") < 40
    assert play_cli(*args, "--resume", "--out", cut) == 0
    with ExperimentStore.open(ref) as a, ExperimentStore.open(cut) as b:
        assert a.counts() == b.counts()
        assert a.sample_keys() == b.sample_keys()  # every sample exactly once
        sa, sb = a.samples(), b.samples()
        for x, y in zip(sa, sb, strict=True):
            np.testing.assert_array_equal(x.log["right"]["F"], y.log["right"]["F"])
        strip = [{**r.meta(), "wall_seconds": 0} for r in a.rollouts()]
        assert strip == [{**r.meta(), "wall_seconds": 0} for r in b.rollouts()]
        assert a.ecm_json() == b.ecm_json()
    assert (ref / "ecm.json").read_text() == (cut / "ecm.json").read_text()


def test_ray_and_process_pool_runners_equal_serial():
    pytest.importorskip("ray")
    from learning.config import PlayConfig, book_seed
    from learning.database import collect_book
    from learning.fake_robot import FakeRobotFactory
    from robotplay.parallel import run_tasks, shutdown_ray
    from tasks import load_task

    task = load_task("book_grasp")
    cfg = PlayConfig(samples_per_state=3)
    args = [(FakeRobotFactory(task), b, book_seed(3, b), task, cfg) for b in range(3)]
    serial = run_tasks(collect_book, args, 1)
    pool = run_tasks(collect_book, args, 2)
    seen = []
    try:
        ray = run_tasks(collect_book, args, 2, ray="local", on_result=lambda i, r: seen.append(i))
    finally:
        shutdown_ray()
    assert sorted(seen) == [0, 1, 2]
    for other in (pool, ray):
        for a, b in zip(serial, other, strict=True):
            assert [(x.book, x.step, x.action, x.label) for x in a.samples] == \
                [(x.book, x.step, x.action, x.label) for x in b.samples]
            for x, y in zip(a.samples, b.samples, strict=True):
                np.testing.assert_array_equal(x.log["left"]["F"], y.log["left"]["F"])


# ---- the simulated robot ----------------------------------------------------------------
@pytest.mark.slow
def test_sim_play_end_to_end(tmp_path):
    """A tiny session on the simulated robot (~70 s CPU): a task with poke only, one
    supervisor-prepared book (too few to cross-validate: chance accuracy), one roll-out.
    (The recordings' replay path is tested with the fake robot; ``make demo`` records.)"""
    out = tmp_path / "sim"
    task = _write(tmp_path / "poke_only.yaml", _task_yaml(sensing=["poke"]))
    assert main(["play", "--task", str(task), "--samples-per-state", "1", "--rollouts", "1",
                 "--mode", "supervisor", "--no-record", "--quiet", "--out", str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["rollouts_done"] == 1 and s["dominant_sensing"] == "poke"
    assert set(s["learned_mapping"]) == {"binding", "top", "open", "bottom"}
    with ExperimentStore.open(out) as store:
        assert store.counts()["samples"] == 4
        assert [x.label for x in store.samples()] == ["binding", "top", "open", "bottom"]
        assert all(x.healthy and len(x.log["right"]["t"]) > 10 for x in store.samples())
        r = store.rollout(0)
        assert r.healthy, r.failure_reason
        assert r.sensing == "poke" and r.measured_state == r.prepared_state
        assert [st["skill"] for st in r.steps] == ["poke", r.preparatory, "book_grasp"]


def test_demo_runs_a_short_play_session(tmp_path, capsys):
    out = tmp_path / "demo"
    argv = ["demo", "--robot", "fake", "--samples-per-state", "2", "--rollouts", "3",
            "--workers", "1", "--out", str(out)]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert f"summary:    {out / 'summary.json'}" in printed and "recording:" in printed
    # the demo plays book_grasp on its former, narrower books (robotplay/commands/demo.py)
    assert json.loads((out / "summary.json").read_text())["task"] == "book_grasp_nominal"


def test_execute_repeat_evaluates_in_parallel(model, capsys):
    argv = ["execute", "--model", str(model), "--repeat", "4", "--seed", "10", "--json"]
    assert main(argv) == 0
    serial = json.loads(capsys.readouterr().out)
    assert main([*argv, "--workers", "2"]) == 0
    assert json.loads(capsys.readouterr().out) == serial
    assert len(serial["runs"]) == 4
    assert serial["success_rate"] == sum(r["success"] for r in serial["runs"]) / 4


def test_missing_recordings_are_made_by_replay(tmp_path):
    out = tmp_path / "rep"
    assert play_cli("--samples-per-state", 2, "--rollouts", 4, "--no-record", "--out", out) == 0
    assert not (out / "rollout_first.html").exists()
    assert play_cli("--resume", "--out", out) == 0
    s = json.loads((out / "summary.json").read_text())
    assert [s["recordings"][k]["rollout"] for k in ("first", "last")] == [0, 3]
    assert s["recordings"]["first"]["reproduced"] and s["recordings"]["last"]["reproduced"]
    assert (out / "rollout_last.html").is_file()


def test_batched_session_on_ray_equals_the_process_pool(tmp_path):
    pytest.importorskip("ray")
    args = ["--samples-per-state", 3, "--rollouts", 12, "--batch", 3, "--workers", 2,
            "--seed", 5, "--no-record"]
    assert play_cli(*args, "--out", tmp_path / "pool") == 0
    assert play_cli(*args, "--ray", "local", "--out", tmp_path / "ray") == 0
    assert (tmp_path / "pool" / "ecm.json").read_text() == \
        (tmp_path / "ray" / "ecm.json").read_text()
    with ExperimentStore.open(tmp_path / "pool") as a, ExperimentStore.open(tmp_path / "ray") as b:
        strip = [{**r.meta(), "wall_seconds": 0} for r in a.rollouts()]
        assert strip == [{**r.meta(), "wall_seconds": 0} for r in b.rollouts()]
        assert a.config()["batch"] == 3
