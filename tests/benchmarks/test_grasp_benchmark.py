"""benchmarks/grasp.py's bookkeeping, with the physical trial replaced by a stand-in."""

import importlib.util
import json
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "grasp.py"


@pytest.fixture
def grasp(monkeypatch):
    spec = importlib.util.spec_from_file_location("grasp_benchmark", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)

    def trial(task, state, draw):  # held only at the binding, heavier books pull harder
        ok = state == "binding"
        return {"state": state, "success": ok, "reason": "object held" if ok else "no load",
                "median_force_N": 9.81 * draw.params.mass if ok else 0.0, "lift_m": 0.06,
                "book_z_rise_m": 0.1 if ok else 0.0, "sim_seconds": 30.0, "wall_seconds": 1.0}

    monkeypatch.setattr(module, "run_trial", trial)
    return module


def test_trials_in_book_then_state_order_with_the_same_book_in_every_state(grasp, tmp_path):
    out = tmp_path / "g.json"
    res = grasp.main(["--n", "3", "--seed", "4", "--states", "binding,open", "--out", str(out)])
    assert res["success_rate"] == {"binding": 1.0, "open": 0.0}
    assert [(t["book"], t["state"]) for t in res["trials"]] == [
        (i, s) for i in range(3) for s in ("binding", "open")]
    by_book = {}
    for t in res["trials"]:
        by_book.setdefault(t["book"], set()).add((t["thickness"], t["mass"], tuple(t["noise"])))
    assert all(len(v) == 1 for v in by_book.values())  # one book per index, in both states
    assert json.loads(out.read_text())["trials"] == res["trials"]
    again = grasp.main(["--n", "3", "--seed", "4", "--states", "binding,open",
                        "--out", str(tmp_path / "h.json")])
    assert again["trials"] == res["trials"]  # same seed, same books


def test_bad_state_and_worker_count_are_refused(grasp, tmp_path):
    with pytest.raises(Exception, match="sideways"):
        grasp.main(["--n", "1", "--states", "sideways", "--out", str(tmp_path / "g.json")])
    with pytest.raises(SystemExit):
        grasp.main(["--n", "1", "--workers", "0", "--out", str(tmp_path / "g.json")])
