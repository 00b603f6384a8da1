"""The skill-recording tool: which runs it makes and the index it writes."""

import importlib.util
from pathlib import Path

TOOL = Path(__file__).resolve().parents[2] / "tools" / "record_skills.py"


def _tool():
    spec = importlib.util.spec_from_file_location("record_skills", TOOL)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_every_skill_of_a_task_is_recorded_and_the_complex_skill_also_fails_once():
    from tasks import load_task

    book = load_task("book_grasp")
    runs = _tool().runs(book)
    assert {n for n, _ in runs} == {*book.skills(), "weigh"}
    assert ("book_grasp", "binding") in runs and ("book_grasp", "open") in runs
    assert ("slide", "open") in runs and ("poke", "open") not in runs
    box = _tool().runs(load_task("box_place"))
    assert ("flip", "closed") in box and ("place_in_box", "open") in box
    assert ("place_in_box", "closed") in box and ("book_grasp", "open") not in box


def test_index_links_each_recording(tmp_path):
    rows = [{"skill": "book_grasp", "kind": "complex", "state": s, "sim_seconds": 32.0,
             "object_yaw_before_deg": 0.0, "object_yaw_after_deg": 1.0, "object_state_after": s,
             "reward_success": s == "binding", "healthy": True, "reason": "",
             "recording": str(tmp_path / f"book_grasp_{s}.html")} for s in ("binding", "open")]
    page = _tool().write_index(tmp_path, rows, seed=3).read_text()
    assert page.count("<tr>") == 3
    assert 'href="book_grasp_binding.html"' in page and 'href="book_grasp_open.html"' in page
    assert "success" in page and "failure" in page and "seed 3" in page
