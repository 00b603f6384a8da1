"""Bad input, through the CLI entry point: exit code 2, one line on stderr naming the
culprit, no traceback, and nothing created or changed by the refused command."""

from __future__ import annotations

import hashlib
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from robotplay.cli import main

TASKS = Path(__file__).resolve().parents[2] / "tasks"
HIERARCHY = Path(__file__).resolve().parents[2] / "benchmarks" / "results" / "hierarchy"
FAKE = ["--robot", "fake", "--quiet"]
PLAY = ["play", *FAKE, "--samples-per-state", "4", "--rollouts", "6"]


def _book_task(**edits: str) -> str:
    text = (TASKS / "book_grasp.yaml").read_text()
    for old, new in edits.items():
        assert old in text, old
        text = text.replace(old, new, 1)
    return text


FILES = {  # name -> content (bytes or str), written into the case's folder
    "binary.yaml": bytes(range(256)) * 8,
    "syntax.yaml": "name: broken\nworld: [\n  {a: 1\n",
    "rotate45.yaml": _book_task(**{"rotate_90, rotate_180": "rotate_45, rotate_180"}),
    "juggle.yaml": _book_task(**{"complex_skill: book_grasp": "complex_skill: juggle"}),
    "lick.yaml": _book_task(**{"[slide, poke, press]": "[slide, lick, press]"}),
    "unknown_key.yaml": _book_task(**{"name: book_grasp": "name: book_grasp\ncolour: red"}),
    "sensing_str.yaml": _book_task(**{"sensing: [slide, poke, press]": "sensing: slide"}),
    "width_str.yaml": _book_task(**{"width: [0.12, 0.22]": "width: wide"}),
    "width_item.yaml": _book_task(**{"width: [0.12, 0.22]": "width: [wide, 0.22]"}),
    "hinit.yaml": "h_init: lots\n",
    "unknown_field.yaml": "learning_rate: 3\n",
    "list.yaml": "- 1\n- 2\n",
    "afile": "not a folder\n",
    "damaged/experiment.sqlite": b"SQLite format 3\x00" + b"\xde\xad" * 4096,
    "empty/.keep": "",
}

# (name, argv with {d} for the case's folder, what the one line must contain)
CASES = [
    ("negative seed", [*PLAY, "--seed", "-1", "--out", "{d}/s"], "seed"),
    ("huge seed", [*PLAY, "--seed", str(2**64), "--out", "{d}/s"], "seed"),
    ("binary task file", [*PLAY, "--task", "{d}/binary.yaml", "--out", "{d}/s"],
     "binary.yaml: not a text"),
    ("YAML syntax error", [*PLAY, "--task", "{d}/syntax.yaml", "--out", "{d}/s"],
     "syntax.yaml: YAML syntax error at line"),
    ("missing task file", [*PLAY, "--task", "{d}/nope.yaml", "--out", "{d}/s"], "nope.yaml"),
    ("unknown task name", [*PLAY, "--task", "book_juggling", "--out", "{d}/s"],
     "unknown task 'book_juggling'"),
    ("unknown YAML key", [*PLAY, "--task", "{d}/unknown_key.yaml", "--out", "{d}/s"], "colour"),
    ("unknown preparatory skill (fake)", [*PLAY, "--task", "{d}/rotate45.yaml", "--out",
                                          "{d}/s"], "rotate_45"),
    ("unknown complex skill (fake)", [*PLAY, "--task", "{d}/juggle.yaml", "--out", "{d}/s"],
     "juggle"),
    ("unknown sensing action (fake)", [*PLAY, "--task", "{d}/lick.yaml", "--out", "{d}/s"],
     "lick"),
    ("--out is a file", [*PLAY, "--out", "{d}/afile"], "afile: is a file"),
    ("config: string for a number", [*PLAY, "--config", "{d}/hinit.yaml", "--out", "{d}/s"],
     "h_init"),
    ("config: unknown field", [*PLAY, "--config", "{d}/unknown_field.yaml", "--out", "{d}/s"],
     "learning_rate"),
    ("config: not a mapping", [*PLAY, "--config", "{d}/list.yaml", "--out", "{d}/s"],
     "expected a mapping"),
    ("config: missing file", [*PLAY, "--config", "{d}/nope.yaml", "--out", "{d}/s"],
     "--config"),
    ("workers 0", [*PLAY, "--workers", "0", "--out", "{d}/s"], "--workers 0"),
    ("negative roll-outs", [*PLAY, "--rollouts", "-1", "--out", "{d}/s"], "rollouts"),
    ("batch 0", [*PLAY, "--batch", "0", "--out", "{d}/s"], "batch"),
    ("no samples", [*PLAY, "--samples-per-state", "0", "--out", "{d}/s"], "samples_per_state"),
    ("unknown agent", [*PLAY, "--agent", "greedy", "--out", "{d}/s"], "--agent"),
    ("unknown robot", ["play", "--robot", "mars", "--out", "{d}/s"], "--robot"),
    ("not a number", [*PLAY, "--seed", "zero", "--out", "{d}/s"], "--seed"),
    ("missing --out", [*PLAY], "--out"),
    ("unknown command", ["juggle"], "juggle"),
    ("robot database for a supervisor task",
     [*PLAY, "--task", "box_place", "--mode", "robot", "--out", "{d}/s"], "robot_preparation"),
    ("resume without a store", [*PLAY, "--resume", "--out", "{d}/empty"],
     "holds no experiment store"),
    ("resume a damaged store", [*PLAY, "--resume", "--out", "{d}/damaged"], "damaged"),
    ("resume with database-from", [*PLAY, "--resume", "--database-from", "{d}/empty", "--out",
                                   "{d}/empty"], "cannot be combined"),
    ("database-from without a store", [*PLAY, "--database-from", "{d}/empty", "--out",
                                       "{d}/s"], "empty"),
    ("sense study of one sample", ["sense-study", *FAKE, "--samples-per-state", "1", "--out",
                                   "{d}/s"], "--samples-per-state 1"),
    ("sense study, negative trials", ["sense-study", *FAKE, "--samples-per-state", "4",
                                      "--trials-per-state", "-1", "--out", "{d}/s"],
     "--trials-per-state -1"),
    ("execute: no model folder", ["execute", "--model", "{d}/nope"], "nope"),
    ("execute: folder without a store", ["execute", "--model", "{d}/empty"],
     "holds no experiment store"),
    ("execute: damaged store", ["execute", "--model", "{d}/damaged"], "damaged"),
    ("hierarchy: unknown goal", ["hierarchy", *FAKE, "--goal", "juggle", "--out", "{d}/s"],
     "juggle"),
    ("hierarchy: database-from without '='", ["hierarchy", *FAKE, "--goal", "drop_into_box",
                                              "--database-from", "x", "--out", "{d}/s"],
     "expected TASK=DIR"),
    ("hierarchy: database-from a missing store",
     ["hierarchy", *FAKE, "--goal", "drop_into_box", "--database-from",
      "drop_into_box={d}/nope", "--out", "{d}/s"], "drop_into_box={d}/nope"),
    ("hierarchy: database-from another task",
     ["hierarchy", *FAKE, "--goal", "drop_into_box", "--database-from", "box_place={d}/empty",
      "--out", "{d}/s"], "box_place"),
    ("hierarchy: workers 0", ["hierarchy", *FAKE, "--goal", "drop_into_box", "--workers", "0",
                              "--out", "{d}/s"], "--workers 0"),
    ("report: not a session", ["report", "{d}/empty"], "no summary.json"),
    ("report: no folder", ["report", "{d}/nope"], "no such folder"),
    ("task: a string for a list", [*PLAY, "--task", "{d}/sensing_str.yaml", "--out", "{d}/s"],
     "sensing = 'slide': expected a list"),
    ("task: a word for a range", [*PLAY, "--task", "{d}/width_str.yaml", "--out", "{d}/s"],
     "world.ranges.width = 'wide': expected a list"),
    ("task: a word in a range", [*PLAY, "--task", "{d}/width_item.yaml", "--out", "{d}/s"],
     "world.ranges.width[0] = 'wide': expected a number"),
    ("execute: a store whose task was swapped", ["execute", "--robot", "fake", "--model",
                                                 "{d}/swapped"], "does not match"),
    ("execute: a placement without its grasps", ["execute", "--robot", "fake", "--model",
                                                 "{d}/lonely/drop_into_box"],
     "copy the whole hierarchy folder"),
    ("resume with another task", [*PLAY, "--resume", "--task", "box_place", "--out",
                                  "{d}/book"], "learns another task"),
    ("converge: unknown agent", ["converge", "--agent", "lazy", "--out", "{d}/s"],
     "unknown agent 'lazy'"),
    ("database-from another task's store", [*PLAY, "--database-from", "{d}/box", "--out",
                                            "{d}/s"], "box"),
]


@pytest.fixture(scope="module")
def box_store(tmp_path_factory):
    d = tmp_path_factory.mktemp("box") / "box"
    assert main(["sense-study", *FAKE, "--task", "box_place", "--samples-per-state", "2",
                 "--trials-per-state", "0", "--out", str(d)]) == 0
    return d


def _tree(d: Path) -> dict[str, str]:
    return {str(p.relative_to(d)): hashlib.sha1(p.read_bytes()).hexdigest()
            for p in sorted(d.rglob("*")) if p.is_file()}


@pytest.fixture(scope="module")
def book_store(tmp_path_factory):
    d = tmp_path_factory.mktemp("book") / "book"
    assert main([*PLAY, "--no-record", "--out", str(d)]) == 0
    return d


@pytest.fixture
def case_dir(tmp_path, box_store, book_store):
    import shutil

    from robotplay.store import ExperimentStore

    shutil.copytree(box_store, tmp_path / "box")
    shutil.copytree(book_store, tmp_path / "book")
    shutil.copytree(book_store, tmp_path / "swapped")
    with ExperimentStore.open(tmp_path / "swapped") as store:  # a box task beside book ECM
        with ExperimentStore.open(tmp_path / "box") as box:
            store.set_meta("task", box.get_meta("task"))
    (tmp_path / "lonely").mkdir()  # a placement model copied without its grasp folders
    shutil.copytree(HIERARCHY / "drop_into_box", tmp_path / "lonely" / "drop_into_box",
                    ignore=shutil.ignore_patterns("*.png", "*.html"))
    for name, content in FILES.items():
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        (p.write_bytes if isinstance(content, bytes) else p.write_text)(content)
    return tmp_path


def test_the_table_is_large_enough():
    assert len(CASES) >= 40
    assert len({name for name, *_ in CASES}) == len(CASES)


@pytest.mark.parametrize(("name", "argv", "culprit"), CASES, ids=[c[0] for c in CASES])
def test_bad_input_is_one_line_and_changes_nothing(name, argv, culprit, case_dir, capsys):
    before = _tree(case_dir)
    argv = [a.replace("{d}", str(case_dir)) for a in argv]
    try:
        rc = main(argv)
    except SystemExit as e:  # argparse
        rc = e.code
    err = capsys.readouterr().err.strip()
    assert rc == 2, (name, err)
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in err and "error:" in err
    assert culprit.replace("{d}", str(case_dir)) in err, err
    assert _tree(case_dir) == before  # nothing created, nothing changed
    assert not (case_dir / "s").exists()


RACE = textwrap.dedent("""
    import sys
    from robotplay.cli import main
    sys.exit(main(["play", "--robot", "fake", "--quiet", "--samples-per-state", "4",
                   "--rollouts", "30", "--no-record", "--fake-options", '{"delay": 0.02}',
                   "--out", sys.argv[1]]))
""")


def test_resume_accepts_the_stored_task_given_again_as_a_file(tmp_path):
    task = tmp_path / "mine.yaml"
    task.write_text((TASKS / "book_grasp.yaml").read_text())
    args = [*PLAY, "--no-record", "--task", str(task), "--out", str(tmp_path / "s")]
    assert main(args) == 0
    assert main([*args, "--resume", "--rollouts", "8"]) == 0
    from robotplay.store import ExperimentStore

    with ExperimentStore.open(tmp_path / "s") as store:
        assert store.n_rollouts() == 8
        assert store.get_meta("history")[0] | {"at": None} == {
            "change": "rollouts", "from": 6, "to": 8, "rollouts_done": 6, "at": None}


def test_two_processes_on_one_folder_exactly_one_runs(tmp_path):
    out = tmp_path / "run"
    procs = [subprocess.Popen([sys.executable, "-c", RACE, str(out)], stderr=subprocess.PIPE,
                              stdout=subprocess.DEVNULL, text=True) for _ in range(2)]
    results = sorted((p.wait(timeout=300), p.stderr.read()) for p in procs)
    (ok, _), (refused, err) = results
    assert ok == 0 and refused == 2, results
    assert len(err.strip().splitlines()) == 1, err
    assert "already holds a session" in err or "is in use by process" in err
    # the winner's session is whole: every roll-out, once
    from robotplay.store import ExperimentStore

    with ExperimentStore.open(out) as store:
        assert store.n_rollouts() == 30


def test_a_running_session_refuses_a_resume_beside_it(tmp_path):
    out = tmp_path / "run"
    p = subprocess.Popen([sys.executable, "-c", RACE.replace('"30"', '"400"'), str(out)],
                         stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
    try:
        import time

        for _ in range(600):
            if (out / "experiment.sqlite").is_file():
                break
            time.sleep(0.05)
        r = subprocess.run([sys.executable, "-m", "robotplay.cli", "play", "--resume",
                            "--rollouts", "500", "--robot", "fake", "--out", str(out)],
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 2, r.stderr
        assert "is in use by process" in r.stderr and str(p.pid) in r.stderr
        assert len(r.stderr.strip().splitlines()) == 1
    finally:
        p.kill()
        p.wait()
    from robotplay.store import ExperimentStore

    with ExperimentStore.open(out) as store:  # the config was not rewritten
        assert store.config()["rollouts"] == 400
