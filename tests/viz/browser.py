"""Headless Chromium (Debian's `chromium` package) for the HTML player tests.

One-shot runs (`player_state`, `screenshot`) load a page with URL options and read what it drew; `Browser`
keeps a page open and drives it over the Chrome DevTools Protocol, for real input (mouse wheel, drag) and
for reading more of the page than #state holds. Its pipe (--remote-debugging-pipe) is two file descriptors:
Chromium reads commands on its fd 3 and writes replies and events on its fd 4, each message one JSON object
ended by a NUL byte, so no websocket client is needed.
"""

from __future__ import annotations

import fcntl
import html
import json
import os
import re
import select
import shutil
import subprocess
import time

import numpy as np
import pytest
from PIL import Image


def chromium() -> str:
    path = shutil.which("chromium")
    if path is None:
        pytest.fail("the HTML player tests need Debian's chromium browser: apt-get install -y chromium")
    return path


def run_chromium(tmp_path, page, query: str, *mode: str) -> str:
    # A profile folder per run: parallel or repeated runs never share (or lock) one.
    command = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
               f"--user-data-dir={tmp_path / 'profile'}", "--virtual-time-budget=3000", *mode,
               f"{page.resolve().as_uri()}{query}"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr[-2000:]
    return result.stdout


def player_state(tmp_path, page, query: str = "") -> dict:
    dom = run_chromium(tmp_path, page, query, "--dump-dom")
    match = re.search(r'<output id="state"[^>]*>(.*?)</output>', dom, re.S)
    assert match and match.group(1), "the player did not write its state; did its script fail?"
    return json.loads(html.unescape(match.group(1)))


def screenshot(tmp_path, page, query: str = "", name: str = "shot.png") -> np.ndarray:
    out = tmp_path / name
    run_chromium(tmp_path, page, query, f"--screenshot={out}", "--window-size=1000,800", "--hide-scrollbars")
    with Image.open(out) as image:
        return np.asarray(image.convert("RGB"))


class Browser:
    """One headless Chromium with one page at `url`; `evaluate(js)` returns the expression's value."""

    def __init__(self, profile, page, query: str = "", size=(1000, 800)):
        to_child, self._write = os.pipe()
        self._read, from_child = os.pipe()
        command = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                   f"--user-data-dir={profile}", "--remote-debugging-pipe", f"--window-size={size[0]},{size[1]}",
                   "about:blank"]
        self.process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                        stderr=subprocess.DEVNULL, pass_fds=(3, 4),
                                        preexec_fn=lambda: _as_fds_3_and_4(to_child, from_child))
        os.close(to_child)
        os.close(from_child)
        self._buffer = b""
        self._id = 0
        url = f"{page.resolve().as_uri()}{query}"
        target = self._send("Target.createTarget", {"url": url})["targetId"]
        self._session = self._send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        self.wait_for("window.swarmPlayer !== undefined && window.swarmPlayer.ready")

    def _send(self, method: str, params: dict, session: str | None = None) -> dict:
        self._id += 1
        message = {"id": self._id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        os.write(self._write, json.dumps(message).encode() + b"\0")
        while True:
            reply = self._next()
            if reply.get("id") == self._id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply["result"]

    def _next(self) -> dict:
        while b"\0" not in self._buffer:
            if not select.select([self._read], [], [], 60)[0]:
                raise TimeoutError("chromium sent nothing for 60 s")
            chunk = os.read(self._read, 1 << 16)
            if not chunk:
                raise RuntimeError("chromium closed the debugging pipe")
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def evaluate(self, expression: str):
        result = self._send("Runtime.evaluate", {"expression": expression, "returnByValue": True},
                            self._session)
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")

    def wait_for(self, condition: str, timeout: float = 30.0) -> None:
        end = time.monotonic() + timeout
        while not self.evaluate(f"Boolean({condition})"):
            if time.monotonic() > end:
                raise TimeoutError(f"the page never met {condition}")
            time.sleep(0.05)

    def mouse(self, kind: str, x: float, y: float, **extra) -> None:
        """A real input event at page pixel (x, y): kind mouseMoved, mousePressed, mouseReleased or
        mouseWheel (with deltaX, deltaY)."""
        self._send("Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y, **extra}, self._session)

    def state(self) -> dict:
        return json.loads(self.evaluate("document.getElementById('state').textContent"))

    def __enter__(self):
        return self

    def __exit__(self, *_):
        self.close()

    def close(self) -> None:
        self.process.kill()
        self.process.wait()
        os.close(self._write)
        os.close(self._read)


def _as_fds_3_and_4(read_end: int, write_end: int) -> None:
    """In the child before exec: put the pipe ends at 3 and 4 (pass_fds keeps those open). Both are first
    copied above 10, so moving one cannot overwrite the other if it already sat at 3 or 4."""
    high = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (read_end, write_end)]
    os.dup2(high[0], 3)
    os.dup2(high[1], 4)
