"""Model selection for the haptic classifiers: the features and MMR of a sensing action,
its hyper-parameters chosen by an inner cross-validation, and book-grouped out-of-fold
predictions (nested cross-validation).

Folds are grouped by object (book): every book is sensed in every state, so a classifier
whose training folds held the same book in other states could label a test sample by
recognising the *book* rather than its state — a leak that drives an uninformative sensing
action's accuracy below chance. Grouping keeps each book in one fold.
"""

from __future__ import annotations

import numpy as np

# Hyper-parameters of each sensing action's MMR, chosen per training set (fit_classifier).
PARAM_GRID = {"sigma": [0.3, 0.6, 1.0, 2.0], "C": [1.0, 10.0]}
N_RESAMPLE = 40  # samples per time series after resampling


def make_classifier(arms=("left", "right")):
    """``(features, estimator)`` of a sensing action: two views of its probing arms'
    series, (forces, torques) and (positions), Gaussian kernels multiplied. sigma and C are
    chosen by :func:`fit_classifier` from :data:`PARAM_GRID`; sigma 1, C 1 only start it.

    Each view's rows are projected onto the unit sphere (``normalize="sphere"``, not the
    MMR's general default ``"lift"``). benchmarks/haptic_normalisation.py scores the three
    options on the committed physical databases by this nested CV: the book (play_tasks, 10
    books) slide 0.975 / poke 0.35 / press 0.475 with ``"sphere"``, 0.975 / 0.425 / 0.55 with
    ``"lift"``, 0.925 / 0.45 / 0.525 with ``"scale"``; the same dominant action and accuracy
    with sphere and lift on all three databases, the weak actions within 1-3 of 40 samples.
    ``"sphere"`` is kept so that the committed sessions and the demo stay comparable."""
    from estimation.features import HapticFeatures, ViewSpec
    from estimation.mmr import MMRClassifier

    arms = tuple(arms)
    feats = HapticFeatures(n_samples=N_RESAMPLE, views=[ViewSpec(("F", "T"), arms),
                                                        ViewSpec(("P",), arms)])
    return feats, MMRClassifier(C=1.0, kernel="gaussian", sigma=1.0, normalize="sphere",
                                views=feats.view_slices)


def grouped_folds(groups, n_splits: int, seed: int):
    """Stratified, shuffled k folds that never split a group (book)."""
    from sklearn.model_selection import StratifiedGroupKFold

    if groups is None:
        raise ValueError("grouped folds need the group (book) of every sample")
    return StratifiedGroupKFold(n_splits, shuffle=True, random_state=seed)


def n_group_splits(y, groups, wanted: int) -> int:
    """Folds possible when every class must have a group in every fold."""
    y, groups = np.asarray(y, dtype=object), np.asarray(groups)
    per_class = [len(set(groups[y == c])) for c in np.unique(y)]
    return min(int(wanted), min(per_class)) if per_class else 0


def fit_classifier(clf, X, y, groups, seed: int = 0, grid=None, n_splits: int = 4):
    """``clf`` fitted on (X, y) with its hyper-parameters chosen by a book-grouped inner
    cross-validation on these data only (grid :data:`PARAM_GRID`; ties go to the first grid
    point). With fewer than 2 books per class the estimator keeps its own parameters."""
    from sklearn.base import clone
    from sklearn.model_selection import GridSearchCV

    y = np.asarray(y, dtype=object)
    groups = np.asarray(groups)
    k = n_group_splits(y, groups, n_splits)
    if k < 2:
        return clone(clf).fit(X, y)
    search = GridSearchCV(clone(clf), grid or PARAM_GRID, cv=grouped_folds(groups, k, seed))
    search.fit(X, y, groups=groups)
    return search.best_estimator_


def cv_predictions(clf, X, y, groups, n_splits: int = 5, seed: int = 0) -> np.ndarray:
    """Book-grouped stratified k-fold out-of-fold predictions; each fold's model is
    :func:`fit_classifier` on the other folds (the test fold is never seen)."""
    y = np.asarray(y, dtype=object)
    g = np.asarray(groups)
    pred = np.empty(len(y), dtype=object)
    for train, test in grouped_folds(g, n_splits, seed).split(X, y, g):
        pred[test] = fit_classifier(clf, X[train], y[train], g[train], seed).predict(X[test])
    return pred
