"""Headless Chromium, where it is installed: still frames of MeshCat recordings for the
report pages (and the browser tests). Nothing here is needed to run a session; without
Chromium a report simply has no still frames."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

# Offline and as root in a container: no sandbox, no GPU, no calls home.
FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
         "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage",
         "--no-first-run", "--disable-quic")


def find_chromium() -> str | None:
    """The Chromium executable on PATH, or None."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


def run_chromium(args: list[str], profile: Path, timeout: float = 60.0,
                 attempts: int = 3) -> subprocess.CompletedProcess:
    """Run headless Chromium with ``args``; retried on a hang (seen with MeshCat pages)."""
    exe = find_chromium()
    if exe is None:
        raise FileNotFoundError("chromium not installed (apt-get install chromium)")
    for attempt in range(attempts):
        try:
            return subprocess.run([exe, *FLAGS, f"--user-data-dir={profile}{attempt}", *args],
                                  capture_output=True, text=True, timeout=timeout, check=True)
        except subprocess.TimeoutExpired:
            if attempt == attempts - 1:
                raise
    raise AssertionError("unreachable")


def still_frame(page: Path, png: Path, size: tuple[int, int] = (800, 600)) -> bool:
    """A screenshot of ``page`` (a recording) to ``png``; False without Chromium or when
    Chromium fails (the report then links the recording without a picture)."""
    if find_chromium() is None:
        return False
    profile = png.parent / f".chromium-{png.stem}"
    try:
        run_chromium([f"--screenshot={png.resolve()}", f"--window-size={size[0]},{size[1]}",
                      page.resolve().as_uri()], profile)
    except (subprocess.SubprocessError, OSError):
        return False
    finally:  # the profiles of every attempt
        for p in profile.parent.glob(f"{profile.name}*"):
            shutil.rmtree(p, ignore_errors=True)
    return png.is_file() and png.stat().st_size > 0
