"""Learning a skill hierarchy (``robotplay hierarchy``): every task a goal needs, the grasps
first, one experiment store per task under one folder; the learned grasps join each goal's
ECM (``learning.hierarchy``). Writes ``DIR/hierarchy.json`` and ``DIR/hierarchy.png``."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from robotplay.cli import UserError


def plan(goals: list[str]) -> list:
    """The tasks to learn, each once, every goal after the grasp tasks it names."""
    from robotplay.session import load_task_arg

    order: dict[str, object] = {}
    for name in goals:
        goal = load_task_arg(name)
        if not goal.requires_grasp:
            raise UserError(f"--goal {goal.name}: it requires no grasp (learn it with "
                            f"'robotplay play --task {goal.name}')")
        for g in goal.grasps:
            sub = load_task_arg(g)
            if not sub.produces_grasp:
                raise UserError(f"task {goal.name}: grasp task {g!r} produces no grasp")
            if sub.world.object != goal.world.object:
                raise UserError(f"task {goal.name}: grasp task {g!r} handles a "
                                f"{sub.world.object}, not a {goal.world.object}")
            order.setdefault(sub.name, sub)
        order[goal.name] = goal
    return list(order.values())


def load_subskills(task, root: Path) -> dict:
    """The finished grasp sessions under ``root`` of ``task``'s grasp tasks, as sub-skills."""
    from learning.hierarchy import SubSkill
    from robotplay.model import load_model

    subs = {}
    for g in task.grasps:
        if (root / g / "experiment.sqlite").is_file():
            sub_task, _, ecm, trained, _ = load_model(root / g)
            subs[sub_task.complex_skill] = SubSkill(sub_task, ecm.to_dict(), trained)
    return subs


def goal_factory(kind: str, task, subskills: dict):
    """The robot for a goal: the fake one also plays its grasp tasks' fake models."""
    from robotplay.session import make_factory

    if kind == "fake":
        from learning.fake_robot import FakeRobotFactory

        return FakeRobotFactory(task, subtasks=tuple(s.task for s in subskills.values()))
    return make_factory(kind, task)


def _missing_skills(kind: str, task) -> list[str]:
    from learning.session import missing_skills
    from robotplay.session import make_factory

    return missing_skills(task, make_factory(kind, task).available_skills())


def _session_args(args, task, d: Path) -> argparse.Namespace:
    from robotplay.store import FILENAME

    resume = (d / FILENAME).is_file()
    source = (getattr(args, "database_sources", None) or {}).get(task.name)
    return argparse.Namespace(
        task=task.name, samples_per_state=args.samples_per_state, seed=args.seed,
        mode=None, rollouts=args.rollouts, alpha=None, threshold=None, window=None,
        batch=getattr(args, "batch", None), agent=None, stop_when_learned=None, config=None,
        overrides=None,
        resume=resume, database_from=None if resume else source, robot=args.robot,
        fake_options=None)


def _finished(cfg, store, d: Path) -> bool:
    """A finished session whose report exists: all its roll-outs done (or it stopped when
    learned)."""
    if not (d / "summary.json").is_file() or not store.has_training():
        return False
    done = store.n_rollouts()
    return done >= cfg.rollouts or (cfg.stop_when_learned
                                    and store.get_meta("learned_at") is not None)


def run_hierarchy(args) -> dict:
    """Learn every task of ``args.goal`` in order (resuming or reusing finished ones)."""
    from learning.config import PlayError
    from robotplay.session import check_database_source, open_session, play_session, take_folder

    out = Path(args.out)
    doc = {"goals": list(args.goal), "tasks": {}}
    tasks = plan(args.goal)
    sources = getattr(args, "database_sources", None) or {}
    unknown = set(sources) - {t.name for t in tasks}
    if unknown:
        raise PlayError(f"--database-from {sorted(unknown)}: not a task these goals learn "
                        f"({', '.join(t.name for t in tasks)})")
    for name, src in sources.items():  # before anything is trained
        check_database_source(src, f"--database-from {name}=")
    take_folder(out)
    for task in tasks:
        d = out / task.name
        subs = load_subskills(task, out) if task.requires_grasp else {}
        learned = [n for n, s in subs.items() if s.learned]
        if task.requires_grasp and not learned:
            doc["tasks"][task.name] = {"skipped": f"none of its grasps {task.grasps} has "
                                                  f"been learned"}
            continue
        missing = _missing_skills(args.robot, task)
        if missing:  # e.g. a grasp whose skill is not built: the goals use the others
            doc["tasks"][task.name] = {"skipped": f"skill(s) {missing} not in the skill "
                                                  f"library"}
            continue
        ns = _session_args(args, task, d)
        task, cfg, factory, store = open_session(ns, d)
        if _finished(cfg, store, d):  # reused as it is: no new report, no re-recording
            store.close()
            print(f"== {task.name}: finished, reused from {d}", flush=True)
            doc["tasks"][task.name] = task_entry(task, json.loads(
                (d / "summary.json").read_text()))
            continue
        if task.requires_grasp:
            factory = goal_factory(args.robot, task, subs)
        print(f"== {task.name}: {task.summary_line()}", flush=True)
        with store:
            summary = play_session(task, cfg, factory, store, d, workers=args.workers,
                                   progress=False if args.quiet else None,
                                   record=not args.no_record, subskills=subs or None)
        doc["tasks"][task.name] = task_entry(task, summary)
    (out / "hierarchy.json").write_text(json.dumps(doc, indent=1) + "\n")
    from robotplay.figures import plot_hierarchy

    plot_hierarchy(doc, out / "hierarchy.png")
    from robotplay.report_page import write_report_page

    write_report_page(out)
    return doc


def task_entry(task, summary: dict) -> dict:
    """What hierarchy.json keeps of one task's session."""
    return {"complex_skill": task.complex_skill, "requires_grasp": task.requires_grasp,
            "produces_grasp": task.produces_grasp,
            "grasps": list(task.grasps), "rollouts": summary["rollouts_done"],
            "success_last_20": summary["success_last_20"], "learned": summary["learned"],
            "dominant_sensing": summary["dominant_sensing"],
            "learned_mapping": summary["learned_mapping"],
            "probabilities": summary["mapping_probabilities"]}
