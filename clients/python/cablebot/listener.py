"""`robot.on(...)`: the event stream read on a thread of its own, each event handed to its handlers."""

import sys
import threading
from typing import Any, Callable, Dict, List

from .events import Events
from .http import Http

Handler = Callable[[Dict[str, Any]], Any]


class Listener:
    def __init__(self, http: Http) -> None:
        self._handlers: Dict[str, List[Handler]] = {}
        self._lock = threading.Lock()
        self._closed = threading.Event()
        # Opened here, so that an event sent right after `on` returns is heard.
        self._events = Events(http)
        self._thread = threading.Thread(target=self._run, name="cablebot-events", daemon=True)
        self._thread.start()

    @property
    def alive(self) -> bool:
        return self._thread.is_alive()

    def add(self, what: str, handler: Handler) -> None:
        with self._lock:
            self._handlers.setdefault(what, []).append(handler)

    def close(self) -> None:
        self._closed.set()
        self._events.close()

    def _run(self) -> None:
        try:
            for name, data in self._events:
                if self._closed.is_set():
                    return
                for handler in self._handlers_for(name, data):
                    try:
                        handler(data)
                    except Exception:  # noqa: BLE001 - one student's handler must not end the others
                        import traceback

                        traceback.print_exc()
        except Exception as failed:  # noqa: BLE001 - closing the stream from `off` ends a read with any error
            if not self._closed.is_set():
                print(f"cablebot: {failed}", file=sys.stderr)

    def _handlers_for(self, name: str, data: Any) -> List[Handler]:
        """A state's handlers, a motion event's by its name, a platform signal's by the signal."""
        keys = [name]
        if isinstance(data, dict):
            keys.append(str(data.get("event")))
            if data.get("event") == "platform_signal":
                keys.append(str(data.get("signal")))
        with self._lock:
            return [h for key in dict.fromkeys(keys) for h in self._handlers.get(key, [])]
