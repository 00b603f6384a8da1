"""MMR classifier: scikit-learn conformance, separable and noisy data, views, solvers,
input normalisation, rebuilding from the dual variables."""

import warnings

import numpy as np
import pytest
from sklearn.datasets import (
    load_breast_cancer,
    load_iris,
    load_wine,
    make_blobs,
    make_classification,
)
from sklearn.exceptions import ConvergenceWarning
from sklearn.model_selection import train_test_split
from sklearn.pipeline import make_pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC
from sklearn.utils.estimator_checks import parametrize_with_checks

from estimation.features import HapticFeatures, ViewSpec
from estimation.mmr import MMRClassifier


@parametrize_with_checks([MMRClassifier(), MMRClassifier(kernel="linear"),
                          MMRClassifier(kernel="polynomial", degree=3, C=0.3),
                          MMRClassifier(normalize="sphere", solver="smo"),
                          MMRClassifier(normalize="none", solver="mprgp", sigma=0.3)])
def test_sklearn_compatible(estimator, check):
    check(estimator)


@pytest.mark.parametrize("kernel", ["gaussian", "linear", "polynomial"])
@pytest.mark.parametrize("solver", ["auto", "smo", "mprgp", "lbfgsb", "cd"])
def test_perfect_on_separable_data(kernel, solver):
    X, y = make_blobs(n_samples=240, centers=[[0, 5], [5, -3], [-5, -3]], cluster_std=0.6,
                      random_state=1)
    Xtr, Xte, ytr, yte = train_test_split(X, y, test_size=0.5, random_state=0)
    clf = MMRClassifier(kernel=kernel, solver=solver).fit(Xtr, ytr)
    assert clf.score(Xtr, ytr) == 1.0
    assert clf.score(Xte, yte) == 1.0
    assert clf.kkt_violation_ <= clf.tol
    assert np.all((clf.alpha_ >= 0) & (clf.alpha_ <= clf.C))


def test_sensible_on_noisy_data_compared_with_svc():
    X, y = make_classification(n_samples=600, n_features=10, n_informative=5, n_classes=3,
                               flip_y=0.15, class_sep=1.0, random_state=3)
    Xtr, Xte, ytr, yte = train_test_split(X, y, test_size=0.4, random_state=0, stratify=y)
    mmr = MMRClassifier(C=0.3, sigma=0.7).fit(Xtr, ytr).score(Xte, yte)
    svc = SVC().fit(Xtr, ytr).score(Xte, yte)
    assert mmr > 0.6  # chance is 1/3; 15 % of the labels are random
    assert mmr >= svc - 0.06


@pytest.mark.parametrize("centers", [4, 2])  # two classes: SMO with the output signs
@pytest.mark.parametrize("sigma", [0.2, 1.0])
def test_solvers_reach_the_same_optimum(sigma, centers):
    X, y = make_blobs(n_samples=150, centers=centers, cluster_std=2.5, random_state=5)
    fits = [MMRClassifier(C=0.5, sigma=sigma, tol=1e-7, max_iter=20000, solver=s).fit(X, y)
            for s in ("newton", "smo", "mprgp", "lbfgsb", "cd")]
    for f in fits:
        assert f.kkt_violation_ <= 1e-7
        assert f.solver_ == f.solver
    for f in fits[1:]:
        np.testing.assert_allclose(f.alpha_, fits[0].alpha_, atol=1e-4)
        np.testing.assert_allclose(f.decision_function(X), fits[0].decision_function(X),
                                   atol=1e-4)


@pytest.mark.parametrize("C", [0.3, 3.0, 30.0])
def test_binary_smo_meets_tol_in_few_iterations(C):
    # The two dummies let pairs of opposite classes rise together: far fewer SMO steps
    # than samples' single moves (the one-dummy form took 3-5 x as many here).
    X, y = load_breast_cancer(return_X_y=True)
    X = StandardScaler().fit_transform(X)
    clf = MMRClassifier(C=C, sigma=1.0, solver="smo").fit(X, y)
    assert clf.kkt_violation_ <= clf.tol
    assert clf.n_iter_ < 1.5 * X.shape[0]
    exact = MMRClassifier(C=C, sigma=1.0, solver="newton", tol=1e-8).fit(X, y)
    np.testing.assert_allclose(clf.decision_function(X), exact.decision_function(X),
                               atol=0.05 * max(1.0, float(np.abs(exact.alpha_).max())))


def test_single_precision_gram_matches_double():
    X, y = make_classification(n_samples=300, n_features=12, n_informative=6, n_classes=3,
                               random_state=2)
    for sigma in (0.1, 0.5, 2.0):
        fast = MMRClassifier(sigma=sigma).fit(X, y)  # tol 1e-3: single-precision Gram
        views = fast._prepare(X)
        order = np.argsort(fast.classes_.searchsorted(y), kind="stable")
        ys = fast.classes_.searchsorted(y)[order]
        sv = (views[0][order], [])
        q32 = fast._gram(sv, ys)
        fast.tol = 1e-6  # double precision
        q64 = fast._gram(sv, ys)
        # exponent off by ~1e-7 * 2 g = 1e-5 at sigma = 0.1
        np.testing.assert_allclose(q32, q64, atol=2e-5)
        assert q32.dtype == np.float64


def test_auto_threshold_grows_with_the_sample_count():
    from estimation.mmr import AUTO_MPRGP_BELOW, auto_mprgp_threshold

    values = [auto_mprgp_threshold(n) for n in (10, 160, 300, 560, 5000)]
    assert values == sorted(values)
    assert values[0] == 0.8 and values[-1] == AUTO_MPRGP_BELOW


def test_smo_through_libsvm_directly_matches_svc(monkeypatch):
    import estimation.mmr_dual as dual

    X, y = make_blobs(n_samples=150, centers=4, cluster_std=2.5, random_state=5)
    direct = MMRClassifier(C=2.0, solver="smo").fit(X, y)
    monkeypatch.setattr(dual, "_libsvm", None)  # the SVC(kernel="precomputed") fallback
    through_svc = MMRClassifier(C=2.0, solver="smo").fit(X, y)
    np.testing.assert_array_equal(direct.alpha_, through_svc.alpha_)
    assert direct.n_iter_ == through_svc.n_iter_


def test_newton_solver_is_exact_on_clustered_data():
    # Near-duplicate samples (like repeated haptic measurements of one state) make the dual
    # matrix almost singular; L-BFGS-B stalls there, the default solver must not.
    X, y = make_blobs(n_samples=80, centers=[[0, 6], [6, 0], [0, -6], [-6, 0]],
                      cluster_std=0.5, random_state=0)
    clf = MMRClassifier(tol=1e-10, solver="newton").fit(X, y)
    assert clf.kkt_violation_ <= 1e-10
    assert clf.score(X, y) == 1.0
    # the default solver gets there too (SMO, then an exact polish below libsvm's float
    # precision), and at the default tolerance without any warning
    tight = MMRClassifier(tol=1e-10).fit(X, y)
    assert tight.kkt_violation_ <= 1e-10
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConvergenceWarning)
        assert MMRClassifier().fit(X, y).kkt_violation_ <= 1e-3


def test_auto_solver_picks_conjugate_gradients_for_narrow_kernels_and_smo_for_wide():
    X, y = make_classification(n_samples=400, n_features=10, n_informative=6, n_classes=3,
                               random_state=0)
    assert MMRClassifier(sigma=0.2).fit(X, y).solver_ == "mprgp"
    assert MMRClassifier(sigma=2.0).fit(X, y).solver_ == "smo"


def test_iteration_limit_warns():
    X, y = make_classification(n_samples=200, n_features=8, n_classes=3, n_informative=5,
                               random_state=1)
    for solver in ("smo", "mprgp", "lbfgsb"):
        with pytest.warns(ConvergenceWarning, match=f"solver '{solver}'"):
            clf = MMRClassifier(sigma=1.0, C=10.0, solver=solver, max_iter=1).fit(X, y)
        assert clf.kkt_violation_ > clf.tol


@pytest.mark.parametrize("name, loader", [("iris", load_iris), ("wine", load_wine),
                                          ("breast_cancer", load_breast_cancer)])
def test_no_convergence_warning_at_default_tolerance(name, loader):
    X, y = loader(return_X_y=True)
    X = StandardScaler().fit_transform(X)
    with warnings.catch_warnings():
        warnings.simplefilter("error", ConvergenceWarning)
        for sigma in (0.1, 0.5, 2.5):
            for C in (0.1, 30.0):
                clf = MMRClassifier(sigma=sigma, C=C).fit(X, y)
                assert clf.kkt_violation_ <= clf.tol, (name, sigma, C)


def test_held_out_accuracy_with_default_parameters():
    X, y = load_iris(return_X_y=True)
    Xtr, Xte, ytr, yte = train_test_split(X, y, test_size=0.3, random_state=0, stratify=y)
    mmr = make_pipeline(StandardScaler(), MMRClassifier()).fit(Xtr, ytr)
    svc = make_pipeline(StandardScaler(), SVC()).fit(Xtr, ytr)
    assert mmr.score(Xte, yte) >= 0.95
    assert mmr.score(Xte, yte) >= svc.score(Xte, yte) - 0.03


def test_kernel_product_of_views_solves_what_one_view_cannot():
    # label = sign(x0) XOR sign(x1): each 1-column view normalises to its sign, the linear
    # view kernels multiply to sign(x0 x1) sign(x0' x1'), which separates the classes.
    rng = np.random.default_rng(0)
    X = rng.choice([-1.0, 1.0], size=(200, 2)) * rng.uniform(0.2, 1.0, size=(200, 2))
    y = (np.sign(X[:, 0]) * np.sign(X[:, 1]) > 0).astype(int)
    views = MMRClassifier(kernel="linear", views=[[0], slice(1, 2)]).fit(X, y)
    single = MMRClassifier(kernel="linear").fit(X, y)
    assert views.score(X, y) == 1.0
    assert single.score(X, y) < 0.75
    assert [v.tolist() for v in views.view_indices_] == [[0], [1]]


def test_scale_keeps_the_row_norms_that_sphere_discards():
    # Two classes on concentric spheres: only the norm of a row tells them apart.
    rng = np.random.default_rng(3)
    D = rng.normal(size=(400, 3))
    D /= np.linalg.norm(D, axis=1, keepdims=True)
    y = np.repeat([0, 1], 200)
    X = D * np.where(y == 0, 1.0, 2.0)[:, None] + rng.normal(0, 0.05, size=(400, 3))
    Xtr, Xte, ytr, yte = train_test_split(X, y, test_size=0.5, random_state=0, stratify=y)
    assert MMRClassifier(normalize="scale").fit(Xtr, ytr).score(Xte, yte) >= 0.97
    assert MMRClassifier(normalize="none").fit(Xtr, ytr).score(Xte, yte) >= 0.97
    assert MMRClassifier(normalize="lift").fit(Xtr, ytr).score(Xte, yte) >= 0.97
    assert MMRClassifier(normalize="sphere").fit(Xtr, ytr).score(Xte, yte) <= 0.7


def test_view_scales_are_rms_norms_and_sigma_is_relative_to_them():
    X, y = make_blobs(n_samples=120, centers=3, n_features=4, random_state=2)
    views = [slice(0, 2), slice(2, 4)]
    clf = MMRClassifier(views=views).fit(X, y)
    for idx, s in zip(clf.view_indices_, clf.view_scales_, strict=True):
        Z = X[:, idx] - X[:, idx].mean(axis=0)
        assert s == pytest.approx(np.sqrt(np.mean(np.sum(Z**2, axis=1))))
    assert np.all(MMRClassifier(normalize="sphere").fit(X, y).view_scales_ == 1.0)
    # "none": sigma in the data's units, so scaling the data and sigma together is a no-op
    exact = {"solver": "newton", "tol": 1e-10, "normalize": "none"}
    a = MMRClassifier(sigma=2.0, **exact).fit(X, y)
    b = MMRClassifier(sigma=20.0, **exact).fit(10.0 * X, y)
    np.testing.assert_allclose(b.decision_function(10.0 * X), a.decision_function(X),
                               atol=1e-6)


def test_lift_puts_scaled_rows_with_the_lift_coordinate_on_the_unit_sphere():
    X, y = make_blobs(n_samples=90, centers=3, n_features=3, random_state=4)
    clf = MMRClassifier(lift=0.7).fit(X, y)
    assert clf.normalize == "lift"  # the default
    G, _ = clf._prepare(X)
    Zc = X - X.mean(axis=0)
    rms = np.sqrt(np.mean(np.sum(Zc**2, axis=1)))
    assert clf.view_scales_[0] == pytest.approx(rms)
    Z = Zc / rms
    norm = np.sqrt(np.sum(Z**2, axis=1) + 0.7**2)
    np.testing.assert_allclose(G, np.column_stack([Z, np.full(90, 0.7)]) / norm[:, None])
    # the norm of a row still counts (unlike "sphere"), less so the larger the lift
    mean = clf.view_means_[0]
    moved = mean + 2.0 * (X - mean)
    assert not np.allclose(clf.decision_function(moved), clf.decision_function(X))


def test_sphere_normalisation_ignores_the_norm_of_each_row():
    X, y = make_blobs(n_samples=90, centers=3, n_features=3, random_state=4)
    clf = MMRClassifier(normalize="sphere").fit(X, y)
    mean = clf.view_means_[0]
    scales = np.random.default_rng(0).uniform(0.5, 3.0, size=(90, 1))
    moved = mean + scales * (X - mean)  # every centred row stretched by its own factor
    np.testing.assert_allclose(clf.decision_function(moved), clf.decision_function(X),
                               atol=1e-12)
    scaled = MMRClassifier(normalize="scale").fit(X, y)
    assert not np.allclose(scaled.decision_function(moved), scaled.decision_function(X))


def test_per_view_centring_and_normalisation_use_training_statistics():
    X, y = make_blobs(n_samples=120, centers=3, n_features=4, random_state=2)
    views = [slice(0, 2), slice(2, 4)]
    exact = {"solver": "newton", "tol": 1e-10}
    clf = MMRClassifier(views=views, **exact).fit(X, y)
    np.testing.assert_allclose(clf.view_means_[0], X[:, :2].mean(axis=0))
    # Each view is divided by its RMS norm, so positive scaling of a view changes nothing,
    # and a common shift of train and test data is removed by the fitted means.
    Z = X.copy()
    Z[:, 2:] *= 13.0
    scaled = MMRClassifier(views=views, **exact).fit(Z, y)
    np.testing.assert_allclose(scaled.decision_function(Z), clf.decision_function(X),
                               atol=1e-6)
    shifted = MMRClassifier(views=views, **exact).fit(X + 50.0, y)
    np.testing.assert_allclose(shifted.decision_function(X + 50.0), clf.decision_function(X),
                               atol=1e-6)


def test_output_codes_are_centred_and_normalised_one_hot():
    y = np.array([0] * 10 + [1] * 30 + [2] * 60)
    X = np.random.default_rng(1).normal(size=(100, 3)) + y[:, None]
    clf = MMRClassifier().fit(X, y)
    freq = np.array([0.1, 0.3, 0.6])
    expected = np.eye(3) - freq
    expected /= np.linalg.norm(expected, axis=1, keepdims=True)
    np.testing.assert_allclose(clf.output_codes_, expected)


def test_output_kernel_is_exact_where_the_theory_is():
    from estimation.mmr_kernels import output_codes, output_kernel

    # two classes: phi(1) = -phi(0), unit vectors, whatever the class frequencies
    for freq in ([0.37, 0.63], [212 / 427, 215 / 427], [159 / 426, 267 / 426]):
        KY = output_kernel(output_codes(2, np.array(freq)))
        assert np.array_equal(KY, [[1.0, -1.0], [-1.0, 1.0]])
    codes = output_codes(3, np.array([0.1, 0.3, 0.6]))
    KY = output_kernel(codes)
    assert np.all(np.diag(KY) == 1.0)
    np.testing.assert_allclose(KY, codes @ codes.T, atol=1e-15)


def test_a_view_of_every_column_is_the_input_itself():
    from estimation.mmr_inputs import view_columns, view_indices

    X = np.arange(12.0).reshape(3, 4)
    assert view_columns(X, view_indices(None, 4)[0]) is X
    assert view_columns(X, view_indices([slice(None)], 4)[0]) is X
    np.testing.assert_array_equal(view_columns(X, np.array([3, 0])), X[:, [3, 0]])
    np.testing.assert_array_equal(view_columns(X, np.array([0, 1, 3, 2])), X[:, [0, 1, 3, 2]])


def test_decision_function_shapes_and_predict_consistency():
    X, y = make_blobs(n_samples=90, centers=3, random_state=0)
    labels = np.array(["binding", "open", "top"])[y]
    clf = MMRClassifier().fit(X, labels)
    d = clf.decision_function(X)
    assert d.shape == (90, 3)
    np.testing.assert_array_equal(clf.predict(X), clf.classes_[d.argmax(axis=1)])
    binary = MMRClassifier().fit(X[y < 2], labels[y < 2])
    db = binary.decision_function(X[y < 2])
    assert db.shape == (int((y < 2).sum()),)
    np.testing.assert_array_equal(binary.predict(X[y < 2]), binary.classes_[(db > 0).astype(int)])


def test_classifies_synthetic_haptic_logs():
    # Four "edges" of a book: a force bump at a class-specific place along the slide,
    # different durations and sampling rates per log.
    rng = np.random.default_rng(4)
    logs, labels = [], []
    for label, centre in enumerate([0.2, 0.4, 0.6, 0.8]):
        for _ in range(15):
            n = int(rng.integers(60, 120))
            t = np.sort(rng.uniform(0, rng.uniform(1.5, 2.5), n))
            s = (t - t[0]) / (t[-1] - t[0])
            bump = np.exp(-((s - centre) / 0.08) ** 2)
            F = np.column_stack([bump, 0.3 * bump, np.ones(n)]) + rng.normal(0, 0.1, (n, 3))
            T = np.column_stack([np.zeros(n), 0.5 * bump, np.zeros(n)])
            arm = {"t": t, "F": F, "T": T + rng.normal(0, 0.1, (n, 3)),
                   "P": np.column_stack([s, np.zeros(n), np.zeros(n)])}
            logs.append({"left": arm, "right": arm})
            labels.append(label)
    # Both views carry the class (a product of kernels is only as good as each factor).
    feats = HapticFeatures(40, [ViewSpec(("F",), ("left",)), ViewSpec(("T",), ("left",))])
    X, y = feats.transform(logs), np.array(labels)
    Xtr, Xte, ytr, yte = train_test_split(X, y, test_size=0.5, random_state=0, stratify=y)
    clf = MMRClassifier(views=feats.view_slices, kernel=["gaussian", "linear"]).fit(Xtr, ytr)
    assert clf.score(Xte, yte) >= 0.95


@pytest.mark.parametrize("params, message", [
    ({"kernel": "rbf"}, "unknown kernel"),
    ({"kernel": ["linear", "gaussian"]}, "2 kernels for 1 views"),
    ({"C": 0.0}, "C must be"),
    ({"sigma": -1.0}, "sigma must be"),
    ({"solver": "sgd"}, "unknown solver"),
    ({"normalize": "l2"}, "normalize must be one of"),
    ({"normalize": None}, "normalize must be one of"),
    ({"lift": 0.0}, "lift must be a positive finite number"),
    ({"lift": -1.0}, "lift must be a positive finite number"),
    ({"lift": np.inf}, "lift must be a positive finite number"),
    ({"lift": "high"}, "lift must be a positive finite number"),
    ({"lift": None}, "lift must be a positive finite number"),
    ({"tol": 0.0}, "tol must be positive"),
    ({"max_iter": 0}, "max_iter must be"),
    ({"max_iter": 2.5}, "max_iter must be"),
    ({"coef0": -1.0}, "coef0 must be"),
    ({"degree": 0}, "degree must be"),
    ({"views": [[0, 7]]}, "outside"),
    ({"views": [slice(5, 9)]}, "selects no column"),
    ({"views": []}, "non-empty"),
])
def test_bad_parameters_raise_at_fit(params, message):
    X, y = make_blobs(n_samples=30, centers=2, n_features=3, random_state=0)
    with pytest.raises(ValueError, match=message):
        MMRClassifier(**params).fit(X, y)


def test_single_class_is_rejected():
    with pytest.raises(ValueError, match="at least 2 classes"):
        MMRClassifier().fit(np.random.default_rng(0).normal(size=(10, 2)), np.ones(10))


REBUILD_CASES = [
    {},
    {"normalize": "sphere", "solver": "newton", "tol": 1e-6},
    {"normalize": "none", "sigma": 3.0, "C": 10.0},
    {"normalize": "lift", "lift": 2.0, "solver": "mprgp"},
    {"normalize": "scale", "sigma": 1.0},
    {"kernel": ["gaussian", "linear"], "views": [slice(0, 3), [3, 4, 5]]},
    {"kernel": "polynomial", "degree": 3, "views": [np.array([0, 2, 4]), slice(1, 6, 2)]},
]


@pytest.mark.parametrize("params", REBUILD_CASES)
def test_from_dual_predicts_exactly_like_the_fitted_model(params):
    X, y = make_classification(n_samples=150, n_features=6, n_informative=4, n_classes=3,
                               random_state=7)
    labels = np.array(["binding", "open", "top"], dtype=object)[y]
    Xtr, Xte, ytr, _ = train_test_split(X, labels, test_size=0.3, random_state=0)
    fitted = MMRClassifier(**params).fit(Xtr, ytr)
    rebuilt = MMRClassifier.from_dual(Xtr, ytr, fitted.alpha_, **fitted.get_params())
    np.testing.assert_array_equal(rebuilt.decision_function(Xte), fitted.decision_function(Xte))
    np.testing.assert_array_equal(rebuilt.predict(Xte), fitted.predict(Xte))
    np.testing.assert_array_equal(rebuilt.classes_, fitted.classes_)
    np.testing.assert_array_equal(rebuilt.support_, fitted.support_)
    assert rebuilt.get_params() == fitted.get_params()
    assert rebuilt.n_features_in_ == fitted.n_features_in_
    assert rebuilt.n_iter_ == 0 and np.isnan(rebuilt.kkt_violation_)
    assert rebuilt.alpha_ is not fitted.alpha_


def test_from_dual_validates_its_input():
    X, y = make_blobs(n_samples=40, centers=2, n_features=3, random_state=0)
    alpha = MMRClassifier().fit(X, y).alpha_
    with pytest.raises(ValueError, match="alpha must have one value per training sample"):
        MMRClassifier.from_dual(X, y, alpha[:-1])
    with pytest.raises(ValueError, match=r"alpha must be finite and within \[0, C=0.5\]"):
        MMRClassifier.from_dual(X, y, np.full(40, 0.6), C=0.5)
    with pytest.raises(ValueError, match="alpha must be finite"):
        MMRClassifier.from_dual(X, y, np.where(np.arange(40) == 3, np.nan, alpha))
    with pytest.raises(ValueError, match="normalize must be one of"):
        MMRClassifier.from_dual(X, y, alpha, normalize="unit")
    with pytest.raises(TypeError, match="gamma"):
        MMRClassifier.from_dual(X, y, alpha, gamma=0.1)
    with pytest.raises(ValueError, match="at least 2 classes"):
        MMRClassifier.from_dual(X, np.zeros(40), alpha)
