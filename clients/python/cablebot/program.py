"""A running reactive program (docs/REACTIVE.md): press its buttons, wait for its end, abort it."""

import time
from typing import TYPE_CHECKING, Any, Dict, Optional

from .errors import Timeout
from .words import say

if TYPE_CHECKING:
    from .parts import RobotParts

# How often `wait` looks at the program's state.
POLL_S = 0.05
# The ends that `wait` raises Stopped for: every `ended.cause` but finished and aborted.
STOPPED_BY = ("emergency_stop", "workspace", "tension_limit", "coil_fault", "invalid", "refused")


class Run:
    """`robot.run_program(source)`: `press("red")`, `wait()`, `abort()`, `pause()`, `resume()`."""

    def __init__(self, robot: "RobotParts", accepted: Dict[str, Any]) -> None:
        self._robot = robot
        self.accepted = accepted

    @property
    def program(self) -> Optional[Dict[str, Any]]:
        """The state's `program`: running, instant, buttons, active lines, how it ended."""
        return self._robot.state.raw.get("program")

    @property
    def running(self) -> bool:
        return bool((self.program or {}).get("running"))

    def press(self, button: str) -> Dict[str, Any]:
        """Presses one of the program's buttons (Refused for a button it does not have)."""
        return dict(self._robot._http.call("POST", "/api/programs/button", {"button": button}))

    def pause(self) -> None:
        self._robot._http.call("POST", "/api/programs/pause")

    def resume(self) -> None:
        self._robot._http.call("POST", "/api/programs/resume")

    def abort(self) -> None:
        self._robot._http.call("POST", "/api/programs/abort")

    def wait(self, timeout: float = 60.0) -> Dict[str, Any]:
        """Waits for the program's end; returns how it ended (`cause`: finished, aborted). Raises Stopped
        when STOP, a refused motion (workspace, tension_limit, invalid), a coil fault or the program's own
        error ended it, Timeout (the robot stopped) after `timeout` seconds."""
        from . import motion

        deadline = time.monotonic() + timeout
        try:
            while True:
                program = self._robot.state.raw.get("program") or {}
                ended = program.get("ended")
                if not program.get("running") and ended is not None and self._robot.state.motion is None:
                    if ended.get("cause") in STOPPED_BY:
                        raise motion.stopped(self._robot, ended.get("said"), str(ended.get("reason")))
                    return dict(ended)
                if time.monotonic() > deadline:
                    self._robot.stop()
                    raise Timeout(
                        say(self._robot.lang, "timeout", what="program", seconds=timeout),
                        code="timeout",
                        numbers={"seconds": timeout},
                        lang=self._robot.lang,
                    )
                time.sleep(POLL_S)
        except KeyboardInterrupt:
            raise motion.interrupted(self._robot) from None
