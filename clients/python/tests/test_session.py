"""A teacher's PIN: a script without it only watches; with it, it drives."""

import math

import pytest

import cablebot
from conftest import PIN, reset


def test_a_viewer_may_not_move_the_robot(pin_server):
    reset(pin_server.url, pin=PIN)
    viewer = cablebot.connect(pin_server.url, lang="en")
    assert viewer.session["role"] == "viewer"
    with pytest.raises(cablebot.NotAllowed) as refused:
        viewer.move_to(1.2, 1.5, 0.8)
    assert (refused.value.code, refused.value.status) == ("viewer", 403)
    # Watching and stopping are everyone's.
    assert viewer.position is not None
    assert viewer.stop() == []
    french = cablebot.connect(pin_server.url, lang="fr")
    with pytest.raises(cablebot.NotAllowed, match="^Non autorisé : "):
        french.move_by(0, 0, 0.1)


def test_the_teachers_pin_lets_the_script_drive(pin_server):
    teacher = reset(pin_server.url, pin=PIN)
    assert teacher.session["role"] == "teacher"
    assert math.dist(teacher.move_to(1.2, 1.5, 0.8), (1.2, 1.5, 0.8)) < 1e-3


def test_a_wrong_pin_is_not_allowed(pin_server):
    with pytest.raises(cablebot.NotAllowed) as refused:
        cablebot.connect(pin_server.url, lang="en", pin="0000")
    assert refused.value.code == "wrong_pin" and "attempts" in refused.value.sentence
