"""The phone on the platform: its recordings of measured and commanded acceleration (docs/PLATFORM_PHONE.md)."""

import csv
import io
import time
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Optional

from .checks import positive

if TYPE_CHECKING:
    from .parts import RobotParts

Row = Dict[str, float]


class Platform:
    """`robot.platform`: `record(seconds)` or `start()` … `stop()`, each row a dict of floats: `t_s`,
    `measured_x_m_s2` … `commanded_z_m_s2` (m/s², gravity removed)."""

    def __init__(self, robot: "RobotParts") -> None:
        self._robot = robot

    @property
    def hub(self) -> Dict[str, Any]:
        """The hub's state: the phone, its tilt, the last bumps and samples (`GET /api/platform`)."""
        return dict(self._robot._http.call("GET", "/api/platform"))

    def align(self, timeout: float = 30.0) -> Dict[str, Any]:
        """The align run (a motion of about 6 s: 5 cm along x and back, then y): finds how the phone lies on
        the platform, so that its samples come in the robot's axes. Returns the alignment (`yaw_deg`…)."""
        from .motion import interrupted

        try:
            return dict(self._robot._http.call("POST", "/api/platform/align", timeout=timeout))
        except KeyboardInterrupt:
            raise interrupted(self._robot) from None

    def start(self) -> None:
        """Starts a new recording (Refused with no phone on the platform)."""
        self._robot._http.call("POST", "/api/platform/record", {"on": True})

    def stop(self) -> List[Row]:
        """Ends the recording; returns its rows."""
        self._robot._http.call("POST", "/api/platform/record", {"on": False})
        return self.rows()

    def rows(self) -> List[Row]:
        """The last recording's rows."""
        text = self._robot._http.text("/api/platform/record.csv")
        return [{key: float(value) for key, value in row.items()} for row in csv.DictReader(io.StringIO(text))]

    def record(self, seconds: Optional[float] = None, during: Optional[Callable[[], Any]] = None) -> List[Row]:
        """Records for `seconds`, or while `during()` runs (e.g. `lambda: robot.move_by(0.1, 0, 0)`), or both
        (the seconds after it); Ctrl-C ends the recording too."""
        if seconds is not None:
            positive("seconds", seconds, self._robot.lang)
        self.start()
        try:
            if during is not None:
                during()
            if seconds is not None:
                time.sleep(seconds)
        finally:
            rows = self.stop()
        return rows
