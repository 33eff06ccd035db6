"""Ctrl-C during move_to, the student's reflex: the robot stops, and the script says so."""

import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import cablebot

PACKAGE = Path(__file__).resolve().parents[1]
SCRIPT = """
import cablebot, sys
robot = cablebot.connect(sys.argv[1], lang=sys.argv[2])
robot.move_to(1.9, 1.2, 0.8)
print("arrived")
"""


def interrupt_a_move(url, lang):
    environment = dict(os.environ, PYTHONPATH=str(PACKAGE))
    # A command started in the background of a non-interactive shell (`make test &`, some CI runners) inherits
    # SIGINT ignored, and Python then installs no Ctrl-C handler: the script gets the default a terminal gives it.
    script = subprocess.Popen(
        [sys.executable, "-c", SCRIPT, url, lang],
        env=environment,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    watcher = cablebot.connect(url, lang="en")
    deadline = time.monotonic() + 10
    while watcher.state.motion is None:
        assert time.monotonic() < deadline, script.communicate()
        time.sleep(0.02)
    time.sleep(0.2)
    script.send_signal(signal.SIGINT)
    out, err = script.communicate(timeout=10)
    return script.returncode, out.decode(), err.decode(), watcher


def test_ctrl_c_during_move_to_stops_the_robot_and_says_so(robot, sim):
    code, out, err, watcher = interrupt_a_move(sim.url, "en")
    assert code != 0 and "arrived" not in out
    assert "Ctrl-C: the robot was stopped" in err, err
    assert "KeyboardInterrupt" in err
    time.sleep(0.3)
    state = watcher.state
    # It stopped where it was: at rest, far from the target.
    assert state.motion is None and not state.moving
    assert math.dist(state.position, (1.9, 1.2, 0.8)) > 0.05
    time.sleep(0.5)
    assert math.dist(watcher.position, state.position) < 1e-3


def test_ctrl_c_is_said_in_french(robot, sim):
    _, _, err, _ = interrupt_a_move(sim.url, "fr")
    assert "Ctrl-C : le robot a été arrêté" in err, err
