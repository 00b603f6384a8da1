"""Running a task's pipeline from the command line: the robot, the config, the store, the
session with its recordings and report (``robotplay play`` and ``robotplay sense-study``)."""

from __future__ import annotations

import functools
import json
import shutil
import time
from pathlib import Path

from robotplay.cli import UserError

# Flags that decide the results: with --resume they must match the stored config.
RESULT_FLAGS = {"samples_per_state": "samples_per_state", "seed": "seed", "mode": "db_mode",
                "alpha": "alpha", "threshold": "threshold", "window": "window",
                "stop_when_learned": "stop_when_learned", "batch": "batch", "agent": "agent"}
ROBOTS = ("sim", "fake")


def load_task_arg(name: str):
    """The task of ``--task NAME|FILE.yaml`` (UserError naming the problem)."""
    from tasks import TaskError, load_task

    try:
        return load_task(name)
    except TaskError as e:
        raise UserError(str(e)) from None


def make_factory(kind: str, task, fake_options: dict | None = None):
    """The robot of ``--robot sim|fake`` for ``task``."""
    if kind == "fake":
        from learning.fake_robot import FakeRobotFactory

        return FakeRobotFactory(task, **(fake_options or {}))
    if kind != "sim":
        raise UserError(f"--robot {kind!r}: one of {list(ROBOTS)}")
    from robotplay.sim_robot import SimRobotFactory

    return SimRobotFactory(task)


def read_config_file(path: str) -> dict:
    f = Path(path)
    if not f.is_file():
        raise UserError(f"--config {path}: file not found")
    import yaml

    try:
        doc = json.loads(f.read_text()) if f.suffix == ".json" else yaml.safe_load(f.read_text())
    except (ValueError, yaml.YAMLError) as e:
        raise UserError(f"--config {path}: cannot parse: {e}") from None
    if not isinstance(doc, dict):
        raise UserError(f"--config {path}: expected a mapping of PlayConfig fields")
    return doc


def resolve_config(args, task, store_config: dict | None):
    """PlayConfig from the task's defaults < --config < flags; on resume the stored one
    (flags that change results must agree with it, except a larger --rollouts)."""
    from learning.config import PlayConfig, PlayError

    flags = {field: getattr(args, flag) for flag, field in RESULT_FLAGS.items()
             if getattr(args, flag, None) is not None}
    try:
        if store_config is not None:
            cfg = PlayConfig.from_dict(store_config)
            clash = {k: (v, getattr(cfg, k)) for k, v in flags.items() if getattr(cfg, k) != v}
            if getattr(args, "config", None):
                clash["config"] = (args.config, "the stored config")
            if clash:
                raise UserError("--resume: these options differ from the stored run: " + ", ".join(
                    f"{k}={v!r} (stored {s!r})" for k, (v, s) in clash.items()))
            if args.rollouts is not None:
                cfg.rollouts = args.rollouts
            return cfg.validate()
        doc = read_config_file(args.config) if getattr(args, "config", None) else {}
        doc.pop("task", None)
        doc.update(getattr(args, "overrides", None) or {})  # e.g. the demo's settings
        doc.update(flags)
        if args.rollouts is not None:
            doc["rollouts"] = args.rollouts
        return PlayConfig.for_task(task, **doc)
    except PlayError as e:
        raise UserError(str(e)) from None


def check_database_source(src: str | Path, flag: str = "--database-from") -> None:
    """UserError unless ``src`` is a folder holding an experiment store."""
    from robotplay.store import FILENAME

    what = f"{flag}{'' if flag.endswith('=') else ' '}{src}"
    if not Path(src).is_dir():
        raise UserError(f"{what}: the folder does not exist")
    if not (Path(src) / FILENAME).is_file():
        raise UserError(f"{what}: holds no experiment store ({FILENAME} missing)")


def take_folder(out: Path) -> None:
    """Create ``out`` if needed and take its lock for this process (UserError if ``out``
    is a file or another process works in it; nothing is written then)."""
    from robotplay.folder_lock import FolderInUse, lock_folder

    if out.exists() and not out.is_dir():
        raise UserError(f"--out {out}: is a file, not a folder")
    if not out.exists():
        try:
            out.mkdir(parents=True)
        except OSError as e:
            raise UserError(f"--out {out}: cannot create the folder ({e.strerror})") from None
    try:
        lock_folder(out)
    except FolderInUse as e:
        raise UserError(str(e)) from None


def release_folder(out: Path) -> None:
    """Undo :func:`take_folder` for a folder it created: the lock, then the empty folder."""
    from robotplay.folder_lock import LOCKFILE, unlock_folder

    unlock_folder(out)
    (out / LOCKFILE).unlink(missing_ok=True)
    try:
        out.rmdir()
    except OSError:
        pass


def open_session(args, out: Path):
    """(task, config, factory, store) of a new session in ``out`` or, with ``--resume``,
    of the one stored there; ``--database-from DIR`` copies DIR's finished database."""
    from learning.session import check_skills
    from robotplay.store import FILENAME, ExperimentStore, StoreError

    if args.resume and args.database_from:
        raise UserError("--database-from starts a new session; it cannot be combined "
                        "with --resume (the resumed session keeps its database)")
    if args.resume:
        if not (out / FILENAME).is_file():
            raise UserError(f"--resume: {out} holds no experiment store ({FILENAME})")
        store = ExperimentStore.open(out)  # a damaged store is refused before the lock
        try:  # every check before the lock and the first write
            task = store.task()
            if args.task and args.task != task.name and \
                    load_task_arg(args.task).to_dict() != task.to_dict():
                raise UserError(f"--resume --task {args.task}: the stored session learns "
                                f"another task ({task.name!r}, as stored with it); leave "
                                f"--task out")
            robot = store.get_meta("robot")
            if robot != args.robot:
                raise UserError(f"--resume: the run used --robot {robot}")
            stored = store.config()
            cfg = resolve_config(args, task, stored)
            done = store.n_rollouts()
            if cfg.rollouts < done:
                raise UserError(f"--resume --rollouts {cfg.rollouts}: the store already "
                                f"holds {done} roll-outs")
            take_folder(out)
        except UserError:
            store.close()
            raise
        if cfg.rollouts != stored["rollouts"]:
            history = store.get_meta("history", []) or []
            history.append({"change": "rollouts", "from": stored["rollouts"],
                            "to": cfg.rollouts, "rollouts_done": done,
                            "at": time.strftime("%Y-%m-%dT%H:%M:%S")})
            store.set_meta("history", history)
            print(f"extending the session from {stored['rollouts']} to {cfg.rollouts} "
                  f"roll-outs ({done} done; recorded in the store's history)", flush=True)
        store.set_meta("config", cfg.to_dict())
        factory = make_factory(args.robot, task, store.get_meta("fake_options"))
    else:
        if (out / FILENAME).exists():
            raise UserError(f"{out} already holds a session: continue it with --resume, "
                            f"or choose another --out")
        task = load_task_arg(args.task or "book_grasp")
        cfg = resolve_config(args, task, None)
        fake = json.loads(getattr(args, "fake_options", None) or "{}")
        factory = make_factory(args.robot, task, fake)
        try:
            check_skills(task, cfg, factory.available_skills())  # before creating the store
        except ValueError as e:
            raise UserError(str(e)) from None
        if args.database_from:
            check_database_source(args.database_from)
        created = not out.exists()
        take_folder(out)
        if (out / FILENAME).exists():  # made by a process that finished in between
            raise UserError(f"{out} already holds a session: continue it with --resume, "
                            f"or choose another --out")
        store = ExperimentStore.create(out, cfg.to_dict(), task.to_dict())
        store.set_meta("robot", args.robot)
        store.set_meta("fake_options", fake)
        if args.database_from:
            try:  # a missing or mismatching source leaves no half-made store behind
                prov = store.copy_database(args.database_from)
            except StoreError:
                store.close()
                for p in out.glob(f"{FILENAME}*"):
                    p.unlink()
                if created:
                    release_folder(out)
                raise
            print(f"haptic database of {prov['books']} books taken from "
                  f"{args.database_from}", flush=True)
    return task, cfg, factory, store


def runner_for(ray: str | None):
    from robotplay.parallel import run_tasks

    return functools.partial(run_tasks, ray=ray) if ray else run_tasks


def play_session(task, cfg, factory, store, out: Path, *, workers: int = 1,
                 ray: str | None = None, progress: bool | None = None, record: bool = True,
                 stop_after: int | None = None, subskills: dict | None = None) -> dict:
    """Run/continue the session in ``store``; write the report and recordings into ``out``.
    ``subskills``: the learned grasps of a task that requires one (skill hierarchies)."""
    from learning.session import play
    from robotplay.report import write_report

    t0 = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    play(task, cfg, factory, store, runner=runner_for(ray), workers=workers,
         progress=progress, stop_after=stop_after, record_dir=str(out) if record else None,
         subskills=subskills)
    if record:
        make_recordings(task, cfg, factory, store, out, workers=workers, ray=ray,
                        progress=progress)
    return write_report(task, cfg, store, out, factory.probe_arms,
                        session_seconds=time.perf_counter() - t0)


def _replay_task(factory, task, cfg, rec, path):
    from learning.rollout import replay

    return replay(rec, factory, task, cfg, path)


def make_recordings(task, cfg, factory, store, out: Path, *, workers: int = 1,
                    ray: str | None = None, progress: bool | None = None) -> dict:
    """Recordings of the first and the last roll-out (``rollout_first.html``,
    ``rollout_last.html``). The session records them live; the missing ones (it stopped
    early, was resumed past them, or ran with --no-record) are made by replaying the stored
    roll-out (same world seed, same skills) in a world with MeshCat. Meta 'recordings'
    holds their file names (relative to ``out``)."""
    n = store.n_rollouts()
    if n == 0:
        return {}
    wanted = {"first": 0, "last": n - 1}
    have = store.get_meta("recordings", {}) or {}
    todo = [(k, i) for k, i in wanted.items()
            if not (k in have and have[k]["rollout"] == i
                    and (out / f"rollout_{k}.html").is_file())]
    if n == 1 and todo:
        todo = [("first", 0)]
    args = [(factory, task, cfg, store.rollout(i, with_logs=False),
             str(out / f"rollout_{k}.html")) for k, i in todo]
    results = runner_for(ray)(_replay_task, args, min(workers, len(args)) or 1, "recordings",
                              progress)
    for (k, _), res in zip(todo, results, strict=True):
        have[k] = dict(res, path=Path(res["path"]).name)
    if n == 1:
        shutil.copyfile(out / "rollout_first.html", out / "rollout_last.html")
        have["last"] = dict(have["first"], path="rollout_last.html")
    store.set_meta("recordings", have)
    return have
