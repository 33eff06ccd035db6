"""The robot's answers as small objects: its state, and the server's inverse and forward kinematics."""

from typing import Any, Dict, List, Optional, Tuple

Point = Tuple[float, float, float]


def _point(value: Any) -> Optional[Point]:
    return None if value is None else (float(value[0]), float(value[1]), float(value[2]))


class State:
    """One state of the robot (`GET /api/state`, or an event of the stream).

    position: (x, y, z) from the cable lengths, or None; lengths: by coil; residual_mm: how far the four
    lengths disagree with one point; moving; motion: what holds the motion lock (None when free); raw: the JSON.
    """

    def __init__(self, raw: Dict[str, Any], coils: Tuple[str, ...]) -> None:
        self.raw = raw
        self.position = _point(raw.get("position"))
        lengths = raw.get("lengths") or [None] * len(coils)
        self.lengths: Dict[str, Optional[float]] = dict(zip(coils, lengths))
        self.residual_mm: Optional[float] = raw.get("residual_mm")
        self.moving = bool(raw.get("moving"))
        self.motion: Optional[str] = raw.get("motion")

    def __repr__(self) -> str:
        return f"State(position={self.position}, lengths={self.lengths}, moving={self.moving})"


class Inverse:
    """`robot.ik(point)`: lengths and steps by coil, reachable, and why not (in the script's language)."""

    def __init__(self, raw: Dict[str, Any], coils: Tuple[str, ...], reason: Optional[str]) -> None:
        self.raw = raw
        self.lengths: Dict[str, float] = dict(zip(coils, raw["lengths"]))
        self.steps: Dict[str, float] = dict(zip(coils, raw["steps"]))
        self.reachable = bool(raw["reachable"])
        self.reason = reason

    def __repr__(self) -> str:
        return f"Inverse(lengths={self.lengths}, reachable={self.reachable})"


class Forward:
    """`robot.fk(lengths)`: the point, the residual in mm, and any slack cable."""

    def __init__(self, raw: Dict[str, Any]) -> None:
        self.raw = raw
        position = _point(raw["position"])
        assert position is not None
        self.position: Point = position
        self.residual_mm = float(raw["residual_mm"])
        self.slack: List[str] = list(raw.get("slack") or [])

    def __repr__(self) -> str:
        return f"Forward(position={self.position}, residual_mm={self.residual_mm:.3f})"
