"""robotplay report: the session page of a play session, a sense study and a hierarchy
(fake sessions made here, and the committed demo and hierarchy results), opened in headless
Chromium: every image decodes, every link resolves, no console error."""

from __future__ import annotations

import json
import re
import shutil
from html.parser import HTMLParser
from pathlib import Path

import pytest

from robotplay.browser import find_chromium, run_chromium
from robotplay.cli import main

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "benchmarks" / "results"
COMMITTED = [RESULTS / "demo", RESULTS / "hierarchy"]


@pytest.fixture(scope="module")
def sessions(tmp_path_factory):
    d = tmp_path_factory.mktemp("sessions")
    common = ["--robot", "fake", "--seed", "3", "--quiet", "--samples-per-state", "4"]
    assert main(["play", "--task", "book_grasp_nominal", *common, "--rollouts", "40",
                 "--out", str(d / "play")]) == 0
    assert main(["sense-study", *common, "--out", str(d / "sense")]) == 0
    return d


class _Refs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs: list[str] = []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for key in ("src", "href"):
            if a.get(key):
                self.refs.append(a[key])


def _refs(page: Path) -> list[str]:
    p = _Refs()
    p.feed(page.read_text())
    return p.refs


def test_play_page_reports_the_session(sessions):
    d = sessions / "play"
    page = d / "report.html"
    html = page.read_text()
    summary = json.loads((d / "summary.json").read_text())
    assert "<title>play session: book_grasp_nominal</title>" in html
    for state, prep in summary["learned_mapping"].items():
        assert re.search(rf"<td>{state}</td><td><b>{prep or 'not learned yet'}</b>", html)
    for state, v in summary["success_by_state"].items():  # per-state success, as recorded
        assert f"<td>{state}</td><td>{v['successes']} / {v['rollouts']}</td>" in html
        assert v["rollouts"] == summary["states"].count(state)
    assert sum(v["rollouts"] for v in summary["success_by_state"].values()) == 40
    refs = _refs(page)
    for name in ("success.png", "success_by_state.png", "ecm.png", "confusion.png",
                 "rollout_first.html", "rollout_last.html"):
        assert name in refs
    assert all((d / r).is_file() for r in refs), [r for r in refs if not (d / r).is_file()]


def test_report_command_rewrites_the_page_and_refuses_other_folders(sessions, tmp_path,
                                                                    capsys):
    d = sessions / "sense"
    (d / "report.html").unlink()
    assert main(["report", str(d), "--no-frames"]) == 0
    assert "sense study: book_grasp" in (d / "report.html").read_text()
    assert str(d / "report.html") in capsys.readouterr().out
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "no summary.json, study.json or hierarchy.json" in err
    assert not (tmp_path / "report.html").exists()


def test_committed_results_have_their_report_pages():
    for d in COMMITTED:
        page = d / "report.html"
        assert page.is_file(), f"{d}: run robotplay report {d.relative_to(ROOT)}"
        assert all((d / r).is_file() for r in _refs(page))


CHECK = """<script>
var errs=[];window.addEventListener('error',function(e){errs.push(String(e.message||
(e.target&&(e.target.src||e.target.href))))},true);
var ce=console.error;console.error=function(){errs.push(Array.from(arguments).join(' '));
ce.apply(console,arguments)};
window.addEventListener('load',function(){var imgs=Array.from(document.images);
var bad=imgs.filter(function(i){return !(i.complete&&i.naturalWidth>0)})
.map(function(i){return i.getAttribute('src')});var p=document.createElement('pre');
p.id='report-check';p.textContent=JSON.stringify({images:imgs.length,broken:bad,errors:errs});
document.body.appendChild(p)});
</script>"""


def _render(page: Path, tmp: Path) -> dict:
    """Open ``page`` in headless Chromium with a probe that lists the images that did not
    decode and every error the page raised; the probe's findings."""
    probe = page.with_name("_probe_" + page.name)
    probe.write_text(page.read_text().replace("<head>", "<head>" + CHECK, 1))
    try:
        out = run_chromium(["--enable-logging=stderr", "--v=0", "--dump-dom",
                            probe.as_uri()], tmp / "profile").stdout
    finally:
        probe.unlink()
    found = re.search(r'<pre id="report-check">(.*?)</pre>', out, re.S)
    assert found, "the page never finished loading"
    return json.loads(found.group(1).replace("&quot;", '"'))


@pytest.mark.browser
@pytest.mark.skipif(find_chromium() is None, reason="chromium not installed")
def test_pages_render_in_chromium(sessions, tmp_path):
    pages = [sessions / "play" / "report.html", sessions / "sense" / "report.html"]
    for d in COMMITTED:  # a copy: the probe is written beside the page
        shutil.copytree(d, tmp_path / d.name, ignore=shutil.ignore_patterns("*.sqlite"))
        pages += sorted((tmp_path / d.name).rglob("report.html"))
    assert len(pages) >= 4
    for page in pages:
        got = _render(page, tmp_path)
        assert got["images"] >= 1, page
        assert got["broken"] == [] and got["errors"] == [], (page, got)
        assert all((page.parent / r).is_file() for r in _refs(page)), page
    # the probe itself can fail: a missing image is reported
    bad = sessions / "play" / "bad.html"
    bad.write_text((sessions / "play" / "report.html").read_text()
                   .replace('src="ecm.png"', 'src="missing.png"'))
    got = _render(bad, tmp_path)
    assert got["broken"] == ["missing.png"]
