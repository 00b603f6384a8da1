"""Discrimination score D = exp(alpha * max(0, s - 1/n)) and its cross-validation."""

import math

import numpy as np
import pytest
from sklearn.datasets import make_blobs
from sklearn.dummy import DummyClassifier

from estimation.discrimination import (
    cross_validated_accuracy,
    discrimination_score,
    score_sensing_actions,
)
from estimation.mmr import MMRClassifier


def test_formula_subtracts_chance_and_stretches():
    assert discrimination_score(0.93, 4, 25.0) == pytest.approx(math.exp(25 * 0.68))
    assert discrimination_score(0.40, 4, 15.0) == pytest.approx(math.exp(15 * 0.15))
    assert discrimination_score(0.25, 4) == 1.0  # chance level
    assert discrimination_score(0.10, 4) == 1.0  # below chance is clipped, not < 1
    assert discrimination_score(0.75, 2, 10.0) == pytest.approx(math.exp(2.5))
    # the paper's three sensing actions: slide dominates the first hop
    d = [discrimination_score(s, 4, 25.0) for s in (0.93, 0.27, 0.40)]
    assert d[0] / sum(d) > 1 - 1e-5 and d[2] > d[1] > 1.0


@pytest.mark.parametrize("args", [(1.2, 4), (-0.1, 4), (0.5, 1)])
def test_formula_rejects_bad_input(args):
    with pytest.raises(ValueError):
        discrimination_score(*args)


def test_stratified_cv_accuracy_of_a_known_classifier_is_exact():
    # Balanced 4 classes: every stratified training fold is balanced too, so
    # "most frequent" always answers the smallest label -> exactly 1/4 correct.
    X = np.zeros((40, 2))
    y = np.repeat(np.arange(4), 10)
    acc = cross_validated_accuracy(DummyClassifier(strategy="most_frequent"), X, y, 5)
    assert acc == 0.25


def test_cv_accuracy_of_mmr_and_scores_per_sensing_action():
    X, y = make_blobs(n_samples=80, centers=[[0, 6], [6, 0], [0, -6], [-6, 0]],
                      cluster_std=0.5, random_state=0)
    rng = np.random.default_rng(0)
    noise = rng.normal(size=(80, 2))  # carries no information about y
    scores = score_sensing_actions({"slide": (X, y), "poke": (noise, y)}, MMRClassifier(),
                                   alpha=25.0, n_splits=4, seed=1)
    assert scores["slide"].accuracy == 1.0
    assert scores["slide"].score == pytest.approx(math.exp(25 * 0.75))
    assert scores["poke"].accuracy < 0.5 and scores["poke"].n_classes == 4
    assert scores["poke"].score < scores["slide"].score / 100


def test_cv_needs_enough_samples_per_class():
    X, y = np.zeros((9, 2)), np.array([0] * 6 + [1] * 3)
    with pytest.raises(ValueError, match="at least 5 samples of every class"):
        cross_validated_accuracy(DummyClassifier(), X, y, n_splits=5)


def test_confusion_matrix_counts_true_rows_and_predicted_columns():
    from estimation.discrimination import confusion_matrix

    m = confusion_matrix(["a", "a", "b", "c"], ["a", "b", "b", "a"], ["a", "b", "c"])
    assert m == [[1, 1, 0], [0, 1, 0], [1, 0, 0]]
    with pytest.raises(ValueError, match="'d' is not one of"):
        confusion_matrix(["a", "d"], ["a", "a"], ["a", "b", "c"])
