"""Waiting for a motion: it is sent, then followed on the event stream until it ended and the robot is free.

The stream is opened before the command, so its end cannot be missed; Ctrl-C or a timeout stops the robot.
"""

import sys
import time
from typing import TYPE_CHECKING, Any, Dict, Iterator, Optional, Tuple

from .errors import CablebotError, Stopped, Timeout
from .events import Events
from .words import say

if TYPE_CHECKING:
    from .parts import RobotParts

# Beyond the planned duration, what a blocking call allows by default (the robot brakes, the lock is freed).
MARGIN_S = 10.0
# How often the state is read while the drives brake to rest.
POLL_S = 0.01


def run(robot: "RobotParts", path: str, body: Dict[str, Any], timeout: Optional[float]) -> Dict[str, Any]:
    """Sends the motion at `path`; returns the state once it ended where it was going."""
    try:
        with Events(robot._http) as events:
            stream = iter(events)
            # The first state: the stream now hears every event the command causes.
            next(stream)
            accepted = robot._http.call("POST", path, body)
            limit = timeout if timeout is not None else 2 * float(accepted.get("duration_s", 0)) + MARGIN_S
            return _until_ended(robot, stream, str(accepted.get("motion")), limit)
    except KeyboardInterrupt:
        raise interrupted(robot) from None


def _until_ended(robot: "RobotParts", stream: Iterator[Tuple[str, Any]], motion: str, limit: float) -> Dict[str, Any]:
    deadline = time.monotonic() + limit
    started = False
    ended: Optional[Dict[str, Any]] = None
    for name, data in stream:
        if time.monotonic() > deadline:
            raise _late(robot, motion, limit)
        if name == "motion":
            event = data.get("event")
            # A stop's event can come twice, and an earlier motion's late: only this motion's, after its start.
            if event == "motion_started" and data.get("motion") == motion:
                started = True
            elif started and event in ("motion_finished", "motion_stopped") and data.get("motion") == motion:
                ended = data
                break
    if ended is None:
        raise AssertionError("the event stream does not end")
    # The lock is freed once the braking drives stand still; the stream says so only at its next state (up to
    # 0.5 s at rest), the state itself at once.
    while True:
        state = robot._http.call("GET", "/api/state")
        holder = state.get("motion")
        # Free, or already someone else's next motion: this one is over either way.
        if (holder is None and not state.get("moving")) or holder not in (None, motion):
            break
        if time.monotonic() > deadline:
            raise _late(robot, motion, limit)
        time.sleep(POLL_S)
    if ended.get("event") == "motion_stopped":
        raise stopped(robot, ended.get("said"), str(ended.get("reason")))
    return dict(state)


def _late(robot: "RobotParts", motion: str, limit: float) -> Timeout:
    robot.stop()
    return Timeout(
        say(robot.lang, "timeout", what=motion, seconds=limit),
        code="timeout",
        numbers={"seconds": limit, "motion": motion},
        lang=robot.lang,
    )


def stopped(robot: "RobotParts", said: Any, reason: str) -> Stopped:
    """The Stopped exception for a `said` the server pushed, worded in the script's language."""
    from .errors import code_and_numbers

    code, numbers = code_and_numbers(said)
    return Stopped(robot.word(said, reason), code=code, numbers=numbers, lang=robot.lang)


def interrupted(robot: "RobotParts") -> KeyboardInterrupt:
    """Ctrl-C: the robot is stopped first, then the script ends as Ctrl-C ends it, saying so."""
    try:
        robot.stop()
        message = say(robot.lang, "interrupted")
    except CablebotError as failed:
        message = say(robot.lang, "interrupted_stop_failed", why=failed.sentence)
    print(message, file=sys.stderr)
    return KeyboardInterrupt(message)
