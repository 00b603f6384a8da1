"""Discrimination score of a sensing action from its classifier's cross-validated accuracy.

D_i = exp(alpha * max(0, s_i - 1/n_i)), with s_i the stratified k-fold accuracy and n_i the
number of classes (chance level subtracted, as in the authors' code; the paper prints
exp(alpha * s_i)). alpha = 25 in the paper's simulation study, 15 on the robot.
Importing this module does not load scikit-learn; cross-validation does.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np


def discrimination_score(accuracy: float, n_classes: int, alpha: float = 25.0) -> float:
    """D = exp(alpha * max(0, accuracy - 1/n_classes))."""
    if not 0.0 <= accuracy <= 1.0:
        raise ValueError(f"accuracy must be in [0, 1], got {accuracy}")
    if n_classes < 2:
        raise ValueError(f"need at least 2 classes, got {n_classes}")
    return math.exp(alpha * max(0.0, accuracy - 1.0 / n_classes))


def cross_validated_accuracy(estimator, X, y, n_splits: int = 5, seed: int = 0) -> float:
    """Mean accuracy over stratified, shuffled k folds (a fresh clone per fold)."""
    from sklearn.base import clone  # scikit-learn is only needed here
    from sklearn.model_selection import StratifiedKFold

    X, y = np.asarray(X), np.asarray(y)
    _, counts = np.unique(y, return_counts=True)
    if counts.size < 2:
        raise ValueError("cross-validation needs samples of at least 2 classes")
    if n_splits < 2 or counts.min() < n_splits:
        raise ValueError(f"{n_splits}-fold cross-validation needs n_splits >= 2 and at least "
                         f"{n_splits} samples of every class (smallest class has "
                         f"{counts.min()})")
    folds = StratifiedKFold(n_splits=n_splits, shuffle=True, random_state=seed)
    correct = 0
    for train, test in folds.split(X, y):
        model = clone(estimator).fit(X[train], y[train])
        correct += int(np.sum(model.predict(X[test]) == y[test]))
    return correct / y.size


def confusion_matrix(y, pred, classes: Sequence[str]) -> list[list[int]]:
    """Counts ``m[i][j]`` of samples of ``classes[i]`` predicted as ``classes[j]``."""
    idx = {c: i for i, c in enumerate(classes)}
    m = np.zeros((len(classes), len(classes)), int)
    for a, b in zip(y, pred, strict=True):
        if a not in idx or b not in idx:
            raise ValueError(f"label {a if a not in idx else b!r} is not one of {list(classes)}")
        m[idx[a], idx[b]] += 1
    return m.tolist()


@dataclass(frozen=True)
class SensingScore:
    """Cross-validation result of one sensing action."""

    accuracy: float
    n_classes: int
    score: float


def score_sensing_actions(datasets: Mapping[str, tuple[np.ndarray, np.ndarray]], estimator,
                          *, alpha: float = 25.0, n_splits: int = 5,
                          seed: int = 0) -> dict[str, SensingScore]:
    """Accuracy s_i and discrimination score D_i for every sensing action's (X, y)."""
    out = {}
    for name, (X, y) in datasets.items():
        acc = cross_validated_accuracy(estimator, X, y, n_splits=n_splits, seed=seed)
        n = int(np.unique(y).size)
        out[name] = SensingScore(acc, n, discrimination_score(acc, n, alpha))
    return out
