"""The haptic classifiers' accuracy under each MMR input normalisation, on stored databases.

No simulation: the sensing samples of the committed physical sessions are read from their
stores and every sensing action is scored by the same book-grouped nested cross-validation as
training (``estimation.model_selection.cv_predictions``, the inner grid
``PARAM_GRID``), once per ``normalize`` option of ``MMRClassifier`` ("sphere": each view's
rows on the unit sphere, the haptic pipeline's setting; "lift": scaled rows with a constant
appended, then on the unit sphere, the estimator's general default; "scale": standardised
only). Which one the haptic pipeline uses is decided from this table
(``estimation.model_selection.make_classifier``).

Run: .venv/bin/python benchmarks/haptic_normalisation.py [--store DIR ...] [--seed 0]
Writes benchmarks/results/haptic_normalisation/haptic_normalisation.json.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]
sys.path.insert(0, str(_HERE.parent))

from benchmarks.run_record import RESULTS, record_run  # noqa: E402

STORES = ["play_book_s10_r60_k2", "haptic_normalisation/inputs/drop_into_box",
          "play_box_s10_r40"]
OPTIONS = ("sphere", "lift", "scale")


def score(store_dir: Path, seed: int) -> dict:
    """Nested-CV accuracy per sensing action and normalisation for one stored database."""
    from sklearn.base import clone

    from estimation.model_selection import cv_predictions, make_classifier, n_group_splits
    from robotplay.store import ExperimentStore
    from skills.library import get_skill
    from tasks.task import task_from_dict

    with ExperimentStore.open(store_dir) as st:
        task = task_from_dict(st.get_meta("task"))
        samples = [x for x in st.samples() if x.healthy and x.log]
    out = {"task": task.name, "actions": {}}
    for action in task.sensing:
        rows = [x for x in samples if x.action == action]
        feats, clf = make_classifier(tuple(get_skill(action).probe_arms))
        X = feats.transform([x.log for x in rows])
        y = np.array([x.label for x in rows], dtype=object)
        books = np.array([x.book for x in rows])
        k = n_group_splits(y, books, 5)
        res = {"n_samples": len(rows), "books": int(len(set(books))), "folds": k}
        for option in OPTIONS:
            est = clone(clf).set_params(normalize=option)
            pred = cv_predictions(est, X, y, books, n_splits=k, seed=seed)
            res[option] = round(float(np.mean(pred == y)), 4)
        out["actions"][action] = res
        print(f"{store_dir.name:24s} {action:6s} " +
              " ".join(f"{o} {res[o]:.3f}" for o in OPTIONS), flush=True)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--store", action="append", help="a session folder (default: the "
                    "committed physical sessions under benchmarks/results)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out",
                    default=str(RESULTS / "haptic_normalisation" / "haptic_normalisation.json"))
    a = ap.parse_args(argv)
    stores = [Path(s) for s in a.store] if a.store else [RESULTS / s for s in STORES]
    t0 = time.perf_counter()
    doc = {"command": " ".join(sys.argv), "seed": a.seed, "options": list(OPTIONS),
           "sessions": {s.relative_to(RESULTS).as_posix() if s.is_relative_to(RESULTS)
                        else s.name: score(s, a.seed) for s in stores}}
    doc["wall_seconds"] = round(time.perf_counter() - t0, 1)
    Path(a.out).write_text(json.dumps(doc, indent=1) + "\n")
    record_run(a.out, doc["wall_seconds"], argv)
    print("->", a.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
