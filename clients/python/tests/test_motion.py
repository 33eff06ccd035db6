"""Moving: every blocking call returns once the platform arrived, and says why when it did not."""

import math
import threading
import time

import pytest

import cablebot

HALF_TURN_M = 0.035  # the seed robot's drum: half a turn is 3.5 cm of cable


def test_move_to_returns_when_the_platform_has_arrived(robot):
    arrived = robot.move_to(1.2, 1.5, 0.8)
    assert math.dist(arrived, (1.2, 1.5, 0.8)) < 1e-3
    state = robot.state
    assert state.moving is False and state.motion is None
    assert math.dist(state.position, (1.2, 1.5, 0.8)) < 1e-3
    # One point works as well as three numbers, and the robot is free for the next move at once.
    assert math.dist(robot.move_to((1.5, 1.4, 1.0)), (1.5, 1.4, 1.0)) < 1e-3


def test_move_by_adds_the_vector(robot):
    start = robot.position
    arrived = robot.move_by(0.1, 0, -0.05)
    assert math.dist(arrived, (start[0] + 0.1, start[1], start[2] - 0.05)) < 1e-3


def test_a_coil_winds_and_unwinds_by_drum_turns(robot):
    before = robot.lengths["B"]
    after = robot.coil("B").unwind(0.5)
    assert after == pytest.approx(before + HALF_TURN_M, abs=1e-4)
    assert robot.coil("B").wind(0.5) == pytest.approx(before, abs=1e-4)
    with pytest.raises(cablebot.BadArgument) as refused:
        robot.coil("E")
    assert refused.value.field == "coil" and "A, B, C, D" in str(refused.value)
    with pytest.raises(cablebot.BadArgument, match="turns"):
        robot.coil("A").wind(-1)


def test_a_saved_position_is_gone_back_to(robot):
    robot.move_to(1.3, 1.6, 0.9)
    robot.save_position("desk")
    assert math.dist(robot.positions()["desk"], (1.3, 1.6, 0.9)) < 1e-3
    robot.move_to(1.5, 1.5, 1.0)
    assert math.dist(robot.go("desk"), (1.3, 1.6, 0.9)) < 1e-3
    with pytest.raises(cablebot.Refused) as refused:
        robot.go("nowhere")
    assert (refused.value.code, refused.value.field, refused.value.status) == ("no_saved_position", "name", 404)
    assert "nowhere" in refused.value.sentence
    robot.delete_position("desk")
    assert "desk" not in robot.positions()


def test_stop_during_move_to_raises_stopped(robot):
    stopper = threading.Timer(0.5, robot.stop)
    stopper.start()
    with pytest.raises(cablebot.Stopped) as stopped:
        robot.move_to(1.9, 1.2, 0.8)
    stopper.join()
    assert stopped.value.code == "emergency_stop"
    assert str(stopped.value) == "emergency stop (code: emergency_stop)"
    # It stopped on the way, and is at rest.
    state = robot.state
    assert state.motion is None and math.dist(state.position, (1.9, 1.2, 0.8)) > 0.05


def test_stop_during_move_to_is_said_in_french(robot_fr):
    threading.Timer(0.5, robot_fr.stop).start()
    with pytest.raises(cablebot.Stopped) as stopped:
        robot_fr.move_to(1.9, 1.2, 0.8)
    assert str(stopped.value) == "Arrêté : arrêt d'urgence (code : emergency_stop)"


def test_a_move_while_another_runs_is_busy_naming_it(robot, sim):
    other = cablebot.connect(sim.url, lang="fr")
    mover = threading.Thread(target=lambda: other.move_to(1.9, 1.2, 0.8))
    mover.start()
    deadline = time.monotonic() + 5
    while robot.state.motion is None:
        assert time.monotonic() < deadline
        time.sleep(0.02)
    with pytest.raises(cablebot.Busy) as busy:
        robot.move_to(1.2, 1.2, 0.8)
    assert busy.value.code == "busy" and busy.value.moving == "move to (1.900, 1.200, 0.800)"
    assert busy.value.sentence.startswith("busy: move to (1.900, 1.200, 0.800) is running")
    with pytest.raises(cablebot.Busy) as occupe:
        other.move_by(0, 0, 0.1)
    assert str(occupe.value).startswith("occupé : « aller à (1.900, 1.200, 0.800) » est en cours"), str(occupe.value)
    mover.join()


def test_a_move_longer_than_its_timeout_stops_the_robot(robot):
    with pytest.raises(cablebot.Timeout) as late:
        robot.move_to(1.9, 1.2, 0.8, timeout=0.3)
    assert late.value.code == "timeout" and "the robot was stopped" in str(late.value)
    time.sleep(0.5)
    state = robot.state
    assert state.motion is None and math.dist(state.position, (1.9, 1.2, 0.8)) > 0.05


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda r: r.move_to("here", 1, 1), "target[0]"),
        (lambda r: r.move_to(1, 1, float("nan")), "target[2]"),
        (lambda r: r.move_to((1, 1)), "target"),
        (lambda r: r.move_by(0, True, 0), "delta[1]"),
    ],
)
def test_bad_arguments_are_refused_naming_the_field_before_anything_moves(robot, call, field):
    with pytest.raises(cablebot.BadArgument) as refused:
        call(robot)
    assert refused.value.field == field, str(refused.value)
    assert robot.state.motion is None


def test_a_coil_unplugged_during_a_move_stops_it_naming_the_coil(robot_fr):
    unplug = {"coil": "A", "fault": "detach"}
    threading.Timer(0.5, lambda: robot_fr._http.call("POST", "/api/sim/fault", unplug)).start()
    with pytest.raises(cablebot.Stopped) as stopped:
        robot_fr.move_to(1.9, 1.2, 0.8)
    assert (stopped.value.code, stopped.value.numbers["coil"]) == ("coil_fault", "A")
    assert str(stopped.value) == "Arrêté : bobine A : moteur non détecté (code : coil_fault)"
    # Until it is plugged back and zeroed, a move is refused naming the coil.
    with pytest.raises(cablebot.Refused) as refused:
        robot_fr.move_to(1.5, 1.5, 1.0)
    assert (refused.value.code, refused.value.field, refused.value.status) == ("coil_not_ready", "A", 409)
