"""The robot as a student's script sees it: where it is, moving it, its coils, its saved positions, its geometry."""

import time
from typing import Any, Callable, Dict, Iterator, List, Optional, Sequence, Tuple, Union

from . import motion
from .checks import number, positive
from .coil import Coil
from .errors import BadArgument, Refused
from .events import Events
from .http import Http
from .listener import Listener
from .platform import Platform
from .program import Run
from .state import Forward, Inverse, State
from .words import say

Point = Tuple[float, float, float]


class Robot:
    """A connection to one robot (make it with `cablebot.connect`)."""

    def __init__(self, url: str, lang: str, pin: Optional[str], timeout: float) -> None:
        self._http = Http(url, lang, timeout)
        # The first call checks that a robot answers there, and learns its coils' names (A, B, C, D…).
        robot = self._http.call("GET", "/api/robot")
        anchors = robot.get("robot", {}).get("coils") if isinstance(robot, dict) else None
        if not isinstance(anchors, list):
            raise self._http._not_cablebot("GET /api/robot", 200)
        self.coils: Tuple[str, ...] = tuple(chr(ord("A") + i) for i in range(len(anchors)))
        self.platform = Platform(self)
        self._listener: Optional[Listener] = None
        if pin is not None:
            self.unlock(pin)

    @property
    def anchors(self) -> Dict[str, Point]:
        """Where each coil's cable leaves it, (x, y, z) in metres, as the robot is set up now."""
        coils = self._http.call("GET", "/api/robot")["robot"]["coils"]
        return {name: (float(x), float(y), float(z)) for name, (x, y, z) in zip(self.coils, coils)}

    @property
    def url(self) -> str:
        return self._http.url

    @property
    def lang(self) -> str:
        return self._http.lang

    def __repr__(self) -> str:
        return f"<cablebot.Robot at {self.url}>"

    # Where it is.

    @property
    def state(self) -> State:
        """Everything the robot says about itself now (`GET /api/state`)."""
        return State(self._http.call("GET", "/api/state"), self.coils)

    @property
    def position(self) -> Optional[Point]:
        """(x, y, z) in metres, computed from the four cable lengths; None while a coil is not zeroed."""
        return self.state.position

    @property
    def lengths(self) -> Dict[str, Optional[float]]:
        """Each cable's length in metres, by coil: `{'A': 2.345, …}`."""
        return self.state.lengths

    def watch(self, seconds: Optional[float] = None) -> Iterator[State]:
        """The live state as it comes (50 times a second while it moves, twice a second at rest), for
        `seconds` (forever if None)."""
        if seconds is not None:
            positive("seconds", seconds, self.lang)
        end = None if seconds is None else time.monotonic() + seconds
        with Events(self._http) as events:
            for name, data in events:
                if end is not None and time.monotonic() >= end:
                    return
                if name == "state":
                    yield State(data, self.coils)

    def on(self, what: str, handler: Callable[[Dict[str, Any]], Any]) -> None:
        """Calls `handler(event)` for each event named `what`, on a thread of its own: a platform phone's
        signal (`bump`, `tilt_entered`, `shake_started`…), a motion event (`motion_started`, `motion_finished`,
        `motion_stopped`, `program_instant`…) or `state`. `robot.off()` ends them all."""
        if not isinstance(what, str) or not what:
            raise BadArgument(
                say(self.lang, "not_a_name", field="what", value=what), code="invalid", field="what", lang=self.lang
            )
        if self._listener is None or not self._listener.alive:
            self._listener = Listener(self._http)
        self._listener.add(what, handler)

    def off(self) -> None:
        """Forgets every handler given to `on`."""
        if self._listener is not None:
            self._listener.close()
            self._listener = None

    # Moving it.

    def move_to(
        self, x: Union[float, Sequence[float]], y: Optional[float] = None, z: Optional[float] = None, *,
        timeout: Optional[float] = None,
    ) -> Point:
        """Goes to (x, y, z) in metres along a straight line; returns where it arrived. Raises Refused (out of
        the workspace…), Busy, Stopped, NotAllowed, Timeout. `move_to((x, y, z))` works too."""
        target = _point("target", x, y, z, self.lang)
        return self._arrived(motion.run(self, "/api/move", {"target": target, "relative": False}, timeout))

    def move_by(
        self, dx: Union[float, Sequence[float]], dy: Optional[float] = None, dz: Optional[float] = None, *,
        timeout: Optional[float] = None,
    ) -> Point:
        """Shifts the platform by the vector (dx, dy, dz) in metres; returns where it arrived."""
        delta = _point("delta", dx, dy, dz, self.lang)
        return self._arrived(motion.run(self, "/api/move", {"target": delta, "relative": True}, timeout))

    def coil(self, name: str) -> Coil:
        """One coil (`"A"`…), to wind or unwind its cable by drum turns."""
        if name not in self.coils:
            raise BadArgument(
                say(self.lang, "no_coil", name=name, coils=", ".join(self.coils)),
                code="no_coil",
                field="coil",
                lang=self.lang,
            )
        return Coil(self, name)

    def go(self, name: str, *, timeout: Optional[float] = None) -> Point:
        """Goes to a saved position by its name."""
        return self._arrived(motion.run(self, "/api/positions/go", {"name": name}, timeout))

    def save_position(self, name: str) -> Dict[str, Any]:
        """Saves where the platform is now under `name` (the teacher's when a PIN is set)."""
        return dict(self._http.call("POST", "/api/positions/save", {"name": name}))

    def delete_position(self, name: str) -> None:
        self._http.call("POST", "/api/positions/delete", {"name": name})

    def positions(self) -> Dict[str, Point]:
        """The saved positions, by name."""
        saved = self._http.call("GET", "/api/positions")
        return {p["name"]: (p["position"][0], p["position"][1], p["position"][2]) for p in saved}

    def stop(self) -> List[Dict[str, Any]]:
        """The emergency stop: always accepted. Returns the drives that did not take it (an empty list)."""
        return list(self._http.call("POST", "/api/stop")["failures"])

    def _arrived(self, state: Dict[str, Any]) -> Point:
        arrived = State(state, self.coils).position
        if arrived is None:
            raise Refused(say(self.lang, "position_unknown"), code="position_unknown", lang=self.lang)
        return arrived

    # Programs (docs/REACTIVE.md).

    def run_program(self, source: str) -> Run:
        """Starts a reactive program; raises Refused with its line and column if it does not compile."""
        return Run(self, self._http.call("POST", "/api/programs/run", {"source": source}))

    def run_saved_program(self, name: str) -> Run:
        """Starts a program the robot keeps (written on the Control page, as steps or as text) by its name;
        raises Refused (field `name`) when none has that name."""
        return Run(self, self._http.call("POST", "/api/programs/run", {"name": name}))

    def check_program(self, source: str) -> Dict[str, Any]:
        """The checker's verdict, running nothing: `{"ok": …, "diagnostics": […]}`."""
        return dict(self._http.call("POST", "/api/programs/check", {"source": source}))

    # The server's geometry.

    def ik(self, point: Sequence[float]) -> Inverse:
        """Inverse kinematics: each cable's length (and motor steps) for a point, and whether it is reachable."""
        answer = self._http.call("POST", "/api/kinematics/ik", {"point": _point("point", point, None, None, self.lang)})
        reason = None
        if answer.get("refusal") is not None:
            reason = self.word({"code": "unreachable", "refusal": answer["refusal"]}, answer.get("reason") or "")
        return Inverse(answer, self.coils, reason)

    def fk(self, lengths: Union[Dict[str, float], Sequence[float]]) -> Forward:
        """Forward kinematics: the point that four cable lengths give (a dict by coil, or a list in order)."""
        if isinstance(lengths, dict):
            missing = [c for c in self.coils if c not in lengths]
            if missing or len(lengths) != len(self.coils):
                raise _bad_lengths(lengths, self.coils, self.lang)
            values = [lengths[c] for c in self.coils]
        else:
            values = list(lengths) if isinstance(lengths, (list, tuple)) else []
            if len(values) != len(self.coils):
                raise _bad_lengths(lengths, self.coils, self.lang)
        checked = [number(f"lengths[{i}]", v, self.lang) for i, v in enumerate(values)]
        return Forward(self._http.call("POST", "/api/kinematics/fk", {"lengths": checked}))

    # Who drives.

    @property
    def session(self) -> Dict[str, Any]:
        """Who this script is for the robot: `role` (demo, teacher, driver, viewer), `may_drive`…"""
        return dict(self._http.call("GET", "/api/session"))

    def unlock(self, pin: str) -> Dict[str, Any]:
        """Unlocks the teacher's role with the PIN (NotAllowed when it is wrong)."""
        return dict(self._http.call("POST", "/api/session/unlock", {"pin": pin}))

    # The simulator (`--backend sim`, the default without hardware).

    def simulate(self, signal: str, button: Optional[str] = None) -> Dict[str, Any]:
        """Sends a platform signal by hand (`bump`, `tilt`, `shake`, or `button` with its name)."""
        body: Dict[str, Any] = {"signal": signal}
        if button is not None:
            body["button"] = button
        return dict(self._http.call("POST", "/api/sim/signal", body))

    def reset_simulator(self) -> None:
        """Every coil attached and zeroed, the platform at home (the teacher's when a PIN is set)."""
        self._http.call("POST", "/api/sim/reset")

    def word(self, said: Any, fallback: str) -> str:
        """A `said` the server pushed, in the script's language (`POST /api/said`); `fallback` (English)
        from a server too old to word it."""
        try:
            return str(self._http.call("POST", "/api/said", {"said": said})["sentence"])
        except Exception:  # noqa: BLE001 - the English sentence is still the right one
            return fallback

    def close(self) -> None:
        self.off()

    def __enter__(self) -> "Robot":
        return self

    def __exit__(self, *_: object) -> None:
        self.close()


def _point(field: str, x: Any, y: Any, z: Any, lang: str) -> List[float]:
    """Three numbers, given as x, y, z or as one (x, y, z)."""
    if y is None and z is None:
        if not isinstance(x, (list, tuple)) or len(x) != 3:
            raise BadArgument(say(lang, "not_a_point", field=field, value=x), code="invalid", field=field, lang=lang)
        x, y, z = x
    return [number(f"{field}[{i}]", v, lang) for i, v in enumerate((x, y, z))]


def _bad_lengths(value: Any, coils: Tuple[str, ...], lang: str) -> BadArgument:
    return BadArgument(
        say(lang, "not_lengths", field="lengths", coils=", ".join(coils), value=value),
        code="invalid",
        field="lengths",
        lang=lang,
    )
