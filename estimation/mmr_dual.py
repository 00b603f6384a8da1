"""Solvers of MMR's dual (estimation.mmr): max_a sum_i a_i - 1/2 a^T Q a, 0 <= a_i <= C.

Each returns (alpha, iterations, largest KKT violation) and stops when the projected
gradient's largest entry is <= ``tol``: libsvm's SMO (:func:`solve_dual_smo`), projected
conjugate gradients (:func:`solve_dual_mprgp`), scipy's L-BFGS-B, an exact projected Newton
method and coordinate ascent. No Drake, no scikit-learn estimator state.
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy.linalg import cho_factor, cho_solve
from scipy.linalg.blas import dsymv, ssymv
from scipy.optimize import Bounds, minimize
from sklearn import config_context
from sklearn.exceptions import ConvergenceWarning
from sklearn.svm import SVC

try:  # libsvm's binding itself: skips SVC.fit's input checks, a fixed cost on small data
    from sklearn.svm import _libsvm
except ImportError:  # pragma: no cover - private module moved: go through SVC
    _libsvm = None

DEFAULT_MAX_ITER = 10_000  # L-BFGS-B / Newton iterations, coordinate sweeps (max_iter=None)


def _kkt_violation(alpha: np.ndarray, grad: np.ndarray, C: float) -> float:
    """Largest projected gradient of the minimisation objective (0 at the optimum)."""
    pg = np.where(alpha <= 0.0, np.minimum(grad, 0.0),
                  np.where(alpha >= C, np.maximum(grad, 0.0), grad))
    return float(np.max(np.abs(pg))) if pg.size else 0.0


def solve_dual_cd(Q: np.ndarray, C: float, tol: float, max_iter: int,
                  alpha0: np.ndarray | None = None) -> tuple[np.ndarray, int, float]:
    """Exact cyclic coordinate ascent on the box-constrained dual.

    Returns (alpha, sweeps, final KKT violation).
    """
    n = Q.shape[0]
    alpha = np.zeros(n) if alpha0 is None else alpha0.copy()
    grad = Q @ alpha - 1.0  # gradient of 1/2 a'Qa - 1'a
    diag = np.diag(Q).copy()
    violation = _kkt_violation(alpha, grad, C)
    sweeps = 0
    while violation > tol and sweeps < max_iter:
        sweeps += 1
        for i in range(n):
            if diag[i] > 0.0:
                new = min(max(alpha[i] - grad[i] / diag[i], 0.0), C)
            else:
                new = C if grad[i] < 0.0 else alpha[i]
            delta = new - alpha[i]
            if delta != 0.0:
                alpha[i] = new
                grad += delta * Q[:, i]
        violation = _kkt_violation(alpha, grad, C)
    return alpha, sweeps, violation


def _objective(Q: np.ndarray, alpha: np.ndarray) -> float:
    """Dual objective to minimise: 1/2 a'Qa - sum(a)."""
    return 0.5 * float(alpha @ (Q @ alpha)) - float(alpha.sum())


def _face_step(Q: np.ndarray, grad: np.ndarray, free: np.ndarray) -> tuple[np.ndarray, bool]:
    """Step for the free variables (others fixed): the Newton step to the face minimiser,
    or, if Q_FF is singular and the face unbounded below (clusters of near-identical
    samples), the zero-curvature descent direction. Returns (step, is_newton)."""
    QF, gF = Q[np.ix_(free, free)], grad[free]
    try:
        step = -cho_solve(cho_factor(QF, check_finite=False), gF, check_finite=False)
        if np.linalg.norm(QF @ step + gF) <= 1e-8 * max(1.0, float(np.linalg.norm(gF))):
            return step, True
    except np.linalg.LinAlgError:
        pass
    w, V = np.linalg.eigh(QF)
    keep = w > 1e-10 * max(float(w[-1]), 1e-300)
    coef = V.T @ gF
    null = -V[:, ~keep] @ coef[~keep]  # f decreases linearly along it
    if np.linalg.norm(null) > 1e-9 * max(1.0, float(np.linalg.norm(gF))):
        return null, False
    return -V[:, keep] @ (coef[keep] / w[keep]), True


def solve_dual_newton(Q: np.ndarray, C: float, tol: float, max_iter: int,
                      sweeps_per_step: int = 3,
                      alpha0: np.ndarray | None = None) -> tuple[np.ndarray, int, float]:
    """Coordinate ascent to find the active bounds, alternated with exact face steps: a
    Newton step to the minimiser over the variables strictly inside (0, C), or a
    zero-curvature descent step where that face is singular, each cut at the first bound
    it meets (ratio test). Converges to machine precision in a few rounds once the active
    set is right, and stays robust on the near-singular Q of clustered data; each round
    costs a Cholesky factorisation of the free block, so it suits small problems and tight
    tolerances.

    Returns (alpha, coordinate sweeps + Newton steps, final KKT violation).
    """
    n = Q.shape[0]
    alpha, n_iter = (np.zeros(n) if alpha0 is None else alpha0.copy()), 0
    while True:
        alpha, sweeps, violation = solve_dual_cd(Q, C, tol, sweeps_per_step, alpha)
        n_iter += sweeps
        if violation <= tol or n_iter >= max_iter:
            return alpha, n_iter, violation
        free = (alpha > 0.0) & (alpha < C)
        for _ in range(int(free.sum())):  # each non-Newton step fixes one more variable
            if not free.any():
                break
            step, newton = _face_step(Q, Q @ alpha - 1.0, free)
            with np.errstate(divide="ignore", invalid="ignore"):
                room = np.where(step > 0, (C - alpha[free]) / step,
                                np.where(step < 0, -alpha[free] / step, np.inf))
            t = min(1.0, float(room.min())) if newton else float(room.min())
            cut = alpha.copy()
            cut[free] = np.clip(alpha[free] + t * step, 0.0, C)
            if newton and t < 1.0:  # the projected full step may fix many bounds at once
                projected = alpha.copy()
                projected[free] = np.clip(alpha[free] + step, 0.0, C)
                if _objective(Q, projected) < _objective(Q, cut):
                    cut = projected
            alpha = cut
            n_iter += 1
            if newton and t >= 1.0:
                break
            free = (alpha > 0.0) & (alpha < C)


def solve_dual_lbfgsb(Q: np.ndarray, C: float, tol: float,
                      max_iter: int) -> tuple[np.ndarray, int, float]:
    """Bound-constrained quasi-Newton (scipy's L-BFGS-B) on the dual, one matrix-vector
    product per iteration; polished by coordinate ascent if the line search stops before
    the KKT tolerance is met. Fast when Q is well conditioned (narrow kernels)."""
    n = Q.shape[0]

    def fun(a: np.ndarray) -> tuple[float, np.ndarray]:
        qa = Q @ a
        return 0.5 * float(a @ qa) - float(a.sum()), qa - 1.0

    res = minimize(fun, np.zeros(n), jac=True, method="L-BFGS-B",
                   bounds=Bounds(np.zeros(n), np.full(n, C)),
                   options={"maxiter": max_iter, "gtol": tol, "ftol": 1e-15})
    alpha = np.clip(res.x, 0.0, C)
    violation = _kkt_violation(alpha, Q @ alpha - 1.0, C)
    n_iter = max(int(res.nit), 1)
    if violation > tol:
        alpha, sweeps, violation = solve_dual_cd(Q, C, tol, max_iter, alpha)
        n_iter += sweeps
    return alpha, n_iter, violation


def solve_dual_mprgp(Q: np.ndarray, C: float, tol: float,
                     max_iter: int) -> tuple[np.ndarray, int, float]:
    """Dostal's MPRGP (modified proportioning with reduced gradient projections) on the dual.

    Conjugate-gradient steps on the free variables, expansion steps (to the first bound
    met, then a projected gradient step of length ``abar``, halved while it fails to
    decrease the objective) when a CG step would leave the box, and proportioning steps
    that free bound variables when their chopped gradient dominates. One product with Q per
    iteration, read from the **upper triangle only** (BLAS dsymv, or ssymv for a
    single-precision ``Q``: half the memory traffic, products off by ~1e-6; the lower
    triangle of ``Q`` need not be filled). Fast when Q is well conditioned (narrow
    kernels).

    Returns (alpha, iterations, final KKT violation).
    """
    n = Q.shape[0]
    QF = Q.T  # Fortran view of the C-ordered matrix: its lower triangle is Q's upper one

    def mv(v: np.ndarray) -> np.ndarray:
        if QF.dtype == np.float32:
            return ssymv(1.0, QF, v.astype(np.float32), lower=1).astype(np.float64)
        return dsymv(1.0, QF, v, lower=1)

    def split(x: np.ndarray, g: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = x <= 0.0, x >= C
        phi = np.where(lo | hi, 0.0, g)  # free gradient
        beta = np.where(lo, np.minimum(g, 0.0), np.where(hi, np.maximum(g, 0.0), 0.0))
        return phi, beta  # beta: chopped gradient

    def room(x: np.ndarray, d: np.ndarray) -> np.ndarray:  # step to the bound along -d
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(d > 0, x / d, np.where(d < 0, (x - C) / d, np.inf))

    x, g = np.zeros(n), -np.ones(n)
    phi, beta = split(x, g)
    p, abar, it = phi.copy(), 1.0, 0
    while True:
        if np.max(np.abs(phi + beta)) <= tol:
            g = mv(x) - 1.0  # the incremental gradient drifts: confirm on a fresh one
            phi, beta = split(x, g)
            p = phi.copy()
            if np.max(np.abs(phi + beta)) <= tol or it >= max_iter:
                break
        if it >= max_iter:
            break
        it += 1
        reduced = np.where(phi > 0, np.minimum(x / abar, phi),
                           np.maximum((x - C) / abar, phi))
        if beta @ beta <= reduced @ phi:  # proportional: work on the free variables
            Ap = mv(p)
            pAp = float(p @ Ap)
            step = float(g @ p) / pAp if pAp > 0.0 else np.inf
            r = room(x, p)
            feasible = float(r.min())
            if step < feasible:  # conjugate gradient step
                x -= step * p
                np.clip(x, 0.0, C, out=x)
                g -= step * Ap
                phi, beta = split(x, g)
                p = phi - (float(phi @ Ap) / pAp) * p
                continue
            # expansion: to the first bound, then a projected free-gradient step
            x -= feasible * p
            hit = r <= feasible
            x[hit & (p > 0)] = 0.0
            x[hit & (p < 0)] = C
            g -= feasible * Ap
            phi, beta = split(x, g)
            while True:
                s = np.clip(x - abar * phi, 0.0, C) - x
                As = mv(s)
                if float(g @ s) + 0.5 * float(s @ As) <= 0.0 or abar < 1e-12:
                    break
                abar *= 0.5
            x += s
            g += As
        else:  # proportioning: release the bound variables that want to move inwards
            Ad = mv(beta)
            dAd = float(beta @ Ad)
            step = float(g @ beta) / dAd if dAd > 0.0 else np.inf
            r = room(x, beta)
            step = min(step, float(r.min()))
            x -= step * beta
            hit = r <= step
            x[hit & (beta > 0)] = 0.0
            x[hit & (beta < 0)] = C
            g -= step * Ad
        np.clip(x, 0.0, C, out=x)
        phi, beta = split(x, g)
        p = phi.copy()
    return x, max(it, 1), _kkt_violation(x, g, C)


def solve_dual_smo(P: np.ndarray, C: float, tol: float, max_iter: int | None,
                   labels: np.ndarray | None = None) -> tuple[np.ndarray, int, float]:
    """libsvm's SMO (through :class:`sklearn.svm.SVC` with a precomputed kernel) on the dual.

    ``P`` is (n + 2, n + 2): in its top-left block the dual matrix Q signed by ``labels``
    (P_ij = y_i y_j Q_ij with y = ``labels``, one +-1 per sample, default all +1, so that
    libsvm's H = y y' P is Q), zeros in the last two rows and columns; it is modified (the
    two dummies' diagonal). libsvm solves min 1/2 b'Hb - 1'b, 0 <= b_i <= C_i, y'b = 0. Two
    dummy samples, labelled +1 and -1, uncoupled from the others, with a tiny curvature
    ``kappa`` and a box far above 1 / kappa, absorb the equality constraint: minimised
    over them it leaves min 1/2 b'Qb - 1'b + kappa / 4 (y'b)^2 over the box, that is MMR's
    dual (b = alpha) up to a gradient change <= kappa n C / 2 = tol / 100. With a free
    dummy of either label, every pair of samples of opposite labels can rise together
    (the moves of an SVM with an offset), which SMO needs far fewer iterations for than
    the single moves of one dummy: label the two classes of a binary problem by their
    output sign and Q becomes an ordinary positive kernel. libsvm's stopping rule (largest
    violating pair <= eps, the dummies' gradients ~0) bounds every |projected gradient| by
    eps, so eps = tol / 2 leaves room for libsvm's single-precision kernel cache; a result
    above ``tol`` is finished by :func:`solve_dual_newton`.

    Returns (alpha, SMO iterations (+ Newton polish), final KKT violation).
    """
    n = P.shape[0] - 2
    y = np.ones(n) if labels is None else np.asarray(labels, dtype=np.float64)
    kappa = 0.02 * tol / (n * C)
    P[n, n] = P[n + 1, n + 1] = kappa
    lab = np.concatenate([y, [1.0, -1.0]])
    weight = np.ones(n + 2)
    weight[n:] = (1.0 / kappa + n * C + 1.0) / C  # the dummies' box: 1 / kappa + n C + 1
    support, dual_coef, n_iter = _libsvm_fit(np.ascontiguousarray(P, dtype=np.float64), lab,
                                             weight, C, 0.5 * tol, max_iter)
    P[n, n] = P[n + 1, n + 1] = 0.0
    alpha = np.zeros(n + 2)
    alpha[support] = np.abs(dual_coef)
    alpha = np.clip(alpha[:n], 0.0, C)
    grad = y * (P[:n, :n] @ (y * alpha)) - 1.0
    violation = _kkt_violation(alpha, grad, C)
    budget = DEFAULT_MAX_ITER if max_iter is None else int(max_iter) - n_iter
    if violation > tol and budget > 0:
        Q = P[:n, :n] * np.outer(y, y)
        alpha, steps, violation = solve_dual_newton(Q, C, tol, budget, alpha0=alpha)
        n_iter += steps
    return alpha, n_iter, violation


def _libsvm_fit(P: np.ndarray, y: np.ndarray, weight: np.ndarray, C: float, tol: float,
                max_iter: int | None) -> tuple[np.ndarray, np.ndarray, int]:
    """libsvm's C-SVC on the precomputed kernel P with labels y (+-1) and sample weights:
    (support indices, their |dual coefficients|, iterations). Convergence is judged by
    the caller, on the dual variables."""
    limit = -1 if max_iter is None else int(max_iter)
    if _libsvm is not None:
        _libsvm.set_verbosity_wrap(0)
        support, _, _, dual_coef, _, _, _, _, n_iter = _libsvm.fit(
            P, (y > 0).astype(np.float64), svm_type=0, sample_weight=weight,
            class_weight=np.empty(0), kernel="precomputed", C=C, nu=0.5,
            probability=0, degree=3, shrinking=1, tol=tol, cache_size=200.0,
            coef0=0.0, gamma=0.0, epsilon=0.1, max_iter=limit, random_seed=0)
        return np.asarray(support), np.abs(dual_coef[0]), max(int(np.sum(n_iter)), 1)
    svm = SVC(kernel="precomputed", C=C, tol=tol, shrinking=True, max_iter=limit)
    with warnings.catch_warnings(), config_context(skip_parameter_validation=True,
                                                   assume_finite=True):
        warnings.simplefilter("ignore", ConvergenceWarning)
        svm.fit(P, y, sample_weight=weight)
    return svm.support_, np.abs(svm.dual_coef_[0]), max(int(np.sum(svm.n_iter_)), 1)


def off_diagonal_mass(R: np.ndarray, rows: np.ndarray) -> float:
    """RMS of the off-diagonal L2 norms of the rows R = Q[rows] of Q."""
    diag = R[np.arange(rows.size), rows]
    sq = (float(np.vdot(R, R)) - float(diag @ diag)) / rows.size
    return float(np.sqrt(max(sq, 0.0)))
