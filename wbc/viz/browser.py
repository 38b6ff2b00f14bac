"""Headless Chromium driven over the DevTools protocol: load a page, evaluate, screenshot.

Used to check that a meshcat page really draws (tests) and to take the
screenshots of the docs. Only loopback addresses are involved: Chromium's
DevTools endpoint listens on 127.0.0.1 and the pages are files or loopback URLs.
"""

from __future__ import annotations

import asyncio
import base64
import contextlib
import json
import os
import re
import shutil
import signal
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path
from typing import Any

import websockets

from wbc.errors import WbcError

FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--use-gl=swiftshader",  # software WebGL: there is no GPU here
    "--enable-unsafe-swiftshader",
]


def chromium_path() -> str | None:
    """The Chromium binary, or None when it is not installed."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    return None


class Browser:
    """One headless Chromium with one page; use as a context manager."""

    def __init__(self, width: int = 1024, height: int = 768, timeout: float = 60.0) -> None:
        self.width, self.height, self.timeout = width, height, timeout
        self._proc: subprocess.Popen[bytes] | None = None
        # Chromium's helper processes may still write to the profile while it is removed.
        self._profile = tempfile.TemporaryDirectory(
            prefix="wbc-chromium-", ignore_cleanup_errors=True
        )
        self._ws_url = ""
        self._id = 0

    def __enter__(self) -> Browser:
        binary = chromium_path()
        if binary is None:
            raise WbcError("chromium not found; install it with: apt-get install -y chromium")
        args = [binary, *FLAGS, f"--user-data-dir={self._profile.name}"]
        args += [f"--window-size={self.width},{self.height}", "--remote-debugging-port=0"]
        args += ["about:blank"]
        self._proc = subprocess.Popen(
            args, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, start_new_session=True
        )
        port = self._devtools_port()
        deadline = time.monotonic() + self.timeout
        while not self._ws_url:
            with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=5) as r:
                pages = [t for t in json.load(r) if t.get("type") == "page"]
            if pages:
                self._ws_url = pages[0]["webSocketDebuggerUrl"]
            elif time.monotonic() > deadline:
                raise WbcError("chromium opened no page")
            else:
                time.sleep(0.1)
        return self

    def __exit__(self, *exc: object) -> None:
        if self._proc is not None:
            self._signal_group(signal.SIGTERM)
            try:
                self._proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self._signal_group(signal.SIGKILL)
                self._proc.wait()
            self._signal_group(signal.SIGKILL)  # helper processes (renderer, crashpad)
        self._profile.cleanup()

    def _signal_group(self, sig: signal.Signals) -> None:
        """Signal Chromium and every helper process it started (its own session)."""
        if self._proc is None:
            return
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(self._proc.pid, sig)

    def _devtools_port(self) -> int:
        assert self._proc is not None and self._proc.stderr is not None
        deadline = time.monotonic() + self.timeout
        while time.monotonic() < deadline:
            line = self._proc.stderr.readline().decode(errors="replace")
            match = re.search(r"DevTools listening on ws://127\.0\.0\.1:(\d+)/", line)
            if match:
                return int(match.group(1))
            if not line and self._proc.poll() is not None:
                break
        raise WbcError("chromium did not start its DevTools endpoint")

    def _call(self, method: str, params: dict[str, Any] | None = None) -> dict[str, Any]:
        return asyncio.run(self._acall(method, params or {}))

    async def _acall(self, method: str, params: dict[str, Any]) -> dict[str, Any]:
        self._id += 1
        async with websockets.connect(self._ws_url, max_size=None) as ws:
            await ws.send(json.dumps({"id": self._id, "method": method, "params": params}))
            while True:
                msg = json.loads(await asyncio.wait_for(ws.recv(), self.timeout))
                if msg.get("id") == self._id:
                    if "error" in msg:
                        raise WbcError(f"chromium: {method} failed: {msg['error']}")
                    return dict(msg.get("result", {}))

    def open(self, url: str, settle: float = 1.0) -> None:
        """Load ``url`` (a ``file://`` or loopback address) and wait ``settle`` [s] after load."""
        self._call("Page.navigate", {"url": url})
        deadline = time.monotonic() + self.timeout
        while self.evaluate("document.readyState") != "complete":
            if time.monotonic() > deadline:
                raise WbcError(f"page did not load: {url}")
            time.sleep(0.1)
        time.sleep(settle)

    def evaluate(self, expression: str) -> Any:
        """Value of a JavaScript expression in the page (JSON-serialisable); promises awaited."""
        params = {"expression": expression, "returnByValue": True, "awaitPromise": True}
        result = self._call("Runtime.evaluate", params)
        if "exceptionDetails" in result:
            raise WbcError(f"javascript error: {result['exceptionDetails']}")
        return result.get("result", {}).get("value")

    def wait_frames(self, n: int = 3) -> None:
        """Until the page has drawn ``n`` more animation frames (after a scene change)."""
        js = f"new Promise(done => {{ let k = {int(n)}; const f = () => (--k > 0 ?"
        js += " requestAnimationFrame(f) : done(true)); requestAnimationFrame(f); })"
        self.evaluate(js)

    def screenshot(self, path: str | Path) -> Path:
        """Write a PNG of the page."""
        data = self._call("Page.captureScreenshot", {"format": "png"})["data"]
        out = Path(path)
        out.write_bytes(base64.b64decode(data))
        return out
