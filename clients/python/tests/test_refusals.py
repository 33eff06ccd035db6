"""What the robot refuses, in the script's language: the code, the field, the numbers and the sentence."""

import pytest

import cablebot

BAD_PROGRAM = "abort { move to (1.8, 1.5, 1.0) } whne button red"


def test_a_target_under_the_floor_is_refused_with_its_numbers(robot):
    with pytest.raises(cablebot.Refused) as refused:
        robot.move_to(1.5, 1.5, -0.12)
    error = refused.value
    assert (error.code, error.field, error.status) == ("below_floor", "target", 422)
    assert error.numbers == {"z_m": -0.12, "floor_m": 0.0}
    assert str(error) == (
        "the target is -0.120 m high, below the floor at 0.000 m (code: below_floor, field: target)"
    )
    assert robot.state.motion is None


def test_the_same_refusal_in_french(robot_fr):
    with pytest.raises(cablebot.Refused) as refused:
        robot_fr.move_to(1.5, 1.5, -0.12)
    assert str(refused.value) == (
        "Refusé : la cible est à -0.120 m de haut, sous le sol à 0.000 m (code : below_floor, champ : target)"
    )
    assert refused.value.lang == "fr"


def test_a_program_that_does_not_compile_says_its_line_and_column(robot, robot_fr):
    with pytest.raises(cablebot.Refused) as refused:
        robot.run_program(BAD_PROGRAM)
    error = refused.value
    assert (error.code, error.field) == ("program_invalid", "source")
    assert error.diagnostics[0] == {"line": 1, "column": 35, "severity": "error", "code": "expected"}
    assert "line 1, column 35: expected “when”, found “whne”" in str(error)
    with pytest.raises(cablebot.Refused) as refuse:
        robot_fr.run_program(BAD_PROGRAM)
    assert "ligne 1, colonne 35 : “quand” attendu, trouvé “whne”" in str(refuse.value)
    assert robot.state.motion is None


def test_a_server_refusal_of_a_value_names_its_field(robot):
    # A number the package cannot check: the server's range (a half-turn of 0 is not a step).
    with pytest.raises(cablebot.Refused) as refused:
        robot._http.call("POST", "/api/coil/step", {"coil": "A", "turns": 0})
    assert refused.value.field == "turns" and refused.value.status == 400
