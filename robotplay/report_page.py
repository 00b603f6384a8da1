"""A session's report page: ``DIR/report.html`` for a play session, a sense study or a
hierarchy, read from the files the session wrote (summary.json / study.json /
hierarchy.json and the figures beside them), so it can be made again at any time.

The page is plain HTML with its images and recordings beside it (relative links, no
script, no network): it opens offline in any browser. Still frames of the recordings are
taken with headless Chromium where it is installed (``robotplay.browser``).
"""

from __future__ import annotations

import json
from html import escape
from pathlib import Path

from robotplay.browser import still_frame

PAGE = "report.html"
CSS = """body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
h1{font-size:1.5em}h2{font-size:1.2em;border-bottom:1px solid #ccc;margin-top:1.6em}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:2px 8px;
text-align:left;font-size:.9em}th{background:#f4f4f4}img{max-width:100%;border:1px solid #eee}
.fig{display:inline-block;vertical-align:top;margin:4px}.bad{color:#b00}.ok{color:#070}
code{background:#f4f4f4;padding:0 3px}"""


class ReportError(Exception):
    """The folder is not a session this module can report."""


def session_kind(d: Path) -> str:
    """``hierarchy``, ``sense-study`` or ``play``, from the files the session wrote."""
    for name, kind in (("hierarchy.json", "hierarchy"), ("study.json", "sense-study"),
                       ("summary.json", "play")):
        if (d / name).is_file():
            return kind
    raise ReportError(f"{d}: no summary.json, study.json or hierarchy.json (not a finished "
                      "play, sense-study or hierarchy session; a stopped session writes its "
                      "summary when it is resumed and finishes)")


def refresh_play_summary(d: Path) -> bool:
    """Rebuild a play session's summary.json and figures from its experiment store with
    the present code (nothing is simulated); False when ``d`` has no store."""
    from learning.config import PlayConfig
    from robotplay.report import write_report
    from robotplay.session import make_factory
    from robotplay.store import FILENAME, ExperimentStore, StoreError

    if not (d / FILENAME).is_file():
        return False
    try:
        with ExperimentStore.open(d) as store:
            if store.n_rollouts() == 0:
                return False
            task = store.task()
            cfg = PlayConfig.from_dict(store.config())
            factory = make_factory(store.get_meta("robot") or "sim", task,
                                   store.get_meta("fake_options"))
            before = d / "summary.json"  # keeps the session's own wall time
            seconds = (json.loads(before.read_text()).get("wall_seconds") or {}).get(
                "this_session") if before.is_file() else None
            write_report(task, cfg, store, d, factory.probe_arms, seconds, page=False)
    except StoreError as e:
        raise ReportError(str(e)) from None
    return True


def write_report_page(d: str | Path, frames: bool = True) -> Path:
    """Write ``d/report.html`` (and of every task folder of a hierarchy); its path."""
    d = Path(d)
    if not d.is_dir():
        raise ReportError(f"{d}: no such folder")
    kind = session_kind(d)
    try:
        body = {"play": _play, "sense-study": _study, "hierarchy": _hierarchy}[kind](d, frames)
    except (json.JSONDecodeError, KeyError, TypeError) as e:
        raise ReportError(f"{d}: its {kind} files are damaged or of another version "
                          f"({type(e).__name__}: {e})") from None
    title = body[0]
    html = (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{escape(title)}</title><style>{CSS}</style></head>\n<body>\n"
            f"<h1>{escape(title)}</h1>\n" + "\n".join(body[1:]) + "\n</body></html>\n")
    path = d / PAGE
    path.write_text(html)
    return path


# -- pieces ---------------------------------------------------------------------------------
def _table(rows: list[list], header: list[str] | None = None) -> str:
    head = "<tr>" + "".join(f"<th>{escape(str(h))}</th>" for h in header) + "</tr>" \
        if header else ""
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>" for row in rows)
    return f"<table>{head}{body}</table>"


def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:.3g}" if abs(v) < 1000 else f"{v:.0f}"
    if isinstance(v, dict | list):
        return f"<code>{escape(json.dumps(v))}</code>"
    return escape(str(v))


def _kv(d: dict) -> str:
    return _table([[escape(str(k)), _fmt(v)] for k, v in d.items()])


def _figures(d: Path, names, caption: str = "") -> str:
    shown = [n for n in dict.fromkeys(names) if (d / n).is_file()]
    if not shown:
        return "<p>(no figures in this folder)</p>"
    return (f"<p>{escape(caption)}</p>" if caption else "") + "".join(
        f'<div class="fig"><img src="{escape(n)}" alt="{escape(n)}"></div>' for n in shown)


def _database_figures(d: Path) -> str:
    profiles = sorted(p.name for p in d.glob("profiles_*.png"))
    return _figures(d, ["confusion.png", *profiles],
                    "Confusion matrices of the cross-validated classifiers and the haptic "
                    "profiles of the database, per state.")


def _recording(d: Path, rel: str, label: str, frames: bool) -> str:
    """A link to the recording ``d/rel`` with its still frame (taken if missing)."""
    html = d / rel
    png = html.with_suffix(".png")
    if frames and not png.is_file():
        still_frame(html, png)
    frame = str(Path(rel).with_suffix(".png"))
    pic = (f'<br><a href="{escape(rel)}"><img src="{escape(frame)}" '
           f'alt="still frame of {escape(html.name)}" width="400"></a>'
           if png.is_file() else "")
    return f'<div class="fig"><a href="{escape(rel)}">{escape(label)}</a>{pic}</div>'


def _recordings(d: Path, recordings: dict, frames: bool) -> str:
    rows = [_recording(d, rec["path"], f"{which} roll-out ({rec['rollout']})", frames)
            for which in ("first", "last")
            if (rec := recordings.get(which)) and (d / rec["path"]).is_file()]
    if not rows:
        return "<p>(no recordings in this folder)</p>"
    return ("<p>Standalone MeshCat recordings: open them in a browser "
            "(Open Controls, Animation, play).</p>" + "".join(rows))


def _mapping(summary: dict) -> str:
    probs = summary.get("mapping_probabilities") or {}
    preps = list(dict.fromkeys(p for row in probs.values() for p in row))
    rows = []
    for state, best in (summary.get("learned_mapping") or {}).items():
        row = probs.get(state, {})
        rows.append([escape(state), f"<b>{escape(best or 'not learned yet')}</b>"]
                    + [f"{row[p]:.2f}" if p in row else "" for p in preps])
    return _table(rows, ["state", "learned preparation", *preps])


def _per_state(summary: dict) -> str:
    by_state = summary.get("success_by_state")
    if not by_state and summary.get("states"):  # older summaries: from the outcomes
        from robotplay.report import success_by_state

        by_state = success_by_state(summary["states"], summary["successes"],
                                    list(dict.fromkeys(summary["states"])))
    if not by_state:
        return "<p>(this summary does not record the state of each roll-out)</p>"
    rows = []
    for state, v in by_state.items():
        last = v["last_20"]
        cls = "ok" if last["rollouts"] and last["successes"] == last["rollouts"] else "bad"
        rows.append([escape(state), f"{v['successes']} / {v['rollouts']}",
                     f'<span class="{cls}">{last["successes"]} / {last["rollouts"]}</span>'])
    return ("<p>The experimenter's state of each roll-out (evaluation only; the learner "
            "never sees it).</p>"
            + _table(rows, ["true state", "successes / roll-outs", "over the last 20"]))


def _sensing_table(sensing: dict) -> str:
    rows = [[escape(a), _fmt(v.get("cv_accuracy")),
             _fmt(v.get("score", v.get("discrimination_score"))), _fmt(v.get("n_samples")),
             _fmt(v.get("mmr", ""))] for a, v in sensing.items()]
    return _table(rows, ["sensing action", "CV accuracy", "discrimination score", "samples",
                         "MMR"])


# -- pages ----------------------------------------------------------------------------------
def _play(d: Path, frames: bool) -> list[str]:
    s = json.loads((d / "summary.json").read_text())
    outcome = "".join("+" if k else "." for k in s["successes"])
    learned = (f"learned at roll-out {s['learned_at_rollout']}" if s.get("learned")
               else "not learned (confidence threshold not reached)")
    head = {"task": s["task"], "complex skill": s.get("complex_skill"),
            "roll-outs": s["rollouts_done"], "success over the last 20":
            s["success_last_20"], "learned": learned,
            "dominant sensing": s["dominant_sensing"],
            "database": s.get("database"), "unhealthy roll-outs":
            s.get("unhealthy_rollouts", 0)}
    parts = [f"play session: {s['task']}", _kv(head),
             f"<p>Outcomes (+ success, . failure): <code>{outcome}</code></p>",
             "<h2>Learned mapping</h2>",
             "<p>Each perceptual state of the dominant sensing action, its most probable "
             "preparatory skill and the probability of every preparation.</p>", _mapping(s),
             "<h2>Success</h2>", _per_state(s),
             _figures(d, ["success.png", "success_by_state.png"]),
             "<h2>Learned ECM</h2>", _figures(d, ["ecm.png"], "Drawn as the paper's Fig. 4: "
                                               "edge width is the hop probability."),
             "<h2>Sensing</h2>", _sensing_table(s.get("sensing") or {}), _database_figures(d),
             "<h2>Recordings</h2>", _recordings(d, s.get("recordings") or {}, frames),
             "<h2>Configuration</h2>", _kv(s.get("config") or {}),
             "<h2>Timings (wall seconds)</h2>", _kv(s.get("wall_seconds") or {})]
    if s.get("unhealthy_reasons"):
        parts += ["<h2>Failed runs</h2>", _kv(s["unhealthy_reasons"])]
    return parts


def _study(d: Path, frames: bool) -> list[str]:
    st = json.loads((d / "study.json").read_text())
    succ = st.get("success_by_state") or {}
    return [f"sense study: {st['task']}",
            _kv({"task": st["task"], "complex skill": st.get("complex_skill"),
                 **(st.get("params") or {})}),
            "<h2>Sensing</h2>", _sensing_table(st.get("sensing") or {}), _database_figures(d),
            "<h2>The complex skill alone, per state</h2>",
            _table([[escape(k), _fmt(v)] for k, v in succ.items()], ["state", "success"]),
            "<h2>Robot preparation</h2>", _kv(st.get("robot_preparation") or {}),
            "<h2>Timings (wall seconds)</h2>", _kv(st.get("wall_seconds") or {})]


def _hierarchy(d: Path, frames: bool) -> list[str]:
    doc = json.loads((d / "hierarchy.json").read_text())
    rows = []
    for name, t in doc["tasks"].items():
        sub = d / name
        link = escape(name)
        if (sub / "summary.json").is_file():
            write_report_page(sub, frames)
            link = f'<a href="{escape(name)}/{PAGE}">{escape(name)}</a>'
        if "skipped" in t:
            rows.append([link, "", "", f"skipped: {escape(t['skipped'])}", ""])
            continue
        rows.append([link, escape(", ".join(t.get("grasps", [])) or "-"),
                     _fmt(t["success_last_20"]), "learned" if t["learned"] else "not learned",
                     _fmt(t.get("learned_mapping"))])
    return [f"hierarchy: {' + '.join(doc['goals'])}",
            "<p>The grasps are learned first, each its own task; a learned grasp joins the "
            "ECM of every placement as a preparatory skill.</p>",
            _table(rows, ["task", "grasps it may use", "success over the last 20", "learned",
                          "learned mapping"]),
            "<h2>Hierarchy</h2>", _figures(d, ["hierarchy.png"], "Drawn as the paper's "
                                            "Fig. 6: edge width is the probability that the "
                                            "placement chooses that grasp."),
            *_extra_recordings(d, frames)]


def _extra_recordings(d: Path, frames: bool) -> list[str]:
    """Recordings kept in ``d/recordings/`` (e.g. ``robotplay execute --record``)."""
    pages = sorted((d / "recordings").glob("*.html"))
    if not pages:
        return []
    return ["<h2>Recordings</h2>",
            *(_recording(d, f"recordings/{h.name}", h.stem, frames) for h in pages)]
