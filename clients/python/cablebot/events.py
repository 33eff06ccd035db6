"""The robot's event stream (`GET /api/events`, Server-Sent Events): its `state` and `motion` events, parsed."""

import http.client
import json
from typing import Any, Iterator, List, Tuple

from .http import Http

# The server sends a state at least every 0.5 s, so a silence this long means the link is gone.
SILENCE_S = 5.0


class Events:
    """An open stream: iterate over it for `(name, data)` pairs, `name` being `state` or `motion`."""

    def __init__(self, http: Http) -> None:
        self._http = http
        self._answer = http.open("GET", "/api/events", timeout=SILENCE_S)

    def __iter__(self) -> Iterator[Tuple[str, Any]]:
        name, data = "message", []  # type: Tuple[str, List[str]]
        while True:
            try:
                raw = self._answer.readline()
            except (OSError, http.client.HTTPException) as failed:
                raise self._http._unreachable("GET /api/events", failed, SILENCE_S) from None
            if not raw:
                # The server closed the stream (it stopped).
                raise self._http._unreachable("GET /api/events", ConnectionError("closed"), SILENCE_S)
            line = raw.decode("utf-8").rstrip("\r\n")
            if line == "":
                if data:
                    yield name, json.loads("\n".join(data))
                name, data = "message", []
            elif line.startswith(":"):
                continue
            else:
                key, _, value = line.partition(":")
                value = value[1:] if value.startswith(" ") else value
                if key == "event":
                    name = value
                elif key == "data":
                    data.append(value)

    def close(self) -> None:
        self._answer.close()

    def __enter__(self) -> "Events":
        return self

    def __exit__(self, *_: object) -> None:
        self.close()
