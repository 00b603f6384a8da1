"""benchmarks/mmr.py's protocol on one small problem: paired folds, the inner CV it
records, the gap it reports and the merge of disjoint runs."""

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "mmr.py"


@pytest.fixture(scope="module")
def mmr_bench():
    spec = importlib.util.spec_from_file_location("mmr_benchmark", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    (make_mmr, _), (make_svc, _) = module.MODELS["MMR"], module.MODELS["SVC"]
    module.MODELS = {"MMR": (make_mmr, {"C": [0.3, 3], "sigma": [0.3, 0.5, 1.0]}),
                     "SVC": (make_svc, {"C": [1, 100], "gamma": [0.01, 0.1]})}  # small grids
    return module


def _run(mmr_bench, out: Path, only: str, inner: int) -> dict:
    return mmr_bench.main(["--only", only, "--repeats", "1", "--splits", "3",
                           "--cv-repeats", "1", "--inner-splits", str(inner),
                           "--out", str(out)])


def test_one_problem_reports_paired_gap_and_its_inner_cv(mmr_bench, tmp_path):
    out = tmp_path / "m.json"
    doc = _run(mmr_bench, out, "iris", 4)
    assert json.loads(out.read_text()) == json.loads(json.dumps(doc))
    assert doc["config"]["inner_cv"].startswith("StratifiedKFold(4,")
    (row,) = doc["rows"]
    assert row["data"] == "iris" and row["n_splits"] == 3 and row["cv_repeats"] == 1
    mmr, svc = np.array(row["MMR"]["fold_accuracy"]), np.array(row["SVC"]["fold_accuracy"])
    assert mmr.size == svc.size == 3
    assert row["accuracy_gap"] == pytest.approx(float(np.mean(mmr - svc)))
    assert mmr.mean() > 0.8 and svc.mean() > 0.8  # iris: both models learn it
    grid = mmr_bench.MODELS["MMR"][1]
    assert all(p["sigma"] in grid["sigma"] and p["C"] in grid["C"]
               for p in row["MMR"]["best_params"])
    assert doc["summary"]["n_problems"] == 1


def test_merge_joins_disjoint_runs_and_refuses_a_different_inner_cv(mmr_bench, tmp_path):
    a, b, c = (tmp_path / f"{n}.json" for n in "abc")
    _run(mmr_bench, a, "wine", 3)
    _run(mmr_bench, b, "iris", 3)
    _run(mmr_bench, c, "iris", 4)
    merged = mmr_bench.main(["--merge", str(a), str(b), "--out", str(tmp_path / "m.json")])
    assert [r["data"] for r in merged["rows"]] == ["iris", "wine"]  # the benchmark's order
    assert merged["summary"]["n_problems"] == 2
    with pytest.raises(ValueError, match="different configurations"):
        mmr_bench.main(["--merge", str(a), str(c), "--out", str(tmp_path / "n.json")])


def test_seeds_give_fresh_synthetic_problems(mmr_bench):
    assert list(mmr_bench.datasets(["syn_200_3_7"])) == []  # not among the benchmark's
    ((name, X, y, seed),) = mmr_bench.datasets(["syn_200_3_7"], seeds=[7])
    assert (name, seed, X.shape, np.unique(y).size) == ("syn_200_3_7", 7, (200, 20), 3)
    (_, X0, *_), = mmr_bench.datasets(["syn_200_3_0"])
    assert not np.allclose(X, X0)
