"""``robotplay skill``: one skill on a seeded random book; bad input is named."""

import json

from robotplay.cli import main


def test_skill_json(capsys):
    assert main(["skill", "--name", "poke", "--state", "open", "--seed", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["healthy"] and out["kind"] == "sensing"
    assert abs(((out["object_yaw_before_deg"] - 180) + 180) % 360 - 180) < 6  # ±5° pose noise
    assert out["object_state_after"] == "open"
    assert out["log_samples"]["right"] > 50


def test_skill_bad_names(capsys):
    assert main(["skill", "--name", "juggle"]) == 2
    assert "unknown skill 'juggle'" in capsys.readouterr().err
    assert main(["skill", "--name", "poke", "--state", "upside"]) == 2
    assert "unknown state 'upside'" in capsys.readouterr().err
    assert main(["skill", "--name", "poke", "--task", "no_such_task"]) == 2
    assert "unknown task 'no_such_task'" in capsys.readouterr().err
