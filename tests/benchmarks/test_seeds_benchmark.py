"""benchmarks/seeds.py on the fake robot: one record per seed with every field, a stopped
session continued, a finished one read back without running again."""

import importlib.util
import json
from pathlib import Path

from robotplay.cli import main as cli

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "seeds.py"
FIELDS = {"learned_mapping", "mapping_probabilities", "true_mapping_learned",
          "success_last_10", "success_last_20", "success_by_state", "learned_at_rollout",
          "dominant_sensing", "dominant_cv_accuracy", "sensing_read_right", "wall_seconds"}


def _seeds():
    spec = importlib.util.spec_from_file_location("seeds_benchmark", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_seeds_benchmark_records_every_seed_and_resumes(tmp_path):
    seeds = _seeds()
    work, out = tmp_path / "work", tmp_path / "seeds.json"
    # seed 0 stopped after 6 of its roll-outs: the benchmark continues it
    argv, _, overrides = seeds.CONFIGS["demo"]
    (tmp_path / "h.json").write_text(json.dumps(overrides))
    assert cli([*argv, "--rollouts", "6", "--seed", "0", "--robot", "fake", "--quiet",
                "--config", str(tmp_path / "h.json"), "--out", str(work / "seed_0")]) == 0
    (work / "seed_0" / "summary.json").unlink()  # as if killed before its summary
    args = ["--config", "demo", "--seeds", "0", "1", "--robot", "fake", "--parallel", "2",
            "--rollouts", "16", "--work", str(work), "--out", str(out)]
    res = seeds.main(args)
    assert [r["seed"] for r in res["seeds"]] == [0, 1]
    for r in res["seeds"]:
        assert FIELDS <= set(r), set(FIELDS) - set(r)
        assert r["rollouts"] == 16
        assert sum(v["rollouts"] for v in r["success_by_state"].values()) == 16
        assert r["true_mapping_learned"] == all(
            r["learned_mapping"][s] == p for s, p in seeds.BOOK.items())
    assert res["summary"]["seeds"] == 2 and res["summary"]["failed_to_run"] == 0
    assert json.loads(out.read_text()) == res
    run = json.loads((out.parent / "run.json").read_text())
    assert run["commit"] and run["command"].startswith("python benchmarks/seeds.py")
    from robotplay.store import ExperimentStore

    with ExperimentStore.open(work / "seed_0") as store:  # continued, not started afresh
        assert store.get_meta("history")[0]["rollouts_done"] == 6
        assert store.config()["h_init"] == 50.0
    stamp = (work / "seed_1" / "summary.json").stat().st_mtime_ns
    again = seeds.main(args)  # finished seeds are read back
    assert (work / "seed_1" / "summary.json").stat().st_mtime_ns == stamp
    assert again["seeds"] == res["seeds"]
