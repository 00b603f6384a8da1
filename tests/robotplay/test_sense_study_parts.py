"""Sense-study pieces on synthetic data: CV predictions, confusion, the npz database."""

import json

import numpy as np
import pytest

from estimation.records import HapticSample, PrepRecord
from robotplay.parallel import run_tasks
from robotplay.sense_study import (
    CLASSES,
    PARAM_GRID,
    confusion,
    cv_predictions,
    fit_classifier,
    load_database,
    make_classifier,
    run_sense_study,
    save_database,
)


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


def test_fit_classifier_picks_from_the_grid_on_training_data_only():
    feats, clf = make_classifier()
    rows = _samples(8)
    X = feats.transform([x.log for x in rows])
    y = np.array([x.label for x in rows], dtype=object)
    books = np.array([x.book for x in rows])
    model = fit_classifier(clf, X, y, books, seed=0)
    assert model.sigma in PARAM_GRID["sigma"] and model.C in PARAM_GRID["C"]
    assert np.mean(model.predict(X) == y) == 1.0
    # too few books per class for an inner split: the estimator's own parameters
    one = fit_classifier(clf, X[:4], y[:4], books[:4], seed=0)
    assert (one.sigma, one.C) == (clf.sigma, clf.C)


def test_database_round_trip_and_reanalysis(tmp_path):
    rows = _samples(6)
    preps = [PrepRecord(i, 1, "rotate_90", "binding", 0.0, 91.0, True) for i in range(6)]
    path = tmp_path / "db.npz"
    save_database(path, rows, preps)
    samples, back = load_database(path)
    assert [(x.book, x.step, x.label) for x in samples] == [(x.book, x.step, x.label)
                                                           for x in rows]
    assert np.allclose(samples[5].log["left"]["F"], rows[5].log["left"]["F"])
    assert back == preps
    study = run_sense_study(None, 0, 1, tmp_path / "again", grasp_per_state=0, database=path)
    assert study["params"]["samples_per_state"] == 6 and study["params"]["database"]
    assert study["sensing"]["slide"]["cv_accuracy"] > 0.9
    assert study["rotation_error_deg"]["n"] == 6
    assert study["rotation_error_deg"]["max_abs"] == pytest.approx(1.0)
    assert not (tmp_path / "again" / "haptic_database.npz").exists()  # nothing re-written


def test_database_errors_name_the_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="nope.npz"):
        load_database(tmp_path / "nope.npz")
    bad = tmp_path / "bad.npz"
    np.savez(bad, x=np.zeros(2))
    with pytest.raises(ValueError, match="bad.npz: not a robotplay haptic database"):
        load_database(bad)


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


def test_cli_names_missing_inputs(tmp_path, capsys):
    from robotplay.cli import main

    assert main(["sense-study", "--out", str(tmp_path)]) == 2
    assert "--samples-per-state" in capsys.readouterr().err
    assert main(["sense-study", "--database", str(tmp_path / "gone.npz"),
                 "--out", str(tmp_path)]) == 2
    assert "haptic database not found" in capsys.readouterr().err
