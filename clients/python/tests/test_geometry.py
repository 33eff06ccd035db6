"""The server's geometry, to compare with the class's own formula."""

import math

import pytest

import cablebot

COILS = {"A": (0, 0, 2), "B": (3, 0, 2), "C": (3, 3, 2), "D": (0, 3, 2)}


def test_the_anchors_are_where_the_coils_stand(robot):
    assert robot.anchors == COILS


def test_ik_is_pythagoras_in_three_dimensions(robot):
    point = (1.2, 1.5, 0.8)
    answer = robot.ik(point)
    assert answer.reachable and answer.reason is None
    for name, coil in COILS.items():
        assert answer.lengths[name] == pytest.approx(math.dist(point, coil), abs=1e-9)
    assert answer.steps["A"] > 0


def test_ik_of_a_point_out_of_reach_says_why_in_the_scripts_language(robot, robot_fr):
    assert robot.ik((1.5, 1.5, -1)).reachable is False
    assert robot.ik((1.5, 1.5, -1)).reason == "the target is -1.000 m high, below the floor at 0.000 m"
    assert robot_fr.ik((1.5, 1.5, -1)).reason == "la cible est à -1.000 m de haut, sous le sol à 0.000 m"


def test_fk_gives_the_point_back_from_the_lengths(robot):
    point = (1.2, 1.5, 0.8)
    lengths = {name: math.dist(point, coil) for name, coil in COILS.items()}
    answer = robot.fk(lengths)
    assert math.dist(answer.position, point) < 1e-6 and answer.residual_mm < 1e-3
    assert math.dist(robot.fk(list(lengths.values())).position, point) < 1e-6


def test_fk_refuses_lengths_that_are_not_one_per_coil(robot):
    with pytest.raises(cablebot.BadArgument) as refused:
        robot.fk([2.0, 2.0, 2.0])
    assert refused.value.field == "lengths"
    with pytest.raises(cablebot.BadArgument) as refused:
        robot.fk({"A": 2, "B": 2, "C": 2, "D": "long"})
    assert refused.value.field == "lengths[3]"
