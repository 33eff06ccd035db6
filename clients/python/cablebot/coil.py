"""One coil: its cable wound or unwound by drum turns."""

from typing import TYPE_CHECKING, Any, Dict, Optional

from . import motion
from .checks import positive

if TYPE_CHECKING:
    from .parts import RobotParts


class Coil:
    """`robot.coil("B")`: `wind(turns)` shortens its cable, `unwind(turns)` pays it out (0.5: half a turn)."""

    def __init__(self, robot: "RobotParts", name: str) -> None:
        self._robot = robot
        self.name = name

    def wind(self, turns: float = 0.5, *, timeout: Optional[float] = None) -> Optional[float]:
        """Winds `turns` drum turns; returns the cable's new length in metres."""
        return self._step(_turns(turns, self._robot.lang), timeout)

    def unwind(self, turns: float = 0.5, *, timeout: Optional[float] = None) -> Optional[float]:
        """Unwinds `turns` drum turns; returns the cable's new length in metres."""
        return self._step(-_turns(turns, self._robot.lang), timeout)

    def _step(self, turns: float, timeout: Optional[float]) -> Optional[float]:
        state = motion.run(self._robot, "/api/coil/step", {"coil": self.name, "turns": turns}, timeout)
        return self.length_in(state)

    def length_in(self, state: Dict[str, Any]) -> Optional[float]:
        for coil in state.get("coils", []):
            if coil.get("name") == self.name and coil.get("length") is not None:
                return float(coil["length"])
        return None

    @property
    def length(self) -> Optional[float]:
        """The cable's length now, in metres."""
        return self._robot.lengths[self.name]

    def __repr__(self) -> str:
        return f"<cablebot coil {self.name}>"


def _turns(turns: Any, lang: str) -> float:
    """A positive number of turns: which way is the method's name."""

    return positive("turns", turns, lang)
