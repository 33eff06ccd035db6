"""Fixtures: one simulated robot for the whole run (reset before each test), one with a teacher PIN."""

import sys
import time
from pathlib import Path
from typing import Iterator

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

import cablebot  # noqa: E402
from server import Server  # noqa: E402

PIN = "2468"
# Simulated time runs faster (the coils' drives), and the platform moves four times as fast as the seed
# robot's, so that a lesson's moves take seconds; a move across the room still lasts long enough to be stopped.
TIME_SCALE = "4"
FAST = """
[motion]
max_speed_m_s = 0.4
max_accel_m_s2 = 0.8
max_cable_speed_m_s = 0.4
max_cable_accel_m_s2 = 1.2
"""


@pytest.fixture(scope="session")
def sim() -> Iterator[Server]:
    server = Server(config=FAST, args=["--sim-time-scale", TIME_SCALE])
    yield server
    server.stop()


@pytest.fixture(scope="session")
def pin_server() -> Iterator[Server]:
    server = Server(config=f'teacher_pin = "{PIN}"\n{FAST}', args=["--sim-time-scale", TIME_SCALE])
    yield server
    server.stop()


@pytest.fixture(scope="session")
def phone_server() -> Iterator[Server]:
    """The simulator at the wall clock's pace and the seed's speeds: its virtual phone follows the platform
    only then (the align run, the phone lesson)."""
    server = Server()
    yield server
    server.stop()


@pytest.fixture
def phone_robot(phone_server: Server) -> Iterator[cablebot.Robot]:
    robot = reset(phone_server.url)
    yield robot
    robot.close()


def reset(url: str, **connect: object) -> cablebot.Robot:
    """A robot at home, at rest, every coil zeroed, nothing running."""
    robot = cablebot.connect(url, lang="en", **connect)  # type: ignore[arg-type]
    robot.stop()
    at_rest(robot)
    robot.reset_simulator()
    # The reset holds the motion lock a moment after it answered.
    at_rest(robot)
    return robot


def at_rest(robot: cablebot.Robot) -> None:
    deadline = time.monotonic() + 10
    while robot.state.motion is not None:
        assert time.monotonic() < deadline, "the robot did not come to rest"
        time.sleep(0.02)


@pytest.fixture
def robot(sim: Server) -> Iterator[cablebot.Robot]:
    robot = reset(sim.url)
    yield robot
    robot.close()


@pytest.fixture
def robot_fr(sim: Server) -> Iterator[cablebot.Robot]:
    reset(sim.url)
    robot = cablebot.connect(sim.url, lang="fr")
    yield robot
    robot.close()
