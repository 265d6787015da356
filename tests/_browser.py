"""A headless Chromium driven over the Chrome DevTools protocol, for the tests of pages mgc writes (the HTML player, report.html).

:func:`chromium_page` starts Debian's ``chromium`` with a fresh profile and
``--remote-debugging-port=0`` (the port it picks is read from ``DevToolsActivePort`` in the
profile), opens a page over a WebSocket (``websocket-client``) and yields a :class:`Page`:
``navigate(url)`` waits for the load event, ``evaluate(js)`` returns the value, and
``errors`` / ``requests`` collect console errors, uncaught exceptions and every request the
page made. Nothing is downloaded: the network flags keep Chromium from calling home.
"""

from __future__ import annotations

import contextlib
import itertools
import json
import os
import shutil
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path
from typing import Any, Iterator

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")

FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-extensions", "--mute-audio", "--remote-debugging-port=0")


class Page:
    """One page of the browser (see the module docstring)."""

    def __init__(self, ws: Any, timeout: float) -> None:
        self.ws, self.timeout = ws, timeout
        self.ids = itertools.count(1)
        self.errors: list[str] = []
        self.requests: list[str] = []
        self.events: list[dict] = []
        for domain in ("Runtime", "Log", "Page", "Network"):
            self.call(f"{domain}.enable")

    def _note(self, msg: dict) -> None:
        method, params = msg.get("method"), msg.get("params", {})
        if method == "Runtime.exceptionThrown":
            d = params["exceptionDetails"]
            self.errors.append(d.get("exception", {}).get("description") or d.get("text", ""))
        elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            self.errors.append(" ".join(str(a.get("value", a.get("description", "")))
                                        for a in params.get("args", [])))
        elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
            self.errors.append(params["entry"].get("text", ""))
        elif method == "Network.requestWillBeSent":
            self.requests.append(params["request"]["url"])
        self.events.append(msg)

    def call(self, method: str, **params: Any) -> dict:
        """Send a protocol command and return its result (events seen meanwhile are noted)."""
        ident = next(self.ids)
        self.ws.send(json.dumps({"id": ident, "method": method, "params": params}))
        deadline = time.monotonic() + self.timeout
        while time.monotonic() < deadline:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == ident:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            self._note(msg)
        raise TimeoutError(method)

    def wait_for(self, method: str) -> dict:
        deadline = time.monotonic() + self.timeout
        for msg in self.events:
            if msg.get("method") == method:
                return msg
        while time.monotonic() < deadline:
            msg = json.loads(self.ws.recv())
            self._note(msg)
            if msg.get("method") == method:
                return msg
        raise TimeoutError(method)

    def navigate(self, url: str) -> None:
        self.events.clear()
        self.call("Page.navigate", url=url)
        self.wait_for("Page.loadEventFired")

    def evaluate(self, expression: str) -> Any:
        out = self.call("Runtime.evaluate", expression=expression, returnByValue=True,
                        awaitPromise=True)
        if "exceptionDetails" in out:
            raise RuntimeError(f"{expression}: {out['exceptionDetails']}")
        return out["result"].get("value")


def _port(profile: Path, proc: subprocess.Popen, timeout: float) -> int:
    marker = profile / "DevToolsActivePort"
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if marker.exists():
            lines = marker.read_text().split()
            if lines:
                return int(lines[0])
        if proc.poll() is not None:
            raise RuntimeError(f"chromium exited with status {proc.returncode}")
        time.sleep(0.1)
    raise TimeoutError("chromium did not open its debugging port")


def _stop_group(pgid: int, profile: Path) -> None:
    """End Chromium's helper processes (its session's group) and empty its profile: a helper
    still writing into the profile made the folder's removal fail ("Directory not empty")."""
    try:
        os.killpg(pgid, 9)
    except (ProcessLookupError, PermissionError):
        pass
    for _ in range(50):
        shutil.rmtree(profile, ignore_errors=True)
        if not profile.exists():
            return
        time.sleep(0.1)


@contextlib.contextmanager
def chromium_page(timeout: float = 60.0) -> Iterator[Page]:
    """A :class:`Page` of a headless Chromium started for the block and stopped after it."""
    import websocket

    with tempfile.TemporaryDirectory(prefix="mgc-chromium-", ignore_cleanup_errors=True) as tmp:
        profile = Path(tmp)
        proc = subprocess.Popen([CHROMIUM, *FLAGS, f"--user-data-dir={profile}", "about:blank"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                start_new_session=True)
        try:
            port = _port(profile, proc, timeout)
            deadline = time.monotonic() + timeout
            pages: list[dict] = []
            while not pages and time.monotonic() < deadline:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list",
                                            timeout=timeout) as r:
                    pages = [p for p in json.load(r) if p.get("type") == "page"]
                if not pages:
                    time.sleep(0.1)
            ws = websocket.create_connection(pages[0]["webSocketDebuggerUrl"], timeout=timeout,
                                             suppress_origin=True)
            try:
                yield Page(ws, timeout)
            finally:
                ws.close()
        finally:
            proc.terminate()
            try:
                proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, 9)
                proc.wait(timeout=15)
            _stop_group(proc.pid, profile)
