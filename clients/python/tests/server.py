"""The real cablebot server for the tests: the binary `CABLEBOT_SERVER` names (the debug build by default),
with the simulated robot, a fresh configuration and a free loopback port."""

import os
import random
import socket
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path
from typing import List, Optional

ROOT = Path(__file__).resolve().parents[3]
DEFAULT_SERVER = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target")) / "debug" / "cablebot"
# The ports this machine's tests may use (other test suites take others).
PORTS = range(18500, 19000)


def binary() -> Path:
    path = Path(os.environ.get("CABLEBOT_SERVER") or DEFAULT_SERVER)
    if not path.is_file():
        raise RuntimeError(f"no server binary at {path}: build it, or set CABLEBOT_SERVER")
    return path


def _free_port() -> int:
    for port in random.sample(PORTS, len(PORTS)):
        with socket.socket() as probe:
            try:
                probe.bind(("127.0.0.1", port))
                return port
            except OSError:
                continue
    raise RuntimeError("no free port in 18500-18999")


class Server:
    def __init__(self, config: str = "", args: Optional[List[str]] = None) -> None:
        self.folder = tempfile.TemporaryDirectory(prefix="cablebot-python-")
        self.config = Path(self.folder.name) / "cablebot.toml"
        if config:
            self.config.write_text(config)
        self.log = open(Path(self.folder.name) / "server.log", "wb")
        for _attempt in range(5):
            self.port = _free_port()
            self.url = f"http://127.0.0.1:{self.port}"
            command = [str(binary()), "--addr", f"127.0.0.1:{self.port}", "--config", str(self.config)]
            self.process = subprocess.Popen(command + (args or []), stdout=self.log, stderr=subprocess.STDOUT)
            if self._answers():
                return
            self.process.kill()
            self.process.wait()
        raise RuntimeError(f"the server did not start: {self.logged()}")

    def _answers(self) -> bool:
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                return False  # the port was taken meanwhile, or the server refused its configuration
            try:
                with urllib.request.urlopen(self.url + "/api/state", timeout=1):
                    return True
            except OSError:
                time.sleep(0.05)
        return False

    def logged(self) -> str:
        self.log.flush()
        return (Path(self.folder.name) / "server.log").read_text(errors="replace")[-4000:]

    def stop(self) -> None:
        self.process.kill()
        self.process.wait()
        self.log.close()
        self.folder.cleanup()
