"""The live viewer's meshcat server and its client window: private, bounded, loopback.

meshcat 0.3.2's server (``meshcat.servers.zmqserver``) takes drawing commands on a ZMQ
REP socket bound to TCP, from any local process, and forwards each to every websocket
client; its client (``meshcat.visualizer.ViewerWindow``) waits for each reply with no
timeout. A websocket that closed between the handshake and a write makes the forward
raise inside the ZMQ callback, the REP socket never replies, and the client waits for
ever. Here, with meshcat's own bridge, page and protocol:

* the command channel is a ZMQ ``ipc://`` (Unix) socket in a folder only this user can
  enter (``mkdtemp``, mode 0700), and every command carries a random token (32 bytes,
  ``secrets``) handed to the server on its standard input, never on its command line:
  a command without it is answered "error: unauthorized" and not applied;
* every command is answered, whatever happens while it is applied (a closed or half-open
  websocket is dropped from the pool, never written to), so the REP socket cannot wedge;
* a websocket is accepted only with the token in its URL (``/?token=...``), from a
  browser page (an ``Origin`` header) of this host, with a ``Host`` header naming the
  server's own address (a page reached through DNS rebinding sends its own name); the
  page at ``/static/`` reads the token from its URL's fragment (``#token=``, never sent
  to the server) and passes it to ``viewer.connect``;
* a websocket client that does not read (its unsent data above
  :data:`~mobicoop.show._viewer_process.MAX_PENDING_BYTES`) is closed rather than buffered for ever;
* the client (:class:`PrivateWindow`) bounds every exchange by :data:`TIMEOUT_S` on send
  and on receive: a server that stops answering raises :class:`ViewerTimeout` (one line)
  and the window is closed.

The web page listens on the host given (127.0.0.1 unless told otherwise); ZMQ never
listens on a network at all. The server process itself is
:mod:`mobicoop.show._viewer_process`; this module is the side that starts and talks to it.
"""

from __future__ import annotations

import secrets
import shutil
import tempfile
from collections.abc import Callable
from typing import Any

from ..exceptions import MobicoopError

__all__ = ["PrivateWindow", "ViewerTimeout", "TIMEOUT_S"]

#: Bound on every exchange with the viewer's server (send, then its reply) [s].
TIMEOUT_S = 5.0


class ViewerTimeout(MobicoopError):
    """The viewer's server did not answer in time: the viewer is closed."""


def private_folder() -> str:
    """A new folder that only this user can enter (mode 0700) for the ZMQ socket."""
    return tempfile.mkdtemp(prefix="mobicoop-viewer-")


def new_token() -> str:
    return secrets.token_hex(32)


def remove_folder(path: str | None) -> None:
    if path:
        shutil.rmtree(path, ignore_errors=True)


class PrivateWindow:
    """meshcat's ``ViewerWindow`` interface (``send``, ``get_scene``, ``web_url``...) over
    the private channel: the token first on every command, every exchange bounded by
    :data:`TIMEOUT_S` (:class:`ViewerTimeout` then, and the window is closed)."""

    def __init__(
        self, zmq_url: str, web_url: str, token: str | None, server_proc=None, timeout_s: float = TIMEOUT_S
    ):
        import zmq

        self.zmq_url, self.web_url, self.server_proc = zmq_url, web_url, server_proc
        self._token = [] if token is None else [token.encode()]  # None: meshcat's own server
        self._timeout_ms = int(timeout_s * 1000)
        self._context: Any = zmq.Context.instance()
        self.cleanup: Callable[[], None] | None = None  # set by the code that started the server
        self.zmq_socket = None
        self.connect_zmq()

    def connect_zmq(self) -> None:
        import zmq

        sock = self._context.socket(zmq.REQ)
        sock.setsockopt(zmq.LINGER, 0)
        sock.setsockopt(zmq.SNDTIMEO, self._timeout_ms)
        sock.setsockopt(zmq.RCVTIMEO, self._timeout_ms)
        sock.connect(self.zmq_url)
        self.zmq_socket = sock

    def _exchange(self, frames: list[bytes]) -> bytes:
        import zmq

        if self.zmq_socket is None:
            raise ViewerTimeout("the meshcat viewer was closed after its server stopped answering")
        try:
            self.zmq_socket.send_multipart([*self._token, *frames])
            reply = self.zmq_socket.recv()
        except zmq.Again:
            self.close()
            raise ViewerTimeout(
                f"the meshcat viewer's server did not answer within {self._timeout_ms / 1000:g} s; "
                "the viewer is closed"
            ) from None
        if reply.startswith(b"error:"):
            why = reply[:100].decode("utf-8", "replace")
            raise MobicoopError(f"the meshcat viewer's server refused a command: {why}")
        return reply

    def send(self, command) -> None:
        import umsgpack

        data = command.lower()
        self._exchange([data["type"].encode("utf-8"), data["path"].encode("utf-8"), umsgpack.packb(data)])

    def get_scene(self) -> str:
        return self._exchange([b"get_scene"]).decode("utf-8")

    def request_web_url(self) -> str:
        return self.web_url

    def wait(self):  # meshcat's "wait for a browser" has no bound: not offered
        raise MobicoopError("the mobicoop viewer does not wait for a browser; open its URL")

    def open(self):
        import webbrowser

        webbrowser.open(self.web_url, new=2)
        return self

    def close(self) -> None:
        if self.zmq_socket is not None:
            self.zmq_socket.close(linger=0)
            self.zmq_socket = None
