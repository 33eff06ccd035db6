"""The live state and the robot's events, as they come."""

import math
import threading
import time

import cablebot


def test_watch_gives_the_live_state_for_some_seconds(robot):
    mover = threading.Thread(target=lambda: robot.move_by(0.1, 0, 0))
    started = time.monotonic()
    mover.start()
    states = list(robot.watch(seconds=1.0))
    assert 0.9 < time.monotonic() - started < 2.0
    mover.join()
    assert all(isinstance(s, cablebot.State) for s in states)
    moving = [s for s in states if s.moving]
    # 50 states a second while it moves.
    assert len(moving) >= 20, len(moving)
    xs = [s.position[0] for s in moving]
    assert xs == sorted(xs) and xs[-1] - xs[0] > 0.01


def test_on_calls_the_handler_for_a_bump_and_for_a_motion_event(robot):
    bumps, finished = [], []
    robot.on("bump", bumps.append)
    robot.on("motion_finished", finished.append)
    robot.simulate("bump")
    robot.move_by(0, 0, 0.05)
    deadline = time.monotonic() + 3
    while not (bumps and finished) and time.monotonic() < deadline:
        time.sleep(0.02)
    robot.off()
    assert bumps and bumps[0]["signal"] == "bump" and bumps[0]["magnitude_m_s2"] > 0
    assert finished and finished[0]["motion"].startswith("move")
    # After off, nothing more.
    count = len(bumps)
    robot.simulate("bump")
    time.sleep(0.3)
    assert len(bumps) == count
    assert math.dist(robot.position, (1.5, 1.5, 1.05)) < 1e-3
