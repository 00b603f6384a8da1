"""``robotplay play``: the playing pathway on the simulated robot (paper §IV-A).

Builds the haptic database, trains one MMR per sensing action, scores them, initialises
the ECM and learns the complex skill by roll-outs; everything goes to the experiment store
``DIR/experiment.sqlite`` as soon as it exists (``--resume`` continues a killed run). Then
writes ``DIR/summary.json``, ``DIR/ecm.json``, the figures (``success.png``, ``ecm.png``,
``profiles_<action>.png``, ``confusion.png``) and the MeshCat recordings of the first and
the last roll-out (``rollout_first.html``, ``rollout_last.html``).
"""

from __future__ import annotations

import argparse
import functools
import json
import sys
import time
from pathlib import Path

from robotplay.cli import UserError

# Flags that decide the results: with --resume they must match the stored config.
_RESULT_FLAGS = {"skill": "skill", "samples_per_state": "samples_per_state", "seed": "seed",
                 "mode": "db_mode", "alpha": "alpha", "threshold": "threshold",
                 "window": "window", "stop_when_learned": "stop_when_learned"}


def add_parser(sub) -> argparse.ArgumentParser:
    p = sub.add_parser(
        "play", help="learn a complex skill by playing (database, MMR, ECM roll-outs)",
        description="The playing pathway: haptic database, one MMR per sensing action, "
                    "discrimination scores, ECM, roll-outs; stored in DIR/experiment.sqlite.")
    p.add_argument("--skill", default=None, help="complex skill to learn (default book_grasp)")
    p.add_argument("--samples-per-state", type=int, default=None, metavar="N",
                   help="database samples per sensing action and state (paper: 50)")
    p.add_argument("--rollouts", type=int, default=None, metavar="R",
                   help="roll-outs (paper: 100)")
    p.add_argument("--seed", type=int, default=None, metavar="S")
    p.add_argument("--mode", choices=["robot", "supervisor"], default=None,
                   help="who prepares the database states: the robot's rotate_90 (default) "
                        "or a supervisor")
    p.add_argument("--alpha", type=float, default=None,
                   help="discrimination score alpha (default 15, the robot's)")
    p.add_argument("--threshold", type=float, default=None,
                   help="confidence: success rate over --window roll-outs (default 0.9)")
    p.add_argument("--window", type=int, default=None, help="confidence window (default 20)")
    p.add_argument("--stop-when-learned", action="store_true", default=None,
                   help="stop the roll-outs once the confidence threshold is reached")
    p.add_argument("--config", metavar="FILE", help="play config (YAML or JSON) with any "
                   "PlayConfig field (lambda, h_init, gamma, sensing, preparatory, ...)")
    p.add_argument("--workers", type=int, default=1, metavar="K",
                   help="parallel database books (local process pool)")
    p.add_argument("--ray", metavar="auto|local|ADDRESS", default=None,
                   help="run the parallel work on Ray (optional extra 'ray')")
    p.add_argument("--resume", action="store_true", help="continue the run stored in DIR")
    p.add_argument("--database-from", metavar="DIR", default=None,
                   help="start a new session with the haptic database of the session in DIR "
                        "(same samples per state, mode, sensing actions and states); training "
                        "and roll-outs run anew")
    p.add_argument("--no-record", action="store_true", help="skip the MeshCat recordings")
    p.add_argument("--robot", choices=["sim", "fake"], default="sim",
                   help="sim: the Drake station (default); fake: a physics-free stand-in "
                        "for trying the pathway quickly")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.add_argument("--fake-options", default=None, help=argparse.SUPPRESS)  # tests: JSON
    p.add_argument("--out", required=True, metavar="DIR")
    return p


def _read_config_file(path: str) -> dict:
    f = Path(path)
    if not f.is_file():
        raise UserError(f"--config {path}: file not found")
    text = f.read_text()
    try:
        if f.suffix == ".json":
            doc = json.loads(text)
        else:
            import yaml

            doc = yaml.safe_load(text)
    except Exception as e:  # noqa: BLE001 - any parse error is the user's to fix
        raise UserError(f"--config {path}: cannot parse: {e}") from None
    if not isinstance(doc, dict):
        raise UserError(f"--config {path}: expected a mapping of PlayConfig fields")
    return doc


def make_factory(kind: str, fake_options: dict | None = None):
    if kind == "fake":
        from learning.fake_robot import FakeRobotFactory

        return FakeRobotFactory(**(fake_options or {}))
    from robotplay.sim_robot import SimRobotFactory

    return SimRobotFactory()


def resolve_config(args, store_config: dict | None):
    """PlayConfig from defaults < --config < flags; on resume the stored one (flags that
    change results must agree with it, except a larger --rollouts)."""
    from learning.playing import PlayConfig, PlayError

    flags = {field: getattr(args, flag) for flag, field in _RESULT_FLAGS.items()
             if getattr(args, flag) is not None}
    try:
        if store_config is not None:
            cfg = PlayConfig.from_dict(store_config)
            clash = {k: (v, getattr(cfg, k)) for k, v in flags.items() if getattr(cfg, k) != v}
            if args.config:
                clash["config"] = (args.config, "the stored config")
            if clash:
                raise UserError("--resume: these options differ from the stored run: " + ", ".join(
                    f"{k}={v!r} (stored {s!r})" for k, (v, s) in clash.items()))
            if args.rollouts is not None:
                cfg.rollouts = args.rollouts
            return cfg.validate()
        doc = _read_config_file(args.config) if args.config else {}
        doc.update(flags)
        if args.rollouts is not None:
            doc["rollouts"] = args.rollouts
        return PlayConfig.from_dict(doc)
    except PlayError as e:
        raise UserError(str(e)) from None


def run(args) -> int:
    from learning.playing import PlayError
    from robotplay.parallel import RayUnavailable
    from robotplay.store import FILENAME, ExperimentStore, StoreError

    if not 1 <= args.workers <= 64:
        raise UserError(f"--workers {args.workers} not in [1, 64]")
    out = Path(args.out)
    try:
        if args.ray:
            from robotplay.parallel import init_ray

            init_ray(args.ray, args.workers)  # fail before creating the store
        if args.resume and args.database_from:
            raise UserError("--database-from starts a new session; it cannot be combined "
                            "with --resume (the resumed session keeps its database)")
        if args.resume:
            if not (out / FILENAME).is_file():
                raise UserError(f"--resume: {out} holds no experiment store ({FILENAME})")
            store = ExperimentStore.open(out)
            cfg = resolve_config(args, store.config())
            store.set_meta("config", cfg.to_dict())
        else:
            if (out / FILENAME).exists():
                raise UserError(f"{out} already holds a play session: continue it with "
                                f"--resume, or choose another --out")
            cfg = resolve_config(args, None)
            factory = make_factory(args.robot, json.loads(args.fake_options or "{}"))
            from learning.playing import check_skills

            check_skills(cfg, factory.available_skills())  # fail before creating the store
            store = ExperimentStore.create(out, cfg.to_dict())
            if args.database_from:
                try:  # a missing or mismatching source leaves no half-made store behind
                    prov = store.copy_database(args.database_from)
                except StoreError:
                    store.close()
                    (out / FILENAME).unlink()
                    raise
                print(f"play: haptic database of {prov['books']} books taken from "
                      f"{prov['path']}", flush=True)
            if args.fake_options:
                store.set_meta("fake_options", json.loads(args.fake_options))
        robot_kind = store.get_meta("robot", args.robot)
        if robot_kind != args.robot:
            raise UserError(f"--resume: the run used --robot {robot_kind}")
        store.set_meta("robot", args.robot)
        factory = make_factory(args.robot, store.get_meta("fake_options"))
        summary = play_session(cfg, factory, store, out, workers=args.workers, ray=args.ray,
                               progress=None if not args.quiet else False,
                               record=not args.no_record)
    except (PlayError, StoreError, RayUnavailable) as e:
        raise UserError(str(e)) from None
    finally:
        from robotplay.parallel import shutdown_ray

        shutdown_ray()
    print_summary(summary, out)
    return 0


def play_session(cfg, factory, store, out: Path, *, workers: int = 1, ray: str | None = None,
                 progress: bool | None = None, record: bool = True,
                 stop_after: int | None = None) -> dict:
    """Run/continue the session in ``store`` and write the outputs into ``out``."""
    from learning.playing import play
    from robotplay.parallel import run_tasks
    from robotplay.sense_study import cv_predictions, fit_classifier, make_classifier

    t0 = time.perf_counter()
    runner = functools.partial(run_tasks, ray=ray) if ray else run_tasks
    out.mkdir(parents=True, exist_ok=True)
    play(cfg, factory, store, make_classifier=make_classifier, cv_predictions=cv_predictions,
         fit_classifier=fit_classifier, runner=runner, workers=workers, progress=progress,
         stop_after=stop_after,
         record_dir=str(out) if record else None)
    if record:
        make_recordings(cfg, factory, store, out, workers=workers, ray=ray, progress=progress)
    summary = write_report(cfg, store, out, session_seconds=time.perf_counter() - t0)
    return summary


# ---- recordings -------------------------------------------------------------------------
def _replay_task(factory, cfg, rec, path):
    from learning.playing import replay

    return replay(rec, factory, cfg, path)


def make_recordings(cfg, factory, store, out: Path, *, workers: int = 1,
                    ray: str | None = None, progress: bool | None = None) -> dict:
    """Recordings of the first and the last roll-out. The session records them live
    when it runs them; the ones missing (the session stopped early, was resumed past them,
    or ran with --no-record before) are made by replaying the stored roll-out (same world
    seed, same skills) in a world with MeshCat. Kept in meta 'recordings'."""
    from robotplay.parallel import run_tasks

    n = store.n_rollouts()
    if n == 0:
        return {}
    wanted = {"first": 0, "last": n - 1}
    have = store.get_meta("recordings", {}) or {}
    todo = [(k, i) for k, i in wanted.items()
            if not (k in have and have[k]["rollout"] == i and (out / f"rollout_{k}.html")
                    .is_file())]
    if n == 1 and todo:
        todo = [("first", 0)]
    args = [(factory, cfg, store.rollout(i, with_logs=False), str(out / f"rollout_{k}.html"))
            for k, i in todo]
    results = run_tasks(_replay_task, args, min(workers, len(args)) or 1, "recordings",
                        progress, ray=ray)
    for (k, _), res in zip(todo, results, strict=True):
        have[k] = res
    if n == 1:
        import shutil

        shutil.copyfile(out / "rollout_first.html", out / "rollout_last.html")
        have["last"] = dict(have["first"], path=str(out / "rollout_last.html"))
    store.set_meta("recordings", have)
    return have


# ---- report -----------------------------------------------------------------------------
def build_summary(cfg, store, session_seconds: float | None = None) -> dict:
    import numpy as np

    from learning.playing import dominant_sensing, learned_mapping, success_curve

    ecm = store.latest_ecm()
    rolls = store.rollouts()
    succ = [r.success for r in rolls]
    dom = dominant_sensing(ecm)
    mapping = learned_mapping(ecm, dom)
    wall = dict(store.get_meta("wall_seconds", {}) or {})
    wall_total = sum(v for k, v in wall.items() if k in ("database", "training", "rollouts"))
    scores = store.get_meta("scores", {}) or {}
    probs = {s: {p: round(v, 4) for p, v in ecm.probabilities(dom, s).items()}
             for s in ecm.states(dom)}
    perceived = [r for r in rolls if r.predicted_state is not None]
    failures: dict[str, int] = {}
    for r in rolls:
        if not r.healthy:
            key = r.failure_reason[:100]
            failures[key] = failures.get(key, 0) + 1
    return {
        "skill": cfg.skill,
        "config": cfg.to_dict(),
        "rollouts_done": len(rolls),
        "success_last_20": float(np.mean(succ[-20:])) if succ else 0.0,
        "success_curve": [round(v, 4) for v in success_curve(succ, 20)],
        "successes": [int(s) for s in succ],
        "learned": store.get_meta("learned_at") is not None,
        "learned_at_rollout": store.get_meta("learned_at"),
        "dominant_sensing": dom,
        "root_probabilities": {k: round(v, 6) for k, v in ecm.probabilities().items()},
        "learned_mapping": mapping,
        "mapping_probabilities": probs,
        "sensing": scores,
        "preparatory_skills": list(ecm.preparatory_skills),
        "database": {"samples": len(store.sample_keys()), "books": len(store.done_books()),
                     "mode": cfg.db_mode,
                     # set when the database was copied from another session (--database-from)
                     "taken_from": store.get_meta("database_from")},
        "rollout_classification_accuracy": (
            float(np.mean([r.predicted_state == r.measured_state for r in perceived]))
            if perceived else None),
        "unhealthy_rollouts": sum(1 for r in rolls if not r.healthy),
        "unhealthy_reasons": failures,
        "wall_seconds": {**{k: round(v, 1) for k, v in wall.items()},
                         "total": round(wall_total, 1),
                         "per_rollout": round(wall.get("rollouts", 0.0) / len(rolls), 2)
                         if rolls else None,
                         **({"this_session": round(session_seconds, 1)}
                            if session_seconds is not None else {})},
        "recordings": store.get_meta("recordings", {}),
    }


def write_report(cfg, store, out: Path, session_seconds: float | None = None) -> dict:
    out.mkdir(parents=True, exist_ok=True)
    summary = build_summary(cfg, store, session_seconds)
    (out / "ecm.json").write_text(store.ecm_json() + "\n")
    figures = plot_report(cfg, store, out, summary)
    summary["figures"] = figures
    (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    return summary


def plot_report(cfg, store, out: Path, summary: dict) -> list[str]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from robotplay.sense_study import plot_study

    files = []
    # success over roll-outs
    succ = np.array(summary["successes"], float)
    fig, ax = plt.subplots(figsize=(7, 3.5))
    if succ.size:
        x = np.arange(1, succ.size + 1)
        ax.plot(x, succ, "o", ms=3, color="0.6", label="roll-out (1 = success)")
        ax.plot(x, summary["success_curve"], color="tab:blue", label="success, last 20")
        ax.axhline(cfg.threshold, color="tab:red", ls="--", lw=1, label="threshold")
        if summary["learned_at_rollout"] is not None:
            ax.axvline(summary["learned_at_rollout"] + 1, color="tab:green", lw=1,
                       label="learned")
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel("roll-out")
    ax.set_ylabel("success")
    ax.set_title(f"{cfg.skill}: success over roll-outs")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "success.png", dpi=100)
    plt.close(fig)
    files.append("success.png")
    plot_ecm(store.latest_ecm(), out / "ecm.png")
    files.append("ecm.png")
    # haptic profiles and confusion matrices of the database
    trained = store.load_classifiers()
    samples = store.samples()
    profiles = {a: [x for x in samples if x.action == a and x.healthy and x.log]
                for a in trained}
    sensing = {a: {"cv_accuracy": t.cv_accuracy, "confusion": t.confusion}
               for a, t in trained.items()}
    try:
        plot_study(out, profiles, sensing)
        files += [f"profiles_{a}.png" for a in trained] + ["confusion.png"]
    except (KeyError, ValueError, IndexError) as e:
        print(f"warning: haptic profile figures skipped ({e})", file=sys.stderr)
    return files


def plot_ecm(ecm, path: Path) -> None:
    """The ECM drawn like the paper's Fig. 4: root, sensing clips, state clips,
    preparatory clips; edge width by hop probability."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sensing = list(ecm.sensing_actions)
    preps = list(ecm.preparatory_skills)
    states = [(s, st) for s in sensing for st in ecm.states(s)]
    fig, ax = plt.subplots(figsize=(max(8, 0.9 * len(states)), 6))
    width = max(len(states), len(preps), 1)

    def spread(n, y):
        return [((i + 0.5) * width / n, y) for i in range(n)]

    pos = {"#": (width / 2, 3.0)}
    pos.update({("s", s): p for s, p in zip(sensing, spread(len(sensing), 2.0), strict=True)})
    pos.update({("o", s, st): p for (s, st), p in zip(states, spread(len(states), 1.0),
                                                         strict=True)})
    pos.update({("p", p): q for p, q in zip(preps, spread(len(preps), 0.0), strict=True)})

    def edge(a, b, prob, color, fade=1.0):
        (x0, y0), (x1, y1) = pos[a], pos[b]
        ax.plot([x0, x1], [y0, y1], color=color, lw=0.3 + 7.0 * prob,
                alpha=(0.25 + 0.75 * prob) * fade, zorder=1, solid_capstyle="round")

    root = ecm.probabilities()
    for s in sensing:
        edge("#", ("s", s), root[s], "tab:blue")
        for st in ecm.states(s):
            ax.plot(*zip(pos[("s", s)], pos[("o", s, st)], strict=True), color="0.5", lw=1,
                    ls=":", zorder=1)
            for p, prob in ecm.probabilities(s, st).items():
                edge(("o", s, st), ("p", p), prob, "tab:orange", max(0.2, root[s]))

    def node(key, text, color):
        x, y = pos[key]
        ax.text(x, y, text, ha="center", va="center", fontsize=8, zorder=3,
                bbox={"boxstyle": "round", "fc": color, "ec": "0.3"})

    node("#", f"# {ecm.skill}", "white")
    for s in sensing:
        node(("s", s), f"{s}\np={root[s]:.2f}", "lightblue")
    for s, st in states:
        probs = ecm.probabilities(s, st)
        best = ecm.best_preparatory(s, st) if max(probs.values()) > min(probs.values()) \
            else "?"
        node(("o", s, st), f"{st}\n→{best}", "lightyellow")
    for p in preps:
        node(("p", p), p, "navajowhite")
    ax.set_xlim(-0.2, width + 0.2)
    ax.set_ylim(-0.5, 3.5)
    ax.axis("off")
    ax.set_title(f"learned ECM of {ecm.skill} after {len(ecm.history)} roll-outs "
                 f"(edge width = hop probability)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def print_summary(summary: dict, out: Path) -> None:
    keys = ("skill", "rollouts_done", "success_last_20", "learned", "learned_at_rollout",
            "dominant_sensing", "learned_mapping", "sensing", "unhealthy_rollouts",
            "wall_seconds")
    print(json.dumps({k: summary[k] for k in keys}, indent=1))
    print(f"\nstore:      {out / 'experiment.sqlite'}")
    print(f"summary:    {out / 'summary.json'}")
    print(f"figures:    {', '.join(str(out / f) for f in summary.get('figures', []))}")
    rec = summary.get("recordings") or {}
    for k in ("first", "last"):
        if k in rec:
            print(f"recording:  {rec[k]['path']}  ({k} roll-out {rec[k]['rollout']}; open it "
                  f"in a browser)")

