"""Every figure the project draws: a play session's success curve and ECM (the paper's
Fig. 4), the haptic profiles and confusion matrices of a database (sense study and play),
and the convergence study's curves and roll-outs to threshold (the paper's Fig. 5).

Figures are written with matplotlib's Agg canvas (no display needed).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from learning.policy import not_holding, success_curve

COLORS = ("tab:red", "tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown")


def _figure(width: float, height: float, nrows: int = 1, ncols: int = 1, **kw):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, **kw)
    return fig, axes


def plot_success(path: Path, successes: Sequence[int], curve: Sequence[float], *,
                 threshold: float, window: int, learned_at: int | None, title: str) -> None:
    """Each roll-out's outcome and the success rate over the last ``window``."""
    fig, ax = _figure(7, 3.5)
    succ = np.asarray(successes, float)
    if succ.size:
        x = np.arange(1, succ.size + 1)
        ax.plot(x, succ, "o", ms=3, color="0.6", label="roll-out (1 = success)")
        ax.plot(x, curve, color="tab:blue", label=f"success, last {window}")
        ax.axhline(threshold, color="tab:red", ls="--", lw=1, label="threshold")
        if learned_at is not None:
            ax.axvline(learned_at + 1, color="tab:green", lw=1, label="learned")
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel("roll-out")
    ax.set_ylabel("success")
    ax.set_title(title)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def plot_success_by_state(path: Path, successes: Sequence[int], states: Sequence[str],
                          order: Sequence[str], *, window: int, title: str) -> None:
    """Per true state: the success rate over that state's last ``window`` roll-outs,
    plotted at the roll-outs where the state came up (so a state that never succeeds
    shows, however well the others do)."""
    fig, ax = _figure(7, 3.5)
    states = list(states)
    for k, state in enumerate(order):
        idx = [i for i, s in enumerate(states) if s == state]
        if not idx:
            continue
        curve = success_curve([successes[i] for i in idx], window)
        ax.plot(np.asarray(idx) + 1, curve, ".-", ms=4, color=COLORS[k % len(COLORS)],
                label=f"{state} ({len(idx)} roll-outs)")
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel("roll-out")
    ax.set_ylabel(f"success, last {window} of the state")
    ax.set_title(title)
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def plot_ecm(ecm, path: Path, task: str | None = None) -> None:
    """The ECM drawn like the paper's Fig. 4: root, sensing clips, state clips,
    preparatory clips; edge width by hop probability. ``task`` names the session's task in
    the title (default: the complex skill's name)."""
    sensing = list(ecm.sensing_actions)
    preps = list(ecm.preparatory_skills)
    states = [(s, st) for s in sensing for st in ecm.states(s)]
    fig, ax = _figure(max(8, 0.9 * len(states)), 6)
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
            for p, prob in ecm.probabilities(s, st, holding=not_holding(ecm)).items():
                edge(("o", s, st), ("p", p), prob, "tab:orange", max(0.2, root[s]))

    def node(key, text, color):
        x, y = pos[key]
        ax.text(x, y, text, ha="center", va="center", fontsize=8, zorder=3,
                bbox={"boxstyle": "round", "fc": color, "ec": "0.3"})

    node("#", f"# {ecm.skill}", "white")
    for s in sensing:
        node(("s", s), f"{s}\np={root[s]:.2f}", "lightblue")
    for s, st in states:
        probs = ecm.probabilities(s, st, holding=not_holding(ecm))
        best = ecm.best_preparatory(s, st, holding=not_holding(ecm)) \
            if max(probs.values()) > min(probs.values()) \
            else "?"
        node(("o", s, st), f"{st}\n→{best}", "lightyellow")
    for p in preps:
        node(("p", p), p, "navajowhite")
    ax.set_xlim(-0.2, width + 0.2)
    ax.set_ylim(-0.5, 3.5)
    ax.axis("off")
    ax.set_title(f"learned ECM of {task or ecm.skill} after {len(ecm.history)} roll-outs "
                 f"(edge width = hop probability)")
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def plot_profiles(path: Path, action: str, samples: Sequence, states: Sequence[str],
                  arm: str, accuracy: float | None) -> None:
    """Mean force and position profile per state of one sensing action on ``arm``."""
    from estimation.features import resample

    fig, axes = _figure(12, 6, 2, 3, sharex=True)
    s = np.linspace(0, 1, 60)
    for k, state in enumerate(states):
        logs = [x.log[arm] for x in samples if x.label == state and arm in x.log
                and len(x.log[arm]["t"]) > 1]
        if not logs:
            continue
        for r, key in enumerate(("F", "P")):
            mean = np.mean([resample(d["t"], np.asarray(d[key]), 60) for d in logs], axis=0)
            for j in range(3):
                axes[r, j].plot(s, mean[:, j] * (1000 if key == "P" else 1),
                                color=COLORS[k % len(COLORS)], label=state)
    for j, ax in enumerate(axes[0]):
        ax.set_title(f"F{'xyz'[j]} (N, sensor frame)")
    for j, ax in enumerate(axes[1]):
        ax.set_title(f"P{'xyz'[j]} (mm, object frame)")
        ax.set_xlabel("normalised time")
    axes[0, 0].legend()
    acc = "" if accuracy is None else f" (CV accuracy {accuracy:.2f})"
    fig.suptitle(f"{action}: mean {arm}-arm profile per state{acc}")
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def plot_confusion(path: Path, results: dict[str, dict], states: Sequence[str]) -> None:
    """One confusion matrix per sensing action (``results[action]``: ``confusion``,
    ``cv_accuracy``); an action without cross-validation is shown empty."""
    fig, axes = _figure(4 * len(results), 3.8, 1, len(results))
    n = len(states)
    for ax, (action, res) in zip(np.atleast_1d(axes), results.items(), strict=True):
        m = np.array(res["confusion"]) if res["confusion"] else np.zeros((n, n), int)
        ax.imshow(m, cmap="Blues")
        for i in range(m.shape[0]):
            for j in range(m.shape[1]):
                ax.text(j, i, m[i, j] if res["confusion"] else "", ha="center", va="center")
        ax.set_xticks(range(n), states, rotation=45)
        ax.set_yticks(range(n), states)
        title = f"acc {res['cv_accuracy']:.2f}" if res["confusion"] else "no CV (too few books)"
        ax.set_title(f"{action} ({title})")
        ax.set_xlabel("predicted")
        ax.set_ylabel("true")
    fig.tight_layout()
    fig.savefig(path, dpi=90)


def plot_database(out: Path, samples: Sequence, trained: dict, states: Sequence[str],
                  probe_arms) -> list[str]:
    """Profiles of every sensing action and the confusion matrices; returns file names."""
    files = []
    for action, t in trained.items():
        rows = [x for x in samples if x.action == action and x.healthy and x.log]
        arm = tuple(probe_arms(action))[0]
        name = f"profiles_{action}.png"
        plot_profiles(out / name, action, rows, states, arm,
                      t.cv_accuracy if t.confusion else None)
        files.append(name)
    plot_confusion(out / "confusion.png",
                   {a: {"cv_accuracy": t.cv_accuracy, "confusion": t.confusion}
                    for a, t in trained.items()}, states)
    return files + ["confusion.png"]


_CONVERGENCE_COLOURS = ("C0", "C3", "C2", "C1", "C4", "C5")
_AGENT_STYLES = {"ps": "-", "active": "--", "active+compose": ":"}


def plot_convergence(params,
                     results,
                     out_dir: str | Path, *, prefix: str = "convergence") -> tuple[Path, Path]:
    """Fig. 5 of the paper, one line style per agent: (a) success curves (colour: N_p),
    (b) roll-outs to threshold versus N_p per agent with the "try every combination once"
    line N_s * N_o * N_p. Writes ``{prefix}_curves.png`` and ``{prefix}_rollouts.png`` and
    returns their paths."""
    from learning.convergence_report import group_by_agent

    by_agent = group_by_agent(results)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    several = len(by_agent) > 1
    fig, ax = _figure(7.2, 4.6)
    n_preps = sorted({r.n_prep for rs in by_agent.values() for r in rs})
    for agent, rs in by_agent.items():
        for r in rs:
            colour = _CONVERGENCE_COLOURS[n_preps.index(r.n_prep) % len(_CONVERGENCE_COLOURS)]
            label = f"$N_p$ = {r.n_prep}" + (f", {agent}" if several else "")
            ax.plot(np.arange(1, r.curve.size + 1), r.curve, _AGENT_STYLES.get(agent, "-"),
                    color=colour, lw=1.1, label=label)
    ax.axhline(params.threshold, color="k", ls=":", lw=0.8)
    ax.set(xlabel="roll-out", ylabel="average success", ylim=(0, 1.02),
           title=f"Success rate over {params.n_agents} agents ({params.reward_on} reward)")
    ax.legend(loc="lower right", fontsize="small", ncol=2 if several else 1)
    fig.tight_layout()
    path_a = out / f"{prefix}_curves.png"
    fig.savefig(path_a, dpi=120)

    fig, ax = _figure(6.4, 4.2)
    for agent, rs in by_agent.items():
        reached = [(r.n_prep, r.rollouts_to_threshold) for r in rs
                   if r.rollouts_to_threshold is not None]
        if reached:
            ax.plot(*zip(*reached, strict=True), "o" + _AGENT_STYLES.get(agent, "-"),
                    label=f"$N_r$ {agent}" if several else
                    f"$N_r$ (success >= {params.threshold})")
        missed = [r.n_prep for r in rs if r.rollouts_to_threshold is None]
        if missed:
            ax.plot(missed, [params.n_rollouts] * len(missed), "rx", ms=9,
                    label=f"not reached in {params.n_rollouts}"
                    + (f" ({agent})" if several else ""))
    n_p = np.array(n_preps)
    grid = np.linspace(n_p.min(), n_p.max(), 50) if n_p.size > 1 else n_p
    ax.plot(grid, params.n_sensing * params.n_states * grid, "k--", lw=1,
            label=r"$N_s N_o N_p$ (every combination once)")
    ax.set(xlabel="number of preparatory skills $N_p$", ylabel="roll-outs $N_r$",
           title=f"Roll-outs to reach {params.threshold} ({params.reward_on} reward)")
    ax.legend(loc="upper left", fontsize="small")
    fig.tight_layout()
    path_b = out / f"{prefix}_rollouts.png"
    fig.savefig(path_b, dpi=120)
    return path_a, path_b


def plot_hierarchy(doc: dict, path: Path) -> Path:
    """Fig. 6 of the paper: each goal above the grasps it may use; an edge's width is the
    probability (mean over the goal's perceptual states) that the goal chooses that grasp,
    each node labelled with its success over the last 20 roll-outs."""
    tasks = doc["tasks"]
    goals = [g for g in doc["goals"] if g in tasks]
    grasps = list(dict.fromkeys(g for t in goals for g in tasks[t].get("grasps", [])))
    fig, ax = _figure(max(5.0, 2.6 * max(len(goals), len(grasps))), 4.2)
    xs = {n: (i + 0.5) / max(len(row), 1) for row in (goals, grasps)
          for i, n in enumerate(row)}
    ys = {**dict.fromkeys(goals, 1.0), **dict.fromkeys(grasps, 0.0)}

    def label(name: str) -> str:
        t = tasks.get(name, {})
        if "skipped" in t:
            return f"{name}\n(not learned: skipped)"
        mark = "learned" if t.get("learned") else "not learned"
        return f"{name}\n{t.get('success_last_20', 0.0):.2f} over last 20, {mark}"

    for goal in goals:
        probs = tasks[goal].get("probabilities", {})
        for g in tasks[goal].get("grasps", []):
            skill = tasks.get(g, {}).get("complex_skill", g)
            p = float(np.mean([row.get(skill, 0.0) for row in probs.values()])) if probs \
                else 0.0
            ax.plot([xs[goal], xs[g]], [ys[goal], ys[g]], color="tab:orange",
                    lw=0.5 + 9.0 * p, alpha=0.3 + 0.7 * p, zorder=1)
            ax.text(0.7 * xs[goal] + 0.3 * xs[g], 0.7, f"{p:.2f}", ha="center", va="center",
                    fontsize=9, bbox={"fc": "white", "ec": "none", "alpha": 0.8})
    for n in [*goals, *grasps]:
        ax.text(xs[n], ys[n], label(n), ha="center", va="center", fontsize=9, zorder=2,
                bbox={"boxstyle": "round", "fc": "#e8f0fa" if n in goals else "#fdf0e0"})
    ax.set_xlim(-0.05, 1.05)
    ax.set_ylim(-0.35, 1.35)
    ax.axis("off")
    ax.set_title("placements (top) and the learned grasps they use", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return Path(path)
