"""MeshCat recording to a standalone HTML file, and a headless-browser look at it."""

import shutil
import subprocess

import numpy as np
import pytest

from diagrams.scenario import Scenario
from skills.phases import ArmTarget, Phase, Program


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    from pydrake.geometry import Meshcat

    from diagrams.recording import save_recording, start_recording
    from skills.world import World

    meshcat = Meshcat()
    world = World(Scenario(), meshcat=meshcat, settle=0.0)
    start_recording(world.station, meshcat)
    res = world.run(Program([Phase("reach", 1.0, {"left": ArmTarget([0.0, 0.1, 0.15])})]))
    assert res.healthy, res.reason
    path = save_recording(world.station, meshcat, tmp_path_factory.mktemp("rec") / "rec.html")
    return path


def test_html_is_standalone(recording):
    text = recording.read_text()
    assert len(text) > 100_000
    assert "<html" in text.lower() and "meshcat" in text.lower()
    assert "animation" in text.lower()
    # Offline: the viewer script is embedded, no remote <script src="http...">.
    assert 'src="http' not in text


def test_recording_opens_framed_on_the_workspace(recording):
    import base64
    import re

    commands = [base64.b64decode(m) for m in
                re.findall(r"data:application/octet-binary;base64,([A-Za-z0-9+/=]+)",
                           recording.read_text())]
    assert any(b"set_target" in c for c in commands)  # the camera looks at the table
    assert any(b"/Cameras/default/rotated/<object>" in c and b"position" in c
               for c in commands)


def test_recording_needs_a_visualizer():
    from diagrams.recording import start_recording
    from diagrams.station import make_station

    with pytest.raises(ValueError, match="without a meshcat visualizer"):
        start_recording(make_station(Scenario(arms=["left"])))


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.browser
@pytest.mark.skipif(CHROMIUM is None, reason="chromium not installed (apt-get install chromium)")
def test_browser_renders_recording(recording, tmp_path):
    from matplotlib.image import imread

    shot = tmp_path / "shot.png"
    cmd = [CHROMIUM, "--headless=new", "--no-sandbox", "--disable-gpu",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           "--disable-dev-shm-usage", "--no-first-run",
           f"--screenshot={shot}", "--window-size=800,600"]
    # No --virtual-time-budget: with it headless Chromium (156) often never returned from this
    # page (all 10 attempts of two test runs, 3 of 6 single tries); without it 6 of 6 rendered
    # the robot in 1-3 s. The attempts stay, in case it hangs anyway.
    for attempt in range(5):
        try:
            subprocess.run([*cmd, f"--user-data-dir={tmp_path / f'profile{attempt}'}",
                            recording.as_uri()], check=True, capture_output=True, timeout=60)
            break
        except subprocess.TimeoutExpired:
            if attempt == 4:
                raise
    img = imread(shot)[..., :3]
    # Not blank: many distinct colours and the orange arm links are visible.
    assert img.std() > 0.05
    orange = (img[..., 0] > 0.8) & (img[..., 1] > 0.3) & (img[..., 1] < 0.6) & (img[..., 2] < 0.2)
    assert orange.sum() > 500, "no robot (orange) pixels in the screenshot"
    assert len(np.unique((img * 15).astype(int).reshape(-1, 3), axis=0)) > 20
