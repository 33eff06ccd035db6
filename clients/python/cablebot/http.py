"""JSON over HTTP with the standard library: the robot's cookies kept, its refusals turned into exceptions."""

import http.client
import http.cookiejar
import json
import socket
import urllib.error
import urllib.request
from typing import Any, Optional

from .errors import Unreachable, from_answer
from .words import say


class Http:
    """One robot's address, the script's language and its cookies (who it is, the teacher's session)."""

    def __init__(self, url: str, lang: str, timeout: float) -> None:
        self.url = url.rstrip("/")
        self.lang = lang
        self.timeout = timeout
        self.cookies = http.cookiejar.CookieJar()
        # No proxy: a school's proxy (http_proxy) cannot reach a robot on the classroom's network.
        self._opener = urllib.request.build_opener(
            urllib.request.ProxyHandler({}), urllib.request.HTTPCookieProcessor(self.cookies)
        )

    def _request(self, method: str, path: str, body: Any) -> urllib.request.Request:
        data = None if body is None else json.dumps(body, allow_nan=False).encode()
        request = urllib.request.Request(self.url + path, data=data, method=method)
        request.add_header("Accept-Language", self.lang)
        if data is not None:
            request.add_header("Content-Type", "application/json")
        return request

    def open(self, method: str, path: str, body: Any = None, timeout: Optional[float] = None) -> Any:
        """The open answer (for a stream); a refusal raises its exception."""
        tried = f"{method} {path}"
        wait = self.timeout if timeout is None else timeout
        try:
            return self._opener.open(self._request(method, path, body), timeout=wait)
        except urllib.error.HTTPError as refused:
            raise self._refusal(refused, tried) from None
        except (urllib.error.URLError, OSError, http.client.HTTPException) as failed:
            raise self._unreachable(tried, failed, wait) from None

    def call(self, method: str, path: str, body: Any = None, timeout: Optional[float] = None) -> Any:
        """The answer's JSON."""
        tried = f"{method} {path}"
        wait = self.timeout if timeout is None else timeout
        with self.open(method, path, body, timeout) as answer:
            try:
                raw = answer.read()
            except (OSError, http.client.HTTPException) as failed:
                raise self._unreachable(tried, failed, wait) from None
        try:
            return json.loads(raw)
        except ValueError:
            raise self._not_cablebot(tried, answer.status) from None

    def text(self, path: str) -> str:
        """A text answer (the recording's CSV)."""
        with self.open("GET", path) as answer:
            return str(answer.read().decode("utf-8"))

    def _refusal(self, refused: urllib.error.HTTPError, tried: str) -> Exception:
        try:
            answer = json.loads(refused.read())
        except (ValueError, OSError):
            answer = None
        if not isinstance(answer, dict) or "error" not in answer:
            return self._not_cablebot(tried, refused.code)
        return from_answer(refused.code, answer, self.lang)

    def _unreachable(self, tried: str, failed: BaseException, wait: float) -> Unreachable:
        reason = getattr(failed, "reason", failed)
        if isinstance(reason, (socket.timeout, TimeoutError)):
            why = say(self.lang, "no_answer_within", seconds=wait)
        else:
            why = str(getattr(reason, "strerror", None) or reason)
        return Unreachable(
            say(self.lang, "unreachable", url=self.url, tried=tried, why=why),
            code="unreachable",
            numbers={"url": self.url, "tried": tried},
            lang=self.lang,
        )

    def _not_cablebot(self, tried: str, status: int) -> Unreachable:
        return Unreachable(
            say(self.lang, "unreachable", url=self.url, tried=tried, why=say(self.lang, "not_cablebot", status=status)),
            code="not_cablebot",
            numbers={"url": self.url, "tried": tried, "status": status},
            lang=self.lang,
            status=status,
        )
