"""Inputs of the MMR classifier (estimation.mmr): the checks of its hyper-parameters, the
validation of its training data, its views (column subsets) and their centring and
normalisation. No estimator state beyond what the functions are handed."""

from __future__ import annotations

import numbers
from collections.abc import Sequence

import numpy as np
from sklearn.utils.validation import validate_data

View = slice | Sequence[int] | np.ndarray

KERNELS = ("linear", "gaussian", "polynomial")
SOLVERS = ("auto", "smo", "mprgp", "lbfgsb", "newton", "cd")
NORMALIZATIONS = ("lift", "scale", "sphere", "none")


def check_hyper_parameters(est) -> None:
    """Raise ValueError on a bad constructor parameter of an MMRClassifier ``est``."""
    if not (np.isscalar(est.C) and est.C > 0):
        raise ValueError(f"C must be a positive number, got {est.C!r}")
    if not (np.isscalar(est.sigma) and est.sigma > 0):
        raise ValueError(f"sigma must be a positive number, got {est.sigma!r}")
    if int(est.degree) != est.degree or est.degree < 1:
        raise ValueError(f"degree must be a positive integer, got {est.degree!r}")
    if not (np.isscalar(est.coef0) and est.coef0 >= 0):
        raise ValueError(f"coef0 must be a non-negative number, got {est.coef0!r}")
    if not isinstance(est.normalize, str) or est.normalize not in NORMALIZATIONS:
        raise ValueError(f"normalize must be one of {NORMALIZATIONS}, got "
                         f"{est.normalize!r}")
    if not (isinstance(est.lift, numbers.Real) and np.isfinite(est.lift) and est.lift > 0):
        raise ValueError(f"lift must be a positive finite number, got {est.lift!r}")
    if est.solver not in SOLVERS:
        raise ValueError(f"unknown solver {est.solver!r}; expected one of {SOLVERS}")
    if not (np.isscalar(est.tol) and est.tol > 0):
        raise ValueError(f"tol must be positive, got {est.tol!r}")
    if est.max_iter is not None and (int(est.max_iter) != est.max_iter
                                     or est.max_iter < 1):
        raise ValueError(f"max_iter must be None or a positive integer, got "
                         f"{est.max_iter!r}")


def kernel_per_view(kernel: str | Sequence[str], n_views: int) -> list[str]:
    """One kernel name per view (``kernel``: one name for all, or one per view)."""
    names = [kernel] * n_views if isinstance(kernel, str) else list(kernel)
    if len(names) != n_views:
        raise ValueError(f"got {len(names)} kernels for {n_views} views")
    for k in names:
        if k not in KERNELS:
            raise ValueError(f"unknown kernel {k!r}; expected one of {KERNELS}")
    return names


def validate_training_data(est, X, y) -> tuple[np.ndarray, np.ndarray]:
    """validate_data(est, X, y, dtype=float64), with a fast path for what it would pass
    through unchanged (finite float64 2-D array, 1-D labels of the same length: only the
    fitted feature count is recorded); anything else goes through validate_data, which
    converts it or raises its usual errors."""
    if (type(X) is np.ndarray and X.dtype == np.float64 and X.ndim == 2
            and X.shape[0] >= 2 and X.shape[1] >= 1 and type(y) is np.ndarray
            and y.ndim == 1 and y.shape[0] == X.shape[0] and y.dtype.kind in "biuf"
            and np.isfinite(X).all() and (y.dtype.kind != "f" or np.isfinite(y).all())):
        est.n_features_in_ = X.shape[1]
        if hasattr(est, "feature_names_in_"):
            del est.feature_names_in_
        return X, y
    return validate_data(est, X, y, dtype=np.float64)


def view_indices(views: Sequence[View] | None, n_features: int) -> list[np.ndarray]:
    """Column index arrays of each view (default: one view with every column)."""
    if views is None:
        return [np.arange(n_features)]
    if isinstance(views, slice | np.ndarray) or len(views) == 0:
        raise ValueError("views must be a non-empty list of slices or index arrays")
    out = []
    for k, v in enumerate(views):
        if isinstance(v, slice):
            idx = np.arange(n_features)[v]
        else:
            idx = np.asarray(v)
            if idx.ndim != 1 or not np.issubdtype(idx.dtype, np.integer):
                raise ValueError(f"view {k} must be a slice or a 1-D array of column indices")
            if idx.size and (idx.min() < -n_features or idx.max() >= n_features):
                raise ValueError(f"view {k} indexes a column outside 0..{n_features - 1}")
            idx = np.arange(n_features)[idx]
        if idx.size == 0:
            raise ValueError(f"view {k} selects no column of the {n_features} features")
        out.append(idx)
    return out


def view_columns(X: np.ndarray, idx: np.ndarray) -> np.ndarray:
    """The columns ``idx`` of X (X itself, not a copy, when they are every column in
    order)."""
    if idx.size == X.shape[1] and np.array_equal(idx, np.arange(idx.size)):
        return X
    return X[:, idx]


def view_statistics(X: np.ndarray, indices: list[np.ndarray],
                    normalize: str) -> tuple[list[np.ndarray], np.ndarray]:
    """The training mean of every view and the divisor of the centred view: with "scale"
    and "lift" the root-mean-square norm of its centred rows (1 if that is ~0), else 1."""
    means, scales = [], []
    for idx in indices:
        V = view_columns(X, idx)
        mean = V.mean(axis=0)
        s = 1.0
        if normalize in ("scale", "lift"):
            Z = V - mean
            s = float(np.sqrt(np.einsum("ij,ij->", Z, Z) / Z.shape[0]))
            s = s if s > 1e-12 else 1.0
        means.append(mean)
        scales.append(s)
    return means, np.asarray(scales)


def normalised_view(X: np.ndarray, idx: np.ndarray, mean: np.ndarray, scale: float,
                    normalize: str, lift: float) -> np.ndarray:
    """View ``idx`` of X centred with its training ``mean`` and normalised (see
    MMRClassifier's ``normalize``)."""
    Z = view_columns(X, idx) - mean
    if normalize == "sphere":
        return normalise_rows(Z)
    if normalize == "scale":
        return Z / scale
    if normalize == "lift":
        return lift_rows(Z / scale, lift)
    return Z


def normalise_rows(Z: np.ndarray) -> np.ndarray:
    """Scale every row to unit L2 norm; all-zero rows stay zero."""
    norm = np.linalg.norm(Z, axis=1, keepdims=True)
    return Z / np.where(norm > 1e-12, norm, 1.0)


def lift_rows(Z: np.ndarray, height: float) -> np.ndarray:
    """Rows [z, height] scaled to unit L2 norm: the inverse-stereographic-like lift of the
    (scaled) rows onto the unit sphere of one more dimension. Unlike plain projection it
    keeps each row's norm (as the angle to the pole): rows far shorter than ``height`` land
    near the pole, rows far longer near the equator, in their own direction."""
    out = np.empty((Z.shape[0], Z.shape[1] + 1))
    out[:, :-1] = Z
    out[:, -1] = height
    out /= np.sqrt(np.einsum("ij,ij->i", out, out))[:, None]
    return out
