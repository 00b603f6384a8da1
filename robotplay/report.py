"""A play session's report: ``summary.json``, ``ecm.json`` and the figures, read from its
experiment store (so a finished or stopped session can be reported again without running)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from learning.policy import dominant_sensing, learned_mapping, not_holding, success_curve

SUMMARY_KEYS = ("task", "rollouts_done", "success_last_20", "learned", "learned_at_rollout",
                "dominant_sensing", "learned_mapping", "sensing", "unhealthy_rollouts",
                "wall_seconds")


def success_by_state(states, successes, order, window: int = 20) -> dict:
    """Per true state (in ``order``): roll-outs and successes over the session and over
    its last ``window`` roll-outs (a state absent from the window has 0 there)."""
    pairs = list(zip(states, successes, strict=True))
    out = {}
    for state in order:
        all_ = [bool(k) for s, k in pairs if s == state]
        last = [bool(k) for s, k in pairs[-window:] if s == state]
        out[state] = {"rollouts": len(all_), "successes": sum(all_),
                      f"last_{window}": {"rollouts": len(last), "successes": sum(last)}}
    return out


def build_summary(task, cfg, store, session_seconds: float | None = None) -> dict:
    ecm = store.latest_ecm()
    rolls = store.rollouts()
    succ = [r.success for r in rolls]
    dom = dominant_sensing(ecm)
    wall = dict(store.get_meta("wall_seconds", {}) or {})
    wall_total = sum(v for k, v in wall.items() if k in ("database", "training", "rollouts"))
    probs = {s: {p: round(v, 4) for p, v in
                 ecm.probabilities(dom, s, holding=not_holding(ecm)).items()}
             for s in ecm.states(dom)}
    states = [r.measured_state for r in rolls]  # the experimenter's (evaluation only)
    perceived = [r for r in rolls if r.predicted_state is not None]
    failures: dict[str, int] = {}
    for r in rolls:
        if not r.healthy:
            key = r.failure_reason[:100]
            failures[key] = failures.get(key, 0) + 1
    return {
        "task": task.name,
        "complex_skill": task.complex_skill,
        "config": cfg.to_dict(),
        "rollouts_done": len(rolls),
        "success_last_20": float(np.mean(succ[-20:])) if succ else 0.0,
        "success_curve": [round(v, 4) for v in success_curve(succ, 20)],
        "successes": [int(s) for s in succ],
        "states": states,
        "success_by_state": success_by_state(states, succ, task.state_names),
        "learned": store.get_meta("learned_at") is not None,
        "learned_at_rollout": store.get_meta("learned_at"),
        "dominant_sensing": dom,
        "root_probabilities": {k: round(v, 6) for k, v in ecm.probabilities().items()},
        "learned_mapping": learned_mapping(ecm, dom),
        "mapping_probabilities": probs,
        "sensing": store.get_meta("scores", {}) or {},
        "preparatory_skills": list(ecm.preparatory_skills),
        "database": {"samples": len(store.sample_keys()), "books": len(store.done_books()),
                     "mode": cfg.db_mode,
                     # set when the database was copied from another session (--database-from)
                     "taken_from": store.get_meta("database_from")},
        "rollout_classification_accuracy": (
            float(np.mean([r.predicted_state == (r.sensed_state or r.measured_state)
                           for r in perceived]))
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
        **({"active": {"exploration_rollouts": sum(1 for r in rolls if r.exploration),
                       "exploration_skills": sum(len(r.exploration) for r in rolls),
                       "composites": [r.composite for r in rolls if r.composite]}}
           if cfg.agent != "ps" else {}),
    }


def write_report(task, cfg, store, out: Path, probe_arms,
                 session_seconds: float | None = None, page: bool = True) -> dict:
    """``summary.json``, ``ecm.json``, ``success.png``, ``ecm.png``, the database figures."""
    from robotplay.figures import plot_database, plot_ecm, plot_success, plot_success_by_state

    out.mkdir(parents=True, exist_ok=True)
    summary = build_summary(task, cfg, store, session_seconds)
    (out / "ecm.json").write_text(store.ecm_json() + "\n")
    if store.get_meta("active_agent") is not None:  # ECM + environment model + composites
        (out / "active_agent.json").write_text(json.dumps(store.get_meta("active_agent"),
                                                          indent=1) + "\n")
    plot_success(out / "success.png", summary["successes"], summary["success_curve"],
                 threshold=cfg.threshold, window=20, learned_at=summary["learned_at_rollout"],
                 title=f"{task.name}: success over roll-outs")
    plot_success_by_state(out / "success_by_state.png", summary["successes"],
                          summary["states"], task.state_names, window=10,
                          title=f"{task.name}: success per true state")
    plot_ecm(store.latest_ecm(), out / "ecm.png", task=task.name)
    figures = ["success.png", "success_by_state.png", "ecm.png"]
    figures += plot_database(out, store.samples(), store.load_classifiers(),
                             task.state_names, probe_arms)
    summary["figures"] = figures
    (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    if page:
        from robotplay.report_page import write_report_page

        write_report_page(out)
    return summary


def learning_lines(summary: dict, window: int = 10) -> list[str]:
    """What was learned, for a terminal: the outcome of every roll-out, the success curve
    over the last ``window``, and each state's learned preparation."""
    succ = summary["successes"]
    curve = success_curve(succ, window)
    lines = [f"roll-outs:   {''.join('+' if s else '.' for s in succ)}  (+ success, . failure)"]
    marks = [f"{curve[i]:.1f}" for i in range(window - 1, len(succ), window)]
    lines.append(f"success over the last {window}, every {window} roll-outs: "
                 f"{' '.join(marks) or '-'}; at the end "
                 f"{curve[-1] if curve else 0.0:.2f}")
    by_state = summary.get("success_by_state") or {}
    if by_state:
        lines.append("per state, successes / roll-outs over the session (over the last 20): "
                     + ", ".join(f"{s} {v['successes']}/{v['rollouts']} "
                                 f"({v['last_20']['successes']}/{v['last_20']['rollouts']})"
                                 for s, v in by_state.items()))
    lines.append(f"sensing:     {summary['dominant_sensing']} (the most probable first hop)")
    for state, prep in summary["learned_mapping"].items():
        p = summary["mapping_probabilities"][state].get(prep) if prep else None
        lines.append(f"  {state:>10} -> {prep or 'not learned yet'}"
                     + (f"  (p = {p:.2f})" if p is not None else ""))
    return lines


def print_summary(summary: dict, out: Path) -> None:
    print(json.dumps({k: summary[k] for k in SUMMARY_KEYS}, indent=1))
    print()
    print("\n".join(learning_lines(summary)))
    print(f"\nstore:      {out / 'experiment.sqlite'}")
    print(f"summary:    {out / 'summary.json'}")
    print(f"figures:    {', '.join(str(out / f) for f in summary.get('figures', []))}")
    rec = summary.get("recordings") or {}
    for k in ("first", "last"):
        if k in rec:
            print(f"recording:  {out / rec[k]['path']}  ({k} roll-out {rec[k]['rollout']}; "
                  f"open it in a browser)")
    print(f"report:     {out / 'report.html'}  (everything above on one page; open it in a "
          "browser)")
