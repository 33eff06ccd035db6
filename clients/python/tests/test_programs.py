"""A reactive program: run, press its button, wait for its end."""

import math
import threading

import pytest

import cablebot

TOUR = "abort {\n  move to (1.8, 1.5, 1.0)\n  wait 30 s\n} when button red then {\n  move to (1.5, 1.5, 1.0)\n}"


def test_a_program_runs_its_button_aborts_it_and_it_ends(robot):
    run = robot.run_program(TOUR)
    assert run.running
    assert run.program["buttons"] == ["red"]
    run.press("red")
    ended = run.wait(timeout=30)
    assert ended["cause"] == "finished", ended
    assert math.dist(robot.position, (1.5, 1.5, 1.0)) < 1e-3
    with pytest.raises(cablebot.Refused):
        run.press("red")  # no program runs any more


def test_stop_ends_a_program_and_wait_says_so(robot):
    run = robot.run_program(TOUR)
    threading.Timer(0.3, robot.stop).start()
    with pytest.raises(cablebot.Stopped) as stopped:
        run.wait(timeout=30)
    assert stopped.value.code == "emergency_stop"


def test_a_button_the_program_does_not_have_is_refused(robot):
    run = robot.run_program(TOUR)
    with pytest.raises(cablebot.Refused) as refused:
        run.press("blue")
    assert refused.value.field == "button"
    run.abort()
    assert run.wait(timeout=10)["cause"] == "aborted"


def test_a_program_saved_as_steps_runs_by_its_name_and_a_refused_step_stops_it(robot):
    # What the Control page's step editor writes: one step a line.
    saved = robot._http.call("POST", "/api/programs/save", {"name": "down", "source": "move by (0, 0, 0.02)\nmove by (0, 0, -5)\n"})
    assert saved["name"] == "down"
    run = robot.run_saved_program("down")
    assert run.program["name"] == "down"
    with pytest.raises(cablebot.Stopped) as stopped:
        run.wait(timeout=30)
    assert run.program["ended"]["cause"] == "workspace", run.program
    assert "line 2" in str(stopped.value)
    with pytest.raises(cablebot.Refused) as refused:
        robot.run_saved_program("nowhere")
    assert refused.value.field == "name"
