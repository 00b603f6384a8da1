"""The record of one benchmark run: ``run.json`` beside its result (the command, the commit
the code was at, the machine, the date, the wall time). ``tools/make_results.py`` reads it,
with the ``headline`` figures it lists, to write docs/results.md; a re-run keeps the
headline list of the run.json it replaces."""

from __future__ import annotations

import inspect
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"


def commit() -> str:
    """Short hash of HEAD, with ``(dirty)`` when tracked files differ from it."""
    def git(*args: str) -> str:
        return subprocess.run(["git", "-C", str(ROOT), *args], capture_output=True,
                              text=True, check=False).stdout.strip()

    head = git("rev-parse", "--short", "HEAD") or "unknown"
    return head + (" (dirty)" if git("status", "--porcelain", "--untracked-files=no") else "")


def machine() -> str:
    try:
        mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    except (ValueError, OSError, AttributeError):
        mem = float("nan")
    return (f"{os.cpu_count()} cores, {mem:.0f} GiB, {platform.system()} {platform.machine()}, "
            f"Python {platform.python_version()}")


def record_run(result: str | Path, wall_seconds: float, argv: list[str] | None = None) -> Path:
    """Write ``run.json`` in the folder of ``result`` (a file or a folder); its path."""
    result = Path(result)
    folder = result if result.is_dir() else result.parent
    path = folder / "run.json"
    old = json.loads(path.read_text()) if path.is_file() else {}
    script = Path(inspect.stack()[1].filename).resolve()  # the benchmark that calls this
    script = script.relative_to(ROOT) if script.is_relative_to(ROOT) else script.name
    args = sys.argv[1:] if argv is None else argv
    doc = {"benchmark": folder.name, "script": str(script),
           "command": " ".join(["python", str(script), *args]),
           "commit": commit(), "machine": machine(),
           "date": time.strftime("%Y-%m-%d"), "wall_seconds": round(wall_seconds, 1),
           "headline": old.get("headline", [])}
    path.write_text(json.dumps(doc, indent=1) + "\n")
    return path
