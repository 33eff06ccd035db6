"""What the robot's parts — a coil, the platform phone, a running program, the wait for a motion's end — use of
the robot that makes them: these few members, so that none of them imports `robot.py`, which imports them."""

from typing import Any, Dict, List, Optional, Protocol

from .http import Http
from .state import State


class RobotParts(Protocol):
    _http: Http

    @property
    def lang(self) -> str: ...

    @property
    def state(self) -> State: ...

    @property
    def lengths(self) -> Dict[str, Optional[float]]: ...

    def stop(self) -> List[Dict[str, Any]]: ...

    def word(self, said: Any, fallback: str) -> str: ...
