"""The README: short, its links resolve, and every figure of its results table is on the
generated results page, in the section the row links to."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
RESULTS = (ROOT / "docs" / "results.md").read_text()


def _section(anchor: str) -> str:
    start = RESULTS.index(f'<a id="{anchor}"></a>')
    end = RESULTS.find('<a id="', start + 1)
    return RESULTS[start:end if end > 0 else None]


def test_readme_is_short_and_stands_alone():
    assert len(README.splitlines()) <= 200
    assert "/work/" not in README and "../shared" not in README and "DESIGN.md" not in README
    for target in re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", README):
        if not target.startswith("http"):
            assert (ROOT / target).exists(), target


def test_every_results_figure_is_on_the_results_page():
    table = README.split("## Results", 1)[1].split("\n## ", 1)[0]
    rows = [r for r in table.splitlines() if r.startswith("| ") and "](docs/results.md#" in r]
    assert len(rows) >= 8
    for row in rows:
        what, figure, link = [c.strip() for c in row.strip("|").split("|")]
        anchor = re.search(r"results\.md#([\w-]+)", link).group(1)
        values = [c.split("|")[2].strip() for c in _section(anchor).splitlines()
                  if c.startswith("| ") and c.count("|") >= 4]
        assert figure in values, (what, figure, anchor)
