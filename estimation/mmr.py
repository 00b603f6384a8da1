"""Maximum Margin Regression (Szedmak et al.) as a scikit-learn classifier.

MMR learns a linear map W from the input feature space to the output space with the
margin constraints <phi(y_i), W psi(x_i)> >= 1 - xi_i. Its dual is

    max_a  sum_i a_i - 1/2 sum_ij a_i a_j K_X(x_i, x_j) K_Y(y_i, y_j),   0 <= a_i <= C,

and a new x is labelled argmax_c sum_i a_i K_Y(y_i, c) K_X(x_i, x).

Outputs are one-hot vectors, centred by the training class frequencies and L2-normalised
(linear output kernel). Inputs are split into *views* (column subsets); each view is centred
with its training mean and then normalised (``normalize``): by default divided by the
root-mean-square norm of its centred training rows (one number per view) and *lifted* onto
the unit sphere of one more dimension (the row [z, lift] / |[z, lift]|), so that ``sigma``
is relative to the data's spread and each row's direction dominates while its norm still
counts. A kernel is evaluated per view and the view kernels are multiplied.

The dual has box constraints only (no bias term). It is solved to a largest KKT violation
(projected gradient) <= ``tol`` by libsvm's SMO (the problem is handed to
:class:`sklearn.svm.SVC` with a precomputed kernel and two uncoupled dummy samples that
absorb libsvm's equality constraint; two-class problems are labelled by their output signs,
see :func:`solve_dual_smo`), by projected conjugate gradients (MPRGP), scipy's L-BFGS-B, an
exact projected Newton method or coordinate ascent; ``solver="auto"`` picks SMO or MPRGP
from the dual matrix and the sample count. With ``normalize="lift"`` and tol >= 1e-4 the
Gaussian Gram matrix is computed (and MPRGP run) in single precision.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.exceptions import ConvergenceWarning
from sklearn.utils.multiclass import check_classification_targets
from sklearn.utils.validation import check_is_fitted, validate_data

from estimation.mmr_dual import (
    DEFAULT_MAX_ITER,
    off_diagonal_mass,
    solve_dual_cd,
    solve_dual_lbfgsb,
    solve_dual_mprgp,
    solve_dual_newton,
    solve_dual_smo,
)
from estimation.mmr_inputs import (
    KERNELS,
    NORMALIZATIONS,
    SOLVERS,
    View,
    check_hyper_parameters,
    kernel_per_view,
    normalised_view,
    validate_training_data,
    view_indices,
    view_statistics,
)
from estimation.mmr_kernels import dot_kernel, output_codes, output_kernel

__all__ = ["AUTO_MPRGP_BELOW", "KERNELS", "NORMALIZATIONS", "SOLVERS", "MMRClassifier",
           "auto_mprgp_threshold"]

# solver="auto": MPRGP when the dual matrix is close to diagonal (RMS off-diagonal row norm
# below a threshold; it then converges in a few dozen matrix-vector products), SMO otherwise.
# The threshold grows with the sample count n, from 0.8 (n <= 160: MPRGP's per-iteration
# Python cost is not paid back) to AUTO_MPRGP_BELOW (n >= 560): 0.4 + n / 400 in between,
# the measured break-even of the two solvers' fit times on the benchmark's problems.
AUTO_MPRGP_BELOW = 1.8


def auto_mprgp_threshold(n: int) -> float:
    """Off-diagonal mass below which solver="auto" picks MPRGP for n samples."""
    return min(AUTO_MPRGP_BELOW, max(0.8, 0.4 + n / 400.0))


_BLOCK = 128  # rows per block of the training Gram matrix
_SMALL = 512  # solver="auto" looks at the whole dual matrix up to this many samples
# normalize="lift": the Gaussian Gram is computed in single precision when tol >= this (and
# MPRGP then works on it in single precision)
SINGLE_PRECISION_TOL = 1e-4


class MMRClassifier(ClassifierMixin, BaseEstimator):
    """Multi-class Maximum Margin Regression with multi-view kernel products.

    Parameters
    ----------
    C : box constraint on the dual variables (larger = harder margin).
    kernel : "linear", "gaussian" or "polynomial", or one name per view.
    sigma : Gaussian width, K = exp(-|x - z|^2 / (2 sigma^2)) on the normalised rows (with
        ``normalize="scale"`` the mean squared distance between two training rows is 2, so
        sigma = 1 / sqrt(2) matches SVC's ``gamma="scale"``; with "lift" and "sphere" the
        rows are unit vectors, |x - z|^2 = 2 - 2 cos(x, z)).
    degree, coef0 : polynomial kernel ((<x, z> + coef0) / (1 + coef0)) ** degree (with
        ``normalize="sphere"``: (<x, z> + coef0) ** degree normalised to K(x, x) = 1).
    views : None (one view, every column) or a list of slices / integer index arrays, one
        per view; the view kernels are multiplied.
    normalize : what is done to each view after centring it with its training mean:
        "lift" (default): "scale", then append the constant ``lift`` to every row and
        project it to unit L2 norm (the direction of a row dominates, its norm is kept as
        the angle to the appended axis; chosen from benchmarks/mmr.py, where it beat
        "scale" on 10-class and "sphere" on low-dimensional data);
        "scale": divide it by the root-mean-square norm of its centred training
        rows (one number per view; rows keep their relative norms, sigma becomes relative
        to the spread of the data, views of different units weigh alike);
        "sphere": project every row to unit L2 norm (discards each row's norm; linear and
        polynomial kernels are then normalised to K(x, x) = 1; the behaviour before
        ``normalize`` existed);
        "none": use the centred values as they are (sigma in the data's units).
    solver : "auto" (default: MPRGP when the dual matrix is nearly diagonal, as with narrow
        kernels, SMO otherwise), "smo" (libsvm's SMO through sklearn.svm.SVC), "mprgp"
        (projected conjugate gradients), "lbfgsb" (scipy L-BFGS-B), "newton" (exact
        projected Newton; small problems, tight tolerances) or "cd" (cyclic coordinate
        ascent).
    tol : stop when the largest KKT violation (projected gradient of the dual) <= tol
        (1e-3 like SVC's default; libsvm's own criterion is the same quantity).
    max_iter : iteration limit (SMO steps, L-BFGS-B or Newton iterations, or coordinate
        sweeps); None: no limit for SMO, 10 000 for the others.
    lift : height of the appended coordinate with ``normalize="lift"``, relative to the
        RMS norm of the centred rows (positive; 0.5 from the benchmark; ignored otherwise).

    Attributes
    ----------
    classes_, n_features_in_, alpha_ (dual variables, one per training sample),
    support_ (indices with alpha > 0), view_indices_, kernels_, view_means_, view_scales_
    (the divisor of each centred view; 1 for "sphere" and "none"), output_codes_, solver_
    (the solver used), n_iter_, kkt_violation_.

    :meth:`from_dual` rebuilds a fitted classifier from its training data and ``alpha_``
    without solving the dual again.
    """

    def __init__(self, C: float = 1.0, kernel: str | Sequence[str] = "gaussian",
                 sigma: float = 0.5, degree: int = 2, coef0: float = 1.0,
                 views: Sequence[View] | None = None, normalize: str = "lift",
                 solver: str = "auto", tol: float = 1e-3,
                 max_iter: int | None = None, lift: float = 0.5) -> None:
        self.C = C
        self.kernel = kernel
        self.sigma = sigma
        self.degree = degree
        self.coef0 = coef0
        self.views = views
        self.normalize = normalize
        self.solver = solver
        self.tol = tol
        self.max_iter = max_iter
        self.lift = lift

    # -- helpers -------------------------------------------------------------------------
    def _set_statistics(self, X: np.ndarray, y) -> np.ndarray:
        """Everything fit() derives from (X, y) before solving: classes, views, centring and
        scaling, output codes. Returns the class index of every sample."""
        if not (y.ndim == 1 and y.dtype.kind in "biu"):  # integer labels need no check
            check_classification_targets(y)
        self.classes_, y_idx = np.unique(y, return_inverse=True)
        if self.classes_.size < 2:
            raise ValueError(f"MMRClassifier needs at least 2 classes; got 1 class "
                             f"({self.classes_[0]!r})")
        self.view_indices_ = view_indices(self.views, X.shape[1])
        self.kernels_ = kernel_per_view(self.kernel, len(self.view_indices_))
        self.view_means_, self.view_scales_ = view_statistics(X, self.view_indices_,
                                                              self.normalize)
        freq = np.bincount(y_idx, minlength=self.classes_.size) / y_idx.size
        self.output_codes_ = output_codes(self.classes_.size, freq)
        return y_idx

    def _prepare(self, X: np.ndarray) -> tuple[np.ndarray | None, list[np.ndarray]]:
        """Centred, normalised views: (the Gaussian views side by side, or None; the other
        views, in order). A product of Gaussian kernels with one sigma is the Gaussian kernel
        of the concatenated views."""
        gauss, other = [], []
        for name, idx, mean, s in zip(self.kernels_, self.view_indices_, self.view_means_,
                                      self.view_scales_, strict=True):
            Z = normalised_view(X, idx, mean, float(s), self.normalize, float(self.lift))
            (gauss if name == "gaussian" else other).append(Z)
        G = None
        if gauss:
            G = gauss[0] if len(gauss) == 1 else np.hstack(gauss)
        return G, other

    def _kernel(self, A: tuple, B: tuple) -> np.ndarray:
        """Input kernel between prepared row sets A and B (see :meth:`_prepare`)."""
        (ga, oa), (gb, ob) = A, B
        K = None
        if ga is not None:
            g = 1.0 / (2.0 * float(self.sigma) ** 2)
            K = ga @ gb.T
            K *= 2.0 * g
            K -= g * np.einsum("ij,ij->i", ga, ga)[:, None]
            K -= g * np.einsum("ij,ij->i", gb, gb)[None, :]
            np.minimum(K, 0.0, out=K)
            np.exp(K, out=K)
        names = [k for k in self.kernels_ if k != "gaussian"]
        for name, a, b in zip(names, oa, ob, strict=True):
            F = dot_kernel(name, a, b, int(self.degree), float(self.coef0),
                            self.normalize == "sphere")
            K = F if K is None else np.multiply(K, F, out=K)
        return K

    def _gram(self, views: tuple, y_idx: np.ndarray, rows: np.ndarray | None = None,
              pad: bool = False, mirror: bool = True,
              signs: np.ndarray | None = None, single: bool = False) -> np.ndarray:
        """Dual matrix Q = K_X * K_Y of the training rows (or its ``rows`` only), for
        samples **sorted by class** (``y_idx`` non-decreasing: every row block then lies in
        one class and its output-kernel factor is one row of K_Y). Up to ``_SMALL`` samples
        in one piece; beyond, built from row blocks of the upper triangle, mirrored unless
        ``mirror`` is False (then the lower triangle is left unset: for
        :func:`solve_dual_mprgp`). ``pad``: (n + 2, n + 2) with Q in the top-left block
        and zeros in the last two rows and columns (the layout of :func:`solve_dual_smo`).
        ``signs``: one +-1 per class; Q_ij is then multiplied by signs[y_i] signs[y_j] (the
        labels libsvm sees). ``single``: return the unpadded matrix in single precision
        when it is computed so (lifted Gaussian views, tol >= SINGLE_PRECISION_TOL)."""
        G, other = views
        n = y_idx.shape[0]
        KY = output_kernel(self.output_codes_)
        if signs is not None:
            KY = KY * np.outer(signs, signs)
        lifted = G is not None and self.normalize == "lift"
        if lifted:
            # Every lifted view is a unit row, so |x|^2 = |z|^2 = (Gaussian views) and
            # -g |x - z|^2 = 2 g (x.z - views): one product, in single precision unless
            # tol is tight (libsvm caches Q in single precision anyway; the exponent is
            # then off by ~1e-7 * 2 g).
            g = 1.0 / (2.0 * float(self.sigma) ** 2)
            dtype = np.float32 if float(self.tol) >= SINGLE_PRECISION_TOL else np.float64
            # [2 g x, -2 g views] . [z, 1]; x.z <= |x| |z|, so no clipping at 0 is needed
            left = np.empty((n, G.shape[1] + 1), dtype=dtype)
            np.multiply(G, 2.0 * g, out=left[:, :-1])
            left[:, -1] = -2.0 * g * sum(k == "gaussian" for k in self.kernels_)
            right = np.ones((n, G.shape[1] + 1), dtype=dtype)
            right[:, :-1] = G
        elif G is not None:
            # The Gaussian factor comes straight out of one product of augmented rows:
            # [s x, -g |x|^2, 1] . [s z, 1, -g |z|^2] = -g |x - z|^2 with s^2 = 2 g.
            g = 1.0 / (2.0 * float(self.sigma) ** 2)
            hsq = g * np.einsum("ij,ij->i", G, G)
            Gs = np.sqrt(2.0 * g) * G
            one = np.ones((n, 1))
            left = np.hstack([Gs, -hsq[:, None], one])
            right = np.hstack([Gs, one, -hsq[:, None]])
        names = [k for k in self.kernels_ if k != "gaussian"]

        def block(r, c, dest: np.ndarray | None = None) -> np.ndarray:
            """Input kernel of rows r and c (written to ``dest`` if given)."""
            K = None
            if G is not None:
                K = left[r] @ right[c].T
                if not lifted:
                    np.minimum(K, 0.0, out=K)
                K = np.exp(K, out=K if dest is None else dest)
            for name, v in zip(names, other, strict=True):
                F = dot_kernel(name, v[r], v[c], int(self.degree), float(self.coef0),
                                self.normalize == "sphere")
                if K is None and dest is not None:
                    K = dest
                    K[...] = F
                else:
                    K = F if K is None else np.multiply(K, F, out=K)
            return K

        if rows is not None:
            return block(rows, slice(None)) * KY[y_idx[rows]][:, y_idx]
        class_starts = np.flatnonzero(np.diff(y_idx)) + 1
        out = left.dtype if single and lifted and not pad else np.float64
        if n <= _SMALL:  # one product for the whole matrix; K_Y one number per class pair
            P = np.empty((n + 2, n + 2)) if pad else None
            K = block(slice(None), slice(None), None if P is None else P[:n, :n])
            bounds = np.concatenate([[0], class_starts, [n]])
            for a0, a1 in zip(bounds[:-1], bounds[1:], strict=True):
                for b0, b1 in zip(bounds[:-1], bounds[1:], strict=True):
                    if KY[y_idx[a0], y_idx[b0]] != 1.0:
                        K[a0:a1, b0:b1] *= KY[y_idx[a0], y_idx[b0]]
            if P is None:
                return K.astype(out, copy=False)
            P[n:, :] = 0.0
            P[:, n:] = 0.0
            return P
        P = np.empty((n + 2, n + 2) if pad else (n, n), dtype=out)
        starts = np.union1d(np.arange(0, n, _BLOCK), class_starts)
        for i0, i1 in zip(starts, np.append(starts[1:], n), strict=True):
            up = P[i0:i1, i0:n]
            np.multiply(block(slice(i0, i1), slice(i0, n)), KY[y_idx[i0]][y_idx[i0:]], out=up)
            if mirror:
                P[i1:n, i0:i1] = up[:, i1 - i0:].T
        if pad:
            P[n:, :] = 0.0
            P[:, n:] = 0.0
        return P

    def _set_dual(self, views: tuple, y_idx: np.ndarray, alpha: np.ndarray) -> None:
        """Learned attributes that follow from the dual variables (used by fit and
        from_dual, so that both predict alike)."""
        phi = self.output_codes_[y_idx]
        self.alpha_ = alpha
        self.support_ = np.flatnonzero(alpha > 0.0)
        G, other = views
        self._support_views = (None if G is None else G[self.support_],
                               [v[self.support_] for v in other])
        # Score weights: s_c(x) = sum_i a_i <phi(y_i), phi(c)> K_X(x_i, x).
        self._score_weights = (alpha[self.support_, None] * phi[self.support_]) \
            @ self.output_codes_.T

    # -- scikit-learn API ----------------------------------------------------------------
    def fit(self, X, y) -> MMRClassifier:
        """Fit the dual variables on training data X (n_samples, n_features), labels y."""
        check_hyper_parameters(self)
        X, y = validate_training_data(self, X, y)
        y_idx = self._set_statistics(X, y)
        views = self._prepare(X)
        n = X.shape[0]
        # Solve with the samples sorted by class (see _gram); alpha goes back to input order.
        order = np.argsort(y_idx, kind="stable")
        ys = y_idx[order]
        G, other = views
        sorted_views = (None if G is None else G[order], [v[order] for v in other])
        C, tol = float(self.C), float(self.tol)
        max_iter = DEFAULT_MAX_ITER if self.max_iter is None else int(self.max_iter)
        solver, P = self.solver, None
        # libsvm's labels (see solve_dual_smo): for two classes their output signs, so that
        # the matrix it sees is the input kernel itself.
        signs = np.array([1.0, -1.0]) if self.classes_.size == 2 else None
        labels = None if signs is None else signs[ys]
        if solver == "auto":  # judged on up to 64 evenly spaced rows of Q
            # distinct: the step (n - 1) / 63 is >= 1
            rows = np.arange(n) if n <= 64 else np.linspace(0, n - 1, 64).astype(np.intp)
            if n <= _SMALL:  # the whole matrix costs next to nothing: build it once
                P = self._gram(sorted_views, ys, pad=True, signs=signs)
                mass = off_diagonal_mass(P[rows, :n], rows)  # the signs do not change it
            else:
                mass = off_diagonal_mass(self._gram(sorted_views, ys, rows=rows), rows)
            solver = "mprgp" if mass < auto_mprgp_threshold(n) else "smo"
        if solver == "smo":
            P = self._gram(sorted_views, ys, pad=True, signs=signs) if P is None else P
            a, n_iter, violation = solve_dual_smo(P, C, tol, self.max_iter, labels)
        elif solver == "mprgp":
            if P is None:
                Q = self._gram(sorted_views, ys, mirror=False, single=True)
            elif labels is None:
                Q = np.ascontiguousarray(P[:n, :n])
            else:
                Q = P[:n, :n] * np.outer(labels, labels)
            a, n_iter, violation = solve_dual_mprgp(Q, C, tol, max_iter)
        else:
            solve = {"newton": solve_dual_newton, "lbfgsb": solve_dual_lbfgsb,
                     "cd": solve_dual_cd}[solver]
            a, n_iter, violation = solve(self._gram(sorted_views, ys), C, tol, max_iter)
        alpha = np.empty(n)
        alpha[order] = a
        if violation > tol:
            warnings.warn(f"MMR dual did not reach tol={tol:g} (KKT violation "
                          f"{violation:.3g}) in {n_iter} iterations of solver {solver!r}",
                          ConvergenceWarning, stacklevel=2)
        self.solver_ = solver
        self.n_iter_ = n_iter
        self.kkt_violation_ = violation
        self._set_dual(views, y_idx, alpha)
        return self

    @classmethod
    def from_dual(cls, X, y, alpha, **params) -> MMRClassifier:
        """A fitted classifier rebuilt from its training data and dual variables, without
        solving the dual again.

        ``X``, ``y`` are the training data the model was fitted on, ``alpha`` its ``alpha_``
        and ``params`` its constructor parameters (``get_params()``). Everything else that
        :meth:`fit` learns (classes, view means and scales, output codes, support) is
        recomputed from (X, y) exactly as fit computes it, so the result predicts like the
        original. ``n_iter_`` is 0, ``kkt_violation_`` NaN and ``solver_`` None (nothing
        was solved). Raises ValueError on bad parameters or an ``alpha`` that does not
        match X or lies outside [0, C].
        """
        clf = cls(**params)
        check_hyper_parameters(clf)
        X, y = validate_data(clf, X, y, dtype=np.float64)
        alpha = np.asarray(alpha, dtype=np.float64)
        if alpha.shape != (X.shape[0],):
            raise ValueError(f"alpha must have one value per training sample, shape "
                             f"({X.shape[0]},); got shape {alpha.shape}")
        if not np.all(np.isfinite(alpha)) or alpha.min() < 0.0 or alpha.max() > clf.C:
            raise ValueError(f"alpha must be finite and within [0, C={clf.C!r}]")
        y_idx = clf._set_statistics(X, y)
        clf.solver_ = None
        clf.n_iter_ = 0
        clf.kkt_violation_ = float("nan")
        clf._set_dual(clf._prepare(X), y_idx, alpha.copy())
        return clf

    def _scores(self, X) -> np.ndarray:
        check_is_fitted(self)
        X = validate_data(self, X, dtype=np.float64, reset=False)
        return self._kernel(self._prepare(X), self._support_views) @ self._score_weights

    def decision_function(self, X) -> np.ndarray:
        """Class scores (n_samples, n_classes); for two classes score(1) - score(0)."""
        s = self._scores(X)
        return s[:, 1] - s[:, 0] if s.shape[1] == 2 else s

    def predict(self, X) -> np.ndarray:
        """Label with the highest score."""
        scores = self._scores(X)
        return self.classes_[np.argmax(scores, axis=1)]
