"""The package's own sentences, in French and English.

The robot's sentences (refusals, why a motion stopped) come worded by the server, with the pages' own
translations; only what the server cannot know is worded here: that no robot answered, that a wait took too
long, that Ctrl-C stopped the robot.
"""

import locale
import os
from typing import Optional

LANGUAGES = ("fr", "en")

_WORDS = {
    "unreachable": {
        "en": "no robot answers at {url} ({tried}): {why}",
        "fr": "aucun robot ne répond à {url} ({tried}) : {why}",
    },
    "no_answer_within": {
        "en": "no answer within {seconds:g} s",
        "fr": "pas de réponse en {seconds:g} s",
    },
    "not_cablebot": {
        "en": "the answer is not the robot's JSON (HTTP {status})",
        "fr": "la réponse n'est pas le JSON du robot (HTTP {status})",
    },
    "timeout": {
        "en": "{what} did not end within {seconds:g} s: the robot was stopped",
        "fr": "{what} n'a pas fini en {seconds:g} s : le robot a été arrêté",
    },
    "interrupted": {
        "en": "Ctrl-C: the robot was stopped",
        "fr": "Ctrl-C : le robot a été arrêté",
    },
    "interrupted_stop_failed": {
        "en": "Ctrl-C: the stop could not be sent ({why}); press STOP on the page or switch the power off",
        "fr": "Ctrl-C : l'arrêt n'a pas pu être envoyé ({why}) ; appuyez sur STOP sur la page ou coupez l'alimentation",
    },
    "details": {
        "en": "code: {code}, field: {field}",
        "fr": "code : {code}, champ : {field}",
    },
    "details_no_field": {
        "en": "code: {code}",
        "fr": "code : {code}",
    },
    "not_a_number": {
        "en": "{field} must be a finite number, not {value!r}",
        "fr": "{field} doit être un nombre fini, pas {value!r}",
    },
    "not_a_point": {
        "en": "{field} must be three numbers (x, y, z), not {value!r}",
        "fr": "{field} doit être trois nombres (x, y, z), pas {value!r}",
    },
    "not_lengths": {
        "en": "{field} must be one length per coil ({coils}), not {value!r}",
        "fr": "{field} doit donner une longueur par bobine ({coils}), pas {value!r}",
    },
    "no_coil": {
        "en": "there is no coil {name!r}: the coils are {coils}",
        "fr": "il n'y a pas de bobine {name!r} : les bobines sont {coils}",
    },
    "not_a_name": {
        "en": "{field} must be a name (a text), not {value!r}",
        "fr": "{field} doit être un nom (un texte), pas {value!r}",
    },
    "not_positive": {
        "en": "{field} must be more than 0, not {value!r}",
        "fr": "{field} doit être plus grand que 0, pas {value!r}",
    },
    "language": {
        "en": "lang must be one of {languages}, not {value!r}",
        "fr": "lang doit être l'une de {languages}, pas {value!r}",
    },
    "position_unknown": {
        "en": "the position is unknown: a coil is not zeroed",
        "fr": "la position est inconnue : une bobine n'est pas mise à zéro",
    },
    "program_ended": {
        "en": "the program ended: {reason}",
        "fr": "le programme s'est terminé : {reason}",
    },
}

# The French word an exception's message starts with (the class name stays English, as Python's are).
PREFIX_FR = {
    "Refused": "Refusé",
    "Busy": "Occupé",
    "NotAllowed": "Non autorisé",
    "Stopped": "Arrêté",
    "Unreachable": "Injoignable",
    "Timeout": "Trop long",
}


def say(lang: str, key: str, **numbers: object) -> str:
    """The sentence `key` in `lang`, with its numbers."""
    return _WORDS[key][lang].format(**numbers)


def system_language() -> str:
    """French when the machine speaks French (LANG, LC_ALL…, or Windows' "French_France"), else English."""
    for variable in ("LC_ALL", "LC_MESSAGES", "LANG", "LANGUAGE"):
        value = os.environ.get(variable)
        if value:
            return _language_of(value)
    try:
        found: Optional[str] = locale.getlocale()[0]
    except ValueError:
        found = None
    return _language_of(found or "")


def _language_of(tag: str) -> str:
    return "fr" if tag.lower().startswith("fr") else "en"
