"""A learned model: what ``robotplay execute`` and the hierarchies read from a play run's
experiment store (its task, config, ECM and classifiers), checked to belong together."""

from __future__ import annotations

from pathlib import Path

from robotplay.store import ExperimentStore, StoreError


def load_model(model_dir: str | Path):
    """(task, config, ecm, classifiers, robot kind) learned in a play run's store; a
    StoreError if it is not one, or if the stored task is not the one its ECM and
    classifiers were learned for (e.g. a swapped task)."""
    from learning.config import PlayConfig, PlayError

    try:
        with ExperimentStore.open(model_dir) as store:
            task = store.task()
            cfg = PlayConfig.from_dict(store.config())
            ecm = store.latest_ecm()
            trained = store.load_classifiers()
            robot = store.get_meta("robot", "sim")
    except PlayError as e:
        raise StoreError(str(e)) from None
    why = model_mismatch(task, ecm, trained)
    if why:
        raise StoreError(f"{model_dir}: the stored task {task.name!r} does not match the "
                         f"learned model: {why}")
    return task, cfg, ecm, trained, robot


def model_mismatch(task, ecm, trained) -> str | None:
    """Why a stored task cannot be the one its ECM and classifiers were learned for."""
    states = list(task.state_names)
    if ecm.skill != task.complex_skill:
        return f"the ECM is of complex skill {ecm.skill!r}, the task's is {task.complex_skill!r}"
    if sorted(ecm.sensing_actions) != sorted(task.sensing):
        return (f"the ECM senses with {list(ecm.sensing_actions)}, the task with "
                f"{list(task.sensing)}")
    for action in ecm.sensing_actions:
        if sorted(ecm.states(action)) != sorted(states):
            return f"the ECM's {action} states are {list(ecm.states(action))}, not {states}"
    for action, t in trained.items():
        if sorted(t.classes) != sorted(states):
            return f"the {action} classifier predicts {list(t.classes)}, not {states}"
    return None
