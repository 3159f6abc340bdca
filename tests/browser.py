"""Headless Chromium driven over the DevTools protocol on a pipe, for the browser tests.

Chromium's one-shot ``--screenshot --virtual-time-budget=...`` hung now and then under
load (no PNG after 60 s, twice in a row in one CI run on a 2-core machine, never when the
test file ran alone). This drives the browser instead: ``--remote-debugging-pipe`` (the
protocol's JSON messages, NUL-terminated, on file descriptors 3 and 4), an 800 x 600
page, real time, and a deadline on every answer, so a browser that does not answer is a
failure that names what it waited for, never a hang. No library beyond the standard one.
"""

from __future__ import annotations

import base64
import fcntl
import io
import json
import os
import select
import shutil
import signal
import subprocess
import time
from pathlib import Path

import matplotlib.image
import numpy as np

FLAGS = [
    "--headless",
    "--no-sandbox",
    "--use-gl=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--window-size=800,600",
    # no name resolves: the page must render with the network cut off
    "--host-resolver-rules=MAP * ~NOTFOUND",
]
WIDTH, HEIGHT = 800, 600


class BrowserError(AssertionError):
    """Chromium did not answer in time, or answered with an error."""


def chromium_path() -> str | None:
    """``$MOBICOOP_CHROMIUM``, else ``chromium`` on PATH, else ``/usr/bin/chromium``; None if absent."""
    exe = os.environ.get("MOBICOOP_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
    return exe if Path(exe).is_file() else None


class Browser:
    """One headless Chromium with one 800 x 600 page; use as a context manager.

    ``timeout_s`` bounds every wait for an answer or an event (real time)."""

    def __init__(self, exe: str, profile: Path, timeout_s: float = 60.0) -> None:
        self.timeout_s = timeout_s
        self._id = 0
        self._buf = b""
        self._events: list[dict] = []
        self._log = profile.parent / f"{profile.name}.stderr"
        profile.mkdir(parents=True, exist_ok=True)
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()
        # copied to free numbers of at least 10 first, so that the child's dup2 onto 3 and 4
        # cannot clobber one of them with the other
        fds = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (to_child_r, from_child_w)]
        for fd in (to_child_r, from_child_w):
            os.close(fd)

        def _child_fds() -> None:  # runs in the child, before exec
            os.dup2(fds[0], 3)
            os.dup2(fds[1], 4)

        with open(self._log, "wb") as log:
            self._proc = subprocess.Popen(
                [exe, *FLAGS, f"--user-data-dir={profile}", "--remote-debugging-pipe", "about:blank"],
                stdin=subprocess.DEVNULL,
                stdout=subprocess.DEVNULL,
                stderr=log,
                pass_fds=(3, 4, *fds),  # 3 and 4 are made by _child_fds, before the close
                preexec_fn=_child_fds,
                start_new_session=True,
            )
        for fd in fds:
            os.close(fd)
        self._profile = profile
        try:
            target = self._call("Target.createTarget", url="about:blank")["targetId"]
            self._session = self._call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
            self.call("Page.enable")
            self.call(
                "Emulation.setDeviceMetricsOverride",
                width=WIDTH,
                height=HEIGHT,
                deviceScaleFactor=1,
                mobile=False,
            )
        except BaseException:
            self.close()
            raise

    # -- protocol -------------------------------------------------------------------------
    def _send(self, message: dict) -> None:
        data = json.dumps(message).encode() + b"\0"
        while data:
            data = data[os.write(self._to_child, data) :]

    def _read_message(self, deadline: float, waiting_for: str) -> dict:
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0 or self._proc.poll() is not None:
                code = self._proc.poll()
                state = "running" if code is None else f"exited {code}"
                raise BrowserError(
                    f"chromium gave no answer to {waiting_for} within {self.timeout_s:.0f} s "
                    f"(process {state}); its stderr ends: {self.stderr_tail()}"
                )
            ready, _, _ = select.select([self._from_child], [], [], min(left, 1.0))
            if ready:
                chunk = os.read(self._from_child, 1 << 20)
                if not chunk:
                    raise BrowserError(f"chromium closed its pipe while we waited for {waiting_for}")
                self._buf += chunk
        raw, self._buf = self._buf.split(b"\0", 1)
        return json.loads(raw)

    def _call(self, method: str, session: str | None = None, **params) -> dict:
        self._id += 1
        message: dict = {"id": self._id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        self._send(message)
        deadline = time.monotonic() + self.timeout_s
        while True:
            answer = self._read_message(deadline, method)
            if answer.get("id") == self._id:
                if "error" in answer:
                    raise BrowserError(f"{method} failed: {answer['error']}")
                return answer.get("result", {})
            if "method" in answer:
                self._events.append(answer)

    def call(self, method: str, **params) -> dict:
        """One protocol command on the page's session; its result."""
        return self._call(method, self._session, **params)

    def wait_event(self, method: str) -> dict:
        """The first (kept or coming) event named ``method`` on the page."""
        for i, e in enumerate(self._events):
            if e["method"] == method:
                return self._events.pop(i)
        deadline = time.monotonic() + self.timeout_s
        while True:
            m = self._read_message(deadline, f"the event {method}")
            if m.get("method") == method:
                return m
            if "method" in m:
                self._events.append(m)

    # -- what the tests use ---------------------------------------------------------------
    def open(self, html: Path) -> float:
        """Load a local page, wait for its load event; the monotonic time of that event."""
        self._events.clear()
        self.call("Page.navigate", url=html.resolve().as_uri())
        self.wait_event("Page.loadEventFired")
        return time.monotonic()

    def screenshot(self) -> np.ndarray:
        """The page now, as an RGB float image (600, 800, 3)."""
        png = base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"])
        img = matplotlib.image.imread(io.BytesIO(png), format="png")[..., :3]
        assert img.shape == (HEIGHT, WIDTH, 3), img.shape
        return img

    def screenshot_at(self, t: float) -> np.ndarray:
        """A screenshot taken once the monotonic clock reads ``t`` (s)."""
        time.sleep(max(0.0, t - time.monotonic()))
        return self.screenshot()

    def screenshot_until(self, done, within_s: float, every_s: float = 0.25) -> tuple[np.ndarray, float]:
        """Screenshots every ``every_s`` until ``done(img)`` or ``within_s`` passed.

        Returns the last screenshot and the monotonic time (s) it was taken."""
        end = time.monotonic() + within_s
        while True:
            img, t = self.screenshot(), time.monotonic()
            if done(img) or t >= end:
                return img, t
            time.sleep(every_s)

    def stderr_tail(self, n: int = 1500) -> str:
        try:
            return self._log.read_bytes()[-n:].decode(errors="replace")
        except OSError:
            return ""

    def close(self) -> None:
        if self._proc.poll() is None:
            os.killpg(self._proc.pid, signal.SIGKILL)  # chromium and the helpers it started
        self._proc.wait()
        for fd in (self._to_child, self._from_child):
            try:
                os.close(fd)
            except OSError:
                pass
        shutil.rmtree(self._profile, ignore_errors=True)

    def __enter__(self) -> Browser:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
