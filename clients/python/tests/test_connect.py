"""Connecting: where the robot is, and what a script hears when there is no robot there."""

import http.server
import math
import socket
import threading

import pytest

import cablebot
from cablebot.words import system_language

HOME = (1.5, 1.5, 1.0)


def test_a_robot_at_rest_says_where_it_is_and_how_long_its_cables_are(robot):
    assert math.dist(robot.position, HOME) < 1e-3
    assert set(robot.lengths) == {"A", "B", "C", "D"}
    # Each cable from its coil at a height of 2 m to the platform at home: √(1.5² + 1.5² + 1²).
    for length in robot.lengths.values():
        assert length == pytest.approx(math.sqrt(1.5**2 + 1.5**2 + 1.0**2), abs=1e-3)
    assert robot.state.moving is False


def test_no_robot_at_the_address_is_unreachable_naming_the_address_and_what_was_tried():
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    # Nothing listens on that port once the probe is closed.
    with pytest.raises(cablebot.Unreachable) as refused:
        cablebot.connect(f"http://127.0.0.1:{port}", lang="en", timeout=2)
    message = str(refused.value)
    assert f"http://127.0.0.1:{port}" in message and "GET /api/robot" in message, message
    assert refused.value.numbers["url"] == f"http://127.0.0.1:{port}"
    with pytest.raises(cablebot.Unreachable, match="aucun robot ne répond"):
        cablebot.connect(f"127.0.0.1:{port}", lang="fr", timeout=2)


def test_a_web_server_that_is_not_a_robot_is_unreachable_saying_so(tmp_path):
    from server import _free_port

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *_):
            pass

    other = http.server.ThreadingHTTPServer(("127.0.0.1", _free_port()), Quiet)
    threading.Thread(target=other.serve_forever, daemon=True).start()
    try:
        with pytest.raises(cablebot.Unreachable) as refused:
            cablebot.connect(f"http://127.0.0.1:{other.server_port}", lang="en", timeout=2)
    finally:
        other.shutdown()
    assert refused.value.code == "not_cablebot" and "HTTP 404" in str(refused.value), str(refused.value)


def test_a_language_the_robot_does_not_speak_is_refused_naming_lang(sim):
    with pytest.raises(cablebot.BadArgument) as refused:
        cablebot.connect(sim.url, lang="de")
    assert refused.value.field == "lang"
    assert isinstance(refused.value, ValueError)


@pytest.mark.parametrize(
    "environment, expected",
    [({"LANG": "fr_FR.UTF-8"}, "fr"), ({"LANG": "en_GB.UTF-8"}, "en"), ({"LC_ALL": "fr_CA", "LANG": "en_US"}, "fr")],
)
def test_the_default_language_is_the_systems(monkeypatch, environment, expected):
    for variable in ("LC_ALL", "LC_MESSAGES", "LANG", "LANGUAGE"):
        monkeypatch.delenv(variable, raising=False)
    for variable, value in environment.items():
        monkeypatch.setenv(variable, value)
    assert system_language() == expected
