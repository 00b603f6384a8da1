"""Sense-study pieces on synthetic data: CV predictions, confusion, the npz database."""

import json

import numpy as np

from estimation.records import HapticSample
from robotplay.parallel import run_tasks
from robotplay.sense_study import CLASSES, confusion, cv_predictions, make_classifier, save_database


def _log(state: int, rng) -> dict:
    t = np.linspace(0, 1, 30)
    bump = np.sin(np.pi * t * (state + 1))[:, None] * np.ones(3)
    return {arm: {"t": t, "F": bump + 0.05 * rng.normal(size=(30, 3)),
                  "T": 0.1 * bump, "P": 0.01 * bump} for arm in ("left", "right")}


def _samples(n=6, seed=0):
    rng = np.random.default_rng(seed)
    return [HapticSample(i, k, "slide", CLASSES[k], "supervisor", _log(k, rng), True, "",
                         0.0, 0.5, 1.0, 1.0) for i in range(n) for k in range(4)]


def test_cv_separates_distinct_profiles():
    feats, clf = make_classifier()
    rows = _samples()
    X = feats.transform([x.log for x in rows])
    y = np.array([x.label for x in rows], dtype=object)
    pred = cv_predictions(clf, X, y, n_splits=3, seed=0)
    assert np.mean(pred == y) > 0.9
    m = np.array(confusion(y, pred))
    assert m.sum() == len(y) and np.trace(m) == int(np.sum(pred == y))


def test_database_npz_has_no_pickle(tmp_path):
    rows = _samples(2)
    path = tmp_path / "db.npz"
    save_database(path, rows)
    data = np.load(path, allow_pickle=False)
    index = json.loads(bytes(data["index_json"]).decode())
    assert len(index) == len(rows) and index[0]["label"] == "binding"
    assert np.allclose(data["s0_right_F"], rows[0].log["right"]["F"])


def _square(x):
    return x * x


def test_process_pool_matches_serial():
    args = [(i,) for i in range(5)]
    assert run_tasks(_square, args, 1) == run_tasks(_square, args, 2) == [0, 1, 4, 9, 16]
