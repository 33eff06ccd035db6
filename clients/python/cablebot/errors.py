"""What the robot refuses, as exceptions that carry the code, the field, the numbers and the sentence.

Every refusal of the API (docs/API.md, "Errors") becomes one of these, never a bare HTTPError. The sentence is
the server's, in the language asked for at `connect`.
"""

import re
from typing import Any, Dict, List, Optional, Tuple, Type

from .words import PREFIX_FR, say


class CablebotError(Exception):
    """Anything the robot refused or could not do.

    code: what happened, as a short code (`below_floor`, `busy`, `viewer`, `emergency_stop`…);
    field: the argument at fault (`target`, `target[2]`, `coil`), or None;
    numbers: the code's numbers (`{"z_m": -0.12, "floor_m": 0.0}`);
    sentence: the robot's sentence, in the language chosen at connect;
    status: the HTTP status (None when no answer came); answer: the API's JSON, as it came.
    """

    def __init__(
        self,
        sentence: str,
        *,
        code: str,
        field: Optional[str] = None,
        numbers: Optional[Dict[str, Any]] = None,
        lang: str = "en",
        status: Optional[int] = None,
        answer: Optional[Dict[str, Any]] = None,
    ) -> None:
        self.sentence = sentence
        self.code = code
        self.field = field
        self.numbers: Dict[str, Any] = numbers or {}
        self.lang = lang
        self.status = status
        self.answer: Dict[str, Any] = answer or {}
        super().__init__(self._message())

    def _message(self) -> str:
        text = self.sentence
        prefix = PREFIX_FR.get(type(self).__name__) if self.lang == "fr" else None
        if prefix and not text.lower().startswith(prefix.lower()):
            text = f"{prefix} : {text}"
        if self.field:
            details = say(self.lang, "details", code=self.code, field=self.field)
        else:
            details = say(self.lang, "details_no_field", code=self.code)
        return f"{text} ({details})"


class Refused(CablebotError):
    """The robot refused the request: a target outside the workspace, a bad argument, a program that does
    not compile (`diagnostics`: each error with its line and column), a coil not zeroed…"""

    @property
    def diagnostics(self) -> List[Dict[str, Any]]:
        """A program's errors and warnings, each `{"line", "column", "severity", "code"}`
        (the sentence, with every line and column, is the exception's own)."""
        found = self.numbers.get("diagnostics") or []
        return [_diagnostic(d) for d in found if isinstance(d, dict)]


class Busy(Refused):
    """Another motion runs (`moving` names it): nothing is queued; stop it, or wait."""

    @property
    def moving(self) -> Optional[str]:
        value = self.answer.get("moving")
        return value if isinstance(value, str) else None


class NotAllowed(Refused):
    """This script may not do that: a teacher PIN is set (connect with `pin=`), or it is the teacher's."""


class BadArgument(Refused, ValueError):
    """An argument the package can tell is wrong before it sends anything (also a ValueError)."""


class Stopped(CablebotError):
    """The motion ended before it arrived: STOP, a bump on the platform, a coil fault…"""


class Unreachable(CablebotError):
    """No robot answered at that address (`url`), or it answered something that is not the robot's API."""


class Timeout(CablebotError):
    """A blocking call took longer than its timeout: the robot was stopped."""


class ServerError(CablebotError):
    """The robot's server or one of its drives failed (HTTP 5xx): a motor not detected, a disk full…"""


# Tracebacks name them as the student wrote them: cablebot.Refused, not cablebot.errors.Refused.
for _class in (CablebotError, Refused, Busy, NotAllowed, BadArgument, Stopped, Unreachable, Timeout, ServerError):
    _class.__module__ = "cablebot"


def _snake(name: str) -> str:
    return re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()


def code_and_numbers(said: Any) -> Tuple[str, Dict[str, Any]]:
    """A `said` as its code and numbers; a workspace refusal (`{"code": "unreachable", "refusal":
    {"BelowFloor": {...}}}`) as the rule (`below_floor`) and the rule's numbers."""
    if not isinstance(said, dict):
        return "unknown", {}
    numbers = {key: value for key, value in said.items() if key != "code"}
    refusal = said.get("refusal")
    if isinstance(refusal, dict) and len(refusal) == 1:
        ((rule, figures),) = refusal.items()
        if isinstance(figures, dict):
            return _snake(rule), dict(figures)
        return _snake(rule), {}
    return str(said.get("code", "unknown")), numbers


def from_answer(status: int, answer: Dict[str, Any], lang: str) -> CablebotError:
    """The exception for an API refusal (`status`, its JSON body)."""
    code, numbers = code_and_numbers(answer.get("said"))
    error = answer.get("error")
    if code == "detail" or code == "unknown":
        code = str(error or "invalid")
    sentence = answer.get("sentence") or answer.get("reason") or str(error)
    kind: Type[CablebotError] = Refused
    if error == "busy":
        kind = Busy
    elif status in (403, 429):
        kind = NotAllowed
    elif status >= 500:
        kind = ServerError
    return kind(
        str(sentence),
        code=code,
        field=answer.get("field"),
        numbers=numbers,
        lang=lang,
        status=status,
        answer=answer,
    )


def _diagnostic(found: Dict[str, Any]) -> Dict[str, Any]:
    start = (found.get("span") or {}).get("start") or {}
    code = found.get("code")
    return {
        "line": start.get("line"),
        "column": start.get("column"),
        "severity": found.get("severity"),
        "code": code.get("code") if isinstance(code, dict) else code,
    }
