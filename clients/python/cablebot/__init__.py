"""cablebot: drive a cable robot from Python (docs/API.md's JSON API and event stream, standard library only).

    import cablebot
    robot = cablebot.connect("http://192.168.1.23:8080")
    robot.move_to(1.2, 1.5, 0.8)
"""

from typing import Optional

from .errors import (
    BadArgument,
    Busy,
    CablebotError,
    NotAllowed,
    Refused,
    ServerError,
    Stopped,
    Timeout,
    Unreachable,
)
from .robot import Robot
from .state import Forward, Inverse, State
from .words import LANGUAGES, say, system_language

__version__ = "0.1.0"

__all__ = [
    "connect", "Robot", "State", "Inverse", "Forward", "CablebotError", "Refused", "Busy", "NotAllowed",
    "BadArgument", "Stopped", "Unreachable", "Timeout", "ServerError",
]

DEFAULT_URL = "http://localhost:8080"


def connect(
    url: str = DEFAULT_URL, *, lang: Optional[str] = None, pin: Optional[str] = None, timeout: float = 10.0
) -> Robot:
    """Connects to the robot at `url` (the simulator of `make run` by default).

    lang: "fr" or "en", the language of the robot's sentences (the system's by default); pin: the teacher's PIN
    when one is set; timeout: seconds any single request may take. Raises Unreachable when no robot answers.
    """
    chosen = system_language() if lang is None else lang
    if chosen not in LANGUAGES:
        fallback = system_language()
        raise BadArgument(
            say(fallback, "language", languages=", ".join(LANGUAGES), value=lang),
            code="invalid", field="lang", lang=fallback,
        )
    if "://" not in url:
        url = "http://" + url
    return Robot(url, chosen, pin, timeout)
