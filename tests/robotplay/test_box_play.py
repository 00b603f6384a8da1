"""The box task through the one pipeline: fake-robot play learns closed -> flip with poke,
``execute`` runs the learned model, and the skill command reports the box's state."""

import json

import pytest

from robotplay.cli import main


@pytest.fixture(scope="module")
def box_model(tmp_path_factory):
    out = tmp_path_factory.mktemp("box") / "run"
    assert main(["play", "--robot", "fake", "--quiet", "--task", "box_place",
                 "--samples-per-state", "6", "--rollouts", "60", "--seed", "31",
                 "--out", str(out)]) == 0
    return out


def test_fake_box_play_learns_poke_and_flip(box_model):
    s = json.loads((box_model / "summary.json").read_text())
    assert s["task"] == "box_place" and s["complex_skill"] == "place_in_box"
    assert s["dominant_sensing"] == "poke"
    assert s["learned_mapping"]["closed"] == "flip"
    assert s["learned_mapping"]["open"] != "flip"  # flipping an open box tips it over
    assert s["success_last_20"] >= 0.8


def test_execute_the_box_model_from_closed(box_model, capsys):
    assert main(["execute", "--model", str(box_model), "--state", "closed", "--seed", "3",
                 "--greedy", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["sensing"] == "poke" and doc["predicted_state"] == "closed"
    assert doc["preparatory"] == "flip" and doc["success"]


def test_skill_command_refuses_an_unknown_box_state(capsys):
    assert main(["skill", "--name", "poke", "--task", "box_place", "--state", "ajar"]) != 0
    assert "unknown state 'ajar'" in capsys.readouterr().err
