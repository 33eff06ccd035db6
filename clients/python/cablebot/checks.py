"""What a student's arguments must be: numbers, positive ones. A refusal names the field, in the script's
language, before anything is sent."""

import math
from typing import Any

from .errors import BadArgument
from .words import say


def number(field: str, value: Any, lang: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise BadArgument(say(lang, "not_a_number", field=field, value=value), code="invalid", field=field, lang=lang)
    return float(value)


def positive(field: str, value: Any, lang: str) -> float:
    checked = number(field, value, lang)
    if checked <= 0:
        raise BadArgument(say(lang, "not_positive", field=field, value=value), code="invalid", field=field, lang=lang)
    return checked
