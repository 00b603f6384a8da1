"""The sensing study: haptic database on randomised books, MMR per sensing action with
cross-validation, book_grasp from every state, rotation and sensing-disturbance statistics.
"""

import dataclasses as dc
import json
import time
from pathlib import Path

import numpy as np

from estimation.discrimination import confusion_matrix
from robotplay.parallel import run_tasks
from skills.sampling import ROTATION_ORDER, STATES

CLASSES = list(ROTATION_ORDER)


# Hyper-parameters of each sensing action's MMR, chosen per training set (see fit_classifier).
PARAM_GRID = {"sigma": [0.3, 0.6, 1.0, 2.0], "C": [1.0, 10.0]}


def make_classifier(arms=("left", "right")):
    """Features and MMR of a sensing action: two views of its probing arms' series,
    (forces, torques) and (positions), Gaussian kernels multiplied.

    The MMR's sigma and C are chosen by :func:`fit_classifier` on each training set from
    :data:`PARAM_GRID`; the values here (sigma 1, C 1) are only the starting point.
    """
    from estimation.features import HapticFeatures, ViewSpec
    from estimation.mmr import MMRClassifier

    arms = tuple(arms)
    feats = HapticFeatures(n_samples=40, views=[ViewSpec(("F", "T"), arms),
                                                ViewSpec(("P",), arms)])
    return feats, MMRClassifier(C=1.0, kernel="gaussian", sigma=1.0, views=feats.view_slices)


def _folds(y, groups, n_splits: int, seed: int):
    from sklearn.model_selection import StratifiedGroupKFold, StratifiedKFold

    if groups is None:
        return StratifiedKFold(n_splits, shuffle=True, random_state=seed)
    return StratifiedGroupKFold(n_splits, shuffle=True, random_state=seed)


def fit_classifier(clf, X, y, groups=None, seed: int = 0, grid=None, n_splits: int = 4):
    """``clf`` fitted on (X, y) with its hyper-parameters chosen by an inner cross-validation
    on these data only (folds grouped by book when ``groups`` is given; grid
    :data:`PARAM_GRID`); ties go to the first grid point. Returns the fitted estimator.

    Nothing outside (X, y) is looked at, so inside :func:`cv_predictions` the test fold
    stays unseen (nested cross-validation). With too few books per class for an inner split
    the estimator is fitted with its own parameters.
    """
    from sklearn.base import clone
    from sklearn.model_selection import GridSearchCV

    y = np.asarray(y, dtype=object)
    groups = None if groups is None else np.asarray(groups)
    per_class = [len(set(groups[y == c])) if groups is not None else int(np.sum(y == c))
                 for c in np.unique(y)]
    k = min(n_splits, min(per_class))
    if k < 2:
        return clone(clf).fit(X, y)
    search = GridSearchCV(clone(clf), grid or PARAM_GRID, cv=_folds(y, groups, k, seed))
    search.fit(X, y, groups=groups)
    return search.best_estimator_


def cv_predictions(clf, X, y, n_splits: int = 5, seed: int = 0, groups=None) -> np.ndarray:
    """Stratified k-fold out-of-fold predictions; each fold's model is :func:`fit_classifier`
    on the other folds (hyper-parameters chosen without the test fold).

    With ``groups`` (the book of each sample) the folds never split a book between training
    and test: every book is seen in all four states, so a classifier could otherwise label a
    test sample by recognising the *book* among its training samples (each of them in another
    state) — a leak that drives an uninformative action's accuracy below chance.
    """
    y = np.asarray(y, dtype=object)
    pred = np.empty(len(y), dtype=object)
    g = None if groups is None else np.asarray(groups)
    for train, test in _folds(y, g, n_splits, seed).split(X, y, g):
        model = fit_classifier(clf, X[train], y[train], None if g is None else g[train], seed)
        pred[test] = model.predict(X[test])
    return pred


def confusion(y, pred, classes=CLASSES) -> list[list[int]]:
    """Confusion matrix over the four states (rows: true, columns: predicted)."""
    return confusion_matrix(y, pred, classes)


def _grasp_trial(scenario_yaml: str, state: str, seed_seq) -> dict:
    from diagrams.scenario import scenario_from_yaml
    from skills.book_grasp import run_trial
    from skills.sampling import draw_book

    draw = draw_book(np.random.default_rng(seed_seq))
    return run_trial(state, draw.params, (draw.dx, draw.dy, draw.dyaw_deg),
                     scenario_from_yaml(scenario_yaml))


def _collect(scenario_yaml: str, book: int, seed_seq, mode: str):
    # Workers get the scenario as YAML: Drake's config types do not pickle.
    from diagrams.scenario import scenario_from_yaml
    from skills.database import collect_book

    return collect_book(scenario_from_yaml(scenario_yaml), book, seed_seq, mode)


def run_sense_study(n_per_state: int | None, seed: int, workers: int, out: Path,
                    mode: str = "robot", grasp_per_state: int | None = None,
                    scenario=None, database: Path | None = None) -> dict:
    """The study; with ``database`` (a ``haptic_database.npz`` of an earlier study) the
    samples are read from it instead of simulated (re-analysis; ``n_per_state`` is then its
    number of books)."""
    from diagrams.scenario import load_scenario, scenario_to_yaml
    from estimation.discrimination import discrimination_score
    from estimation.records import rotation_errors, sensing_yaw_drift
    from skills.library import get_skill, skill_names

    scenario = scenario or load_scenario()
    scenario_yaml = scenario_to_yaml(scenario)
    out.mkdir(parents=True, exist_ok=True)
    loaded = load_database(database) if database is not None else None
    if loaded is not None:
        n_per_state = len({x.book for x in loaded[0]})
        robot_made = {x.prepared_by for x in loaded[0]} - {"supervisor"}
        mode = robot_made.pop() if robot_made else "supervisor"
    grasp_per_state = n_per_state if grasp_per_state is None else grasp_per_state
    root = np.random.SeedSequence(seed)
    book_seeds = root.spawn(n_per_state)
    grasp_seeds = root.spawn(len(STATES) * grasp_per_state)
    t0 = time.perf_counter()
    if loaded is None:
        results = run_tasks(_collect, [(scenario_yaml, i, ss, mode)
                                       for i, ss in enumerate(book_seeds)],
                            workers, "haptic database (books)")
        samples = [x for smp, _ in results for x in smp]
        preps = [x for _, pr in results for x in pr]
    else:
        samples, preps = loaded
    t_db = time.perf_counter() - t0
    sensing = {}
    profiles = {}
    for action in sorted({x.action for x in samples}):
        feats, clf = make_classifier(get_skill(action).probe_arms)
        rows = [x for x in samples if x.action == action and x.healthy and x.log]
        X = feats.transform([x.log for x in rows])
        y = np.array([x.label for x in rows], dtype=object)
        groups = np.array([x.book for x in rows])
        pred = cv_predictions(clf, X, y, n_splits=min(5, n_per_state), seed=seed,
                              groups=groups)
        acc = float(np.mean(pred == y))
        sensing[action] = {"cv_accuracy": acc, "confusion": confusion(y, pred),
                           "classes": CLASSES, "n_samples": len(rows),
                           "discrimination_score_alpha15": discrimination_score(acc, 4, 15.0),
                           "unhealthy_runs": sum(1 for x in samples
                                                 if x.action == action and not x.healthy)}
        profiles[action] = rows
    t_train = time.perf_counter() - t0 - t_db
    grasp = {}
    if grasp_per_state > 0 and "book_grasp" in skill_names():
        args = [(scenario_yaml, st, grasp_seeds[i * grasp_per_state + j])
                for i, st in enumerate(STATES) for j in range(grasp_per_state)]
        trials = run_tasks(_grasp_trial, args, workers, "book_grasp trials")
        grasp = {st: float(np.mean([t["success"] for t in trials if t["state"] == st]))
                 for st in STATES}
        (out / "grasp_trials.json").write_text(json.dumps(trials, indent=1))
    drift = sensing_yaw_drift(samples)
    rot = rotation_errors(preps)
    study = {
        "params": {"samples_per_state": n_per_state, "seed": seed, "workers": workers,
                   "mode": mode, "grasp_per_state": grasp_per_state,
                   "database": None if database is None else str(database),
                   "classifier_grid": PARAM_GRID},
        "sensing": sensing,
        "grasp_success_by_state": grasp,
        "rotation_error_deg": {
            "skill": "rotate_90", "n": int(rot.size),
            "mean_abs": float(np.mean(np.abs(rot))) if rot.size else None,
            "max_abs": float(np.max(np.abs(rot))) if rot.size else None,
            "within_15_deg": float(np.mean(np.abs(rot) <= 15)) if rot.size else None,
        },
        "sensing_yaw_drift_deg": {"max": float(drift.max()) if drift.size else None,
                                  "within_5_deg": float(np.mean(drift <= 5.0))
                                  if drift.size else None},
        "wall_seconds": {"database": round(t_db, 1), "training": round(t_train, 1),
                         "total": round(time.perf_counter() - t0, 1)},
    }
    (out / "study.json").write_text(json.dumps(study, indent=2))
    if loaded is None:
        save_database(out / "haptic_database.npz", samples, preps)
    plot_study(out, profiles, sensing)
    return study


def save_database(path: Path, samples, preps=()) -> None:
    """All samples in one npz (arrays) with a JSON index, and the rotations made; no pickle."""
    arrays, index = {}, []
    for i, x in enumerate(samples):
        for arm, d in x.log.items():
            for key, v in d.items():
                arrays[f"s{i}_{arm}_{key}"] = np.asarray(v, float)
        meta = {k: v for k, v in dc.asdict(x).items() if k != "log"}
        meta["arms"] = sorted(x.log)
        index.append(meta)
    arrays["index_json"] = np.frombuffer(json.dumps(index).encode(), dtype=np.uint8)
    arrays["preps_json"] = np.frombuffer(
        json.dumps([dc.asdict(p) for p in preps]).encode(), dtype=np.uint8)
    np.savez_compressed(path, **arrays)


def load_database(path: Path):
    """``(samples, preps)`` from :func:`save_database`'s npz (databases written before the
    rotations were stored give no preps; a sample's missing ``step`` is its label's index)."""
    from estimation.records import HapticSample, PrepRecord

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"haptic database not found: {path}")
    try:
        data = np.load(path, allow_pickle=False)
        index = json.loads(bytes(data["index_json"]).decode())
        preps = json.loads(bytes(data["preps_json"]).decode()) if "preps_json" in data else []
        samples = []
        for i, m in enumerate(index):
            log = {a: {k: data[f"s{i}_{a}_{k}"] for k in ("t", "F", "T", "P")
                       if f"s{i}_{a}_{k}" in data} for a in m.pop("arms")}
            m.setdefault("step", CLASSES.index(m["label"]))
            samples.append(HapticSample(log=log, **m))
        return samples, [PrepRecord(**p) for p in preps]
    except (KeyError, TypeError, ValueError, OSError) as e:
        raise ValueError(f"{path}: not a robotplay haptic database ({e})") from None


def plot_study(out: Path, profiles: dict, sensing: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from estimation.features import resample

    colors = dict(zip(CLASSES, ["tab:red", "tab:blue", "tab:green", "tab:orange"],
                      strict=True))
    for action, rows in profiles.items():
        arm = "right" if action != "press" else "left"
        fig, axes = plt.subplots(2, 3, figsize=(12, 6), sharex=True)
        for state in CLASSES:
            logs = [x.log[arm] for x in rows if x.label == state and len(x.log[arm]["t"]) > 1]
            if not logs:
                continue
            for r, key in enumerate(("F", "P")):
                series = np.array([resample(d["t"], np.asarray(d[key]), 60) for d in logs])
                mean = series.mean(axis=0)
                s = np.linspace(0, 1, 60)
                for j in range(3):
                    axes[r, j].plot(s, mean[:, j] * (1000 if key == "P" else 1),
                                    color=colors[state], label=state)
        for j, ax in enumerate(axes[0]):
            ax.set_title(f"F{'xyz'[j]} (N, sensor frame)")
        for j, ax in enumerate(axes[1]):
            ax.set_title(f"P{'xyz'[j]} (mm, object frame)")
            ax.set_xlabel("normalised time")
        axes[0, 0].legend()
        fig.suptitle(f"{action}: mean {arm}-arm profile per state "
                     f"(CV accuracy {sensing[action]['cv_accuracy']:.2f})")
        fig.tight_layout()
        fig.savefig(out / f"profiles_{action}.png", dpi=90)
        plt.close(fig)
    fig, axes = plt.subplots(1, len(sensing), figsize=(4 * len(sensing), 3.8))
    for ax, (action, res) in zip(np.atleast_1d(axes), sensing.items(), strict=True):
        m = np.array(res["confusion"])
        ax.imshow(m, cmap="Blues")
        for i in range(m.shape[0]):
            for j in range(m.shape[1]):
                ax.text(j, i, m[i, j], ha="center", va="center")
        ax.set_xticks(range(4), CLASSES, rotation=45)
        ax.set_yticks(range(4), CLASSES)
        ax.set_title(f"{action} (acc {res['cv_accuracy']:.2f})")
        ax.set_xlabel("predicted")
        ax.set_ylabel("true")
    fig.tight_layout()
    fig.savefig(out / "confusion.png", dpi=90)
    plt.close(fig)
