"""The sense study: the task's pipeline without roll-outs (haptic database, one MMR per
sensing action with book-grouped nested cross-validation), plus the complex skill alone
from every state, and the experimenter's statistics of the robot's own state preparation
and of how much sensing disturbs the object. Everything is stored in the session's
experiment store; ``--database-from DIR`` re-analyses a finished database without
simulating it again.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np

from estimation.model_selection import PARAM_GRID
from estimation.records import rotation_errors, sensing_yaw_drift
from tasks.vocabulary import yaw_diff


def _trial_task(factory, task, state, seed):
    from learning.rollout import trial

    return trial(factory, task, state, seed)


def run_trials(task, factory, n_per_state: int, seed: int, runner, workers: int,
               progress=None) -> list[dict]:
    """``n_per_state`` complex-skill trials from every state (trial j of every state on
    the same object draw)."""
    from learning.config import trial_seed

    args = [(factory, task, st, trial_seed(seed, j))
            for st in task.state_names for j in range(n_per_state)]
    return runner(_trial_task, args, workers, f"{task.complex_skill} trials", progress)


def run_sense_study(task, cfg, factory, store, out: Path, *, trials_per_state: int,
                    workers: int = 1, ray: str | None = None,
                    progress: bool | None = None) -> dict:
    from learning.session import play
    from robotplay.figures import plot_database
    from robotplay.session import runner_for

    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    play(task, cfg, factory, store, runner=runner_for(ray), workers=workers,
         progress=progress)
    t_db = time.perf_counter() - t0
    trials = store.get_meta("trials")
    if trials is None or len(trials) != trials_per_state * len(task.states):
        trials = run_trials(task, factory, trials_per_state, cfg.seed, runner_for(ray),
                            workers, progress)
        store.set_meta("trials", trials)
    t_trials = time.perf_counter() - t0 - t_db
    trained = store.load_classifiers()
    samples = store.samples()
    sensing = {a: {"cv_accuracy": t.cv_accuracy, "confusion": t.confusion,
                   "classes": t.classes, "n_samples": t.n_samples, "folds": t.n_splits,
                   "discrimination_score": t.score, "alpha": t.alpha,
                   "mmr": {"sigma": t.clf.sigma, "C": t.clf.C},
                   "unhealthy_runs": sum(1 for x in samples
                                         if x.action == a and not x.healthy)}
               for a, t in trained.items()}
    drift = sensing_yaw_drift(samples)
    preps = store.preps()
    step = yaw_diff(task.states[0].yaw_deg, task.states[1].yaw_deg)
    rot = rotation_errors(preps, step)
    by_state = {st: float(np.mean([t["success"] for t in trials if t["state"] == st]))
                for st in task.state_names} if trials else {}
    wall = store.get_meta("wall_seconds", {}) or {}
    study = {
        "task": task.name,
        "params": {"samples_per_state": cfg.samples_per_state, "seed": cfg.seed,
                   "mode": cfg.db_mode, "trials_per_state": trials_per_state,
                   "database_from": store.get_meta("database_from"),
                   "classifier_grid": PARAM_GRID, "cv_folds": cfg.cv_folds},
        "sensing": sensing,
        "complex_skill": task.complex_skill,
        "success_by_state": by_state,
        "robot_preparation": {
            "skill": task.robot_preparation, "target_step_deg": step, "n": int(rot.size),
            "mean_abs_error_deg": float(np.mean(np.abs(rot))) if rot.size else None,
            "max_abs_error_deg": float(np.max(np.abs(rot))) if rot.size else None,
            "within_15_deg": float(np.mean(np.abs(rot) <= 15)) if rot.size else None},
        "sensing_yaw_drift_deg": {"max": float(drift.max()) if drift.size else None,
                                  "within_5_deg": float(np.mean(drift <= 5.0))
                                  if drift.size else None},
        "wall_seconds": {"database": round(wall.get("database", 0.0), 1),
                         "training": round(wall.get("training", 0.0), 1),
                         "trials_this_run": round(t_trials, 1)},
    }
    (out / "study.json").write_text(json.dumps(study, indent=2) + "\n")
    (out / "trials.json").write_text(json.dumps(trials, indent=1) + "\n")
    study["figures"] = plot_database(out, samples, trained, task.state_names,
                                     factory.probe_arms)
    from robotplay.report_page import write_report_page

    write_report_page(out)
    return study
