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
  :data:`MAX_PENDING_BYTES`) is closed rather than buffered for ever;
* the client (:class:`PrivateWindow`) bounds every exchange by :data:`TIMEOUT_S` on send
  and on receive: a server that stops answering raises :class:`ViewerTimeout` (one line)
  and the window is closed.

The web page listens on the host given (127.0.0.1 unless told otherwise); ZMQ never
listens on a network at all.
"""

from __future__ import annotations

import os
import secrets
import shutil
import sys
import tempfile
from collections.abc import Callable
from typing import Any, cast

from ..exceptions import MobicoopError

__all__ = ["PrivateWindow", "ViewerTimeout", "TIMEOUT_S", "MAX_PENDING_BYTES", "server_main", "INDEX_HTML"]

#: Bound on every exchange with the viewer's server (send, then its reply) [s].
TIMEOUT_S = 5.0
#: Unsent bytes to one websocket client above which it is closed (a client that does not
#: read; the scene is sent again to a client that reconnects).
MAX_PENDING_BYTES = 64_000_000


class ViewerTimeout(MobicoopError):
    """The viewer's server did not answer in time: the viewer is closed."""


INDEX_HTML = """<!DOCTYPE html>
<html>
  <head><meta charset=utf-8><title>MeshCat (mobicoop)</title></head>
  <body>
    <div id="meshcat-pane"></div>
    <script type="text/javascript" src="main.min.js"></script>
    <script>
      var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
      var token = new URLSearchParams(location.hash.slice(1)).get("token") || "";
      try {
        viewer.connect("ws://" + location.host + "/?token=" + encodeURIComponent(token));
      } catch (e) {
        console.info("Not connected to the mobicoop viewer's websocket server: ", e);
      }
    </script>
    <style>
      body { margin: 0; }
      #meshcat-pane { width: 100vw; height: 100vh; overflow: hidden; }
    </style>
    <script id="embedded-json"></script>
  </body>
</html>
"""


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


def server_main(host: str, parent: int, folder: str) -> None:  # pragma: no cover - subprocess
    """The viewer's server process: reads its token from stdin, binds ZMQ on
    ``ipc://<folder>/zmq`` and the page on ``host``, prints the two URLs, serves."""
    import hmac
    from urllib.parse import urlparse

    import tornado.web
    import tornado.websocket
    from meshcat.servers import zmqserver as zs

    from .._procs import die_with_parent

    die_with_parent(parent)
    token = sys.stdin.readline().strip().encode()
    if len(token) < 32:
        raise SystemExit("no token on standard input")

    def hosts_ok(port: int) -> set[str]:
        names = {"127.0.0.1", "localhost", "[::1]"}
        if host not in ("0.0.0.0", "::", ""):
            names.add(f"[{host}]" if ":" in host else host)
        return {f"{n}:{port}" for n in names}

    class Handler(zs.WebSocketHandler):
        def check_origin(self, origin):
            return urlparse(origin).netloc == self.request.host

        def get(self, *args, **kwargs):
            if self.request.host not in hosts_ok(self.bridge.fileserver_port):
                self.set_status(403)
                return self.finish("unknown Host")
            if "Origin" not in self.request.headers:  # not a browser page
                self.set_status(403)
                return self.finish("websocket clients must send an Origin header")
            given = self.get_query_argument("token", "").encode()
            if not hmac.compare_digest(given, token):
                self.set_status(403)
                return self.finish("a valid token is needed")
            return super().get(*args, **kwargs)

        def open(self):
            self.bridge.websocket_pool.add(self)
            self.bridge.send_scene(self)

        def on_close(self):
            self.bridge.websocket_pool.discard(self)

    class Index(tornado.web.RequestHandler):
        def get(self):
            self.set_header("Cache-Control", "no-store")
            self.set_header("Content-Type", "text/html; charset=utf-8")
            self.finish(INDEX_HTML)

    class Replies:
        """The REP socket, remembering whether the current request was answered."""

        def __init__(self, sock):
            self._sock, self.answered = sock, False

        def send(self, data, *a, **kw):
            self.answered = True
            return self._sock.send(data, *a, **kw)

        def __getattr__(self, name):
            return getattr(self._sock, name)

    class Bridge(zs.ZMQWebSocketBridge):
        def __init__(self, web_host):
            self._web_host = web_host
            super().__init__(zmq_url=f"ipc://{os.path.join(folder, 'zmq')}", host="127.0.0.1")
            self.zmq_socket = Replies(cast(Any, self).zmq_socket)  # set by meshcat's __init__
            shown = "127.0.0.1" if web_host in ("0.0.0.0", "::", "") else web_host
            if ":" in shown:
                shown = f"[{shown}]"
            self.web_url = f"http://{shown}:{self.fileserver_port}/static/"

        def make_app(self):
            web_host = self._web_host

            class App(tornado.web.Application):
                """Listens on ``web_host`` only (meshcat's bridge calls ``listen(port)``)."""

                def listen(self, port, address=None, **kwargs):
                    return super().listen(port, web_host if address is None else address, **kwargs)

            return App(
                [
                    (r"/static/", Index),
                    (r"/static/index.html", Index),
                    (r"/static/(.*)", zs.StaticFileHandlerNoCache, {"path": zs.VIEWER_ROOT}),
                    (r"/", Handler, {"bridge": self}),
                ]
            )

        def handle_zmq(self, frames):
            self.zmq_socket.answered = False
            try:
                if not frames or not hmac.compare_digest(frames[0], token):
                    self.zmq_socket.send(b"error: unauthorized")
                    return
                cmd = frames[1] if len(frames) > 1 else b""
                if cmd in (b"wait", b"capture_image"):  # unbounded waits: not offered
                    self.zmq_socket.send(b"error: not supported")
                    return
                super().handle_zmq(frames[1:])
            except Exception as exc:  # noqa: BLE001 - the client must get an answer
                if not self.zmq_socket.answered:
                    self.zmq_socket.send(f"error: {type(exc).__name__}".encode())
            finally:
                if not self.zmq_socket.answered:
                    self.zmq_socket.send(b"error: no answer")

        def _alive(self, ws) -> bool:
            conn = ws.ws_connection
            if conn is None or conn.is_closing():
                return False
            stream = getattr(conn, "stream", None)
            pending = getattr(stream, "_total_write_index", 0) - getattr(stream, "_total_write_done_index", 0)
            if pending > MAX_PENDING_BYTES:  # a client that does not read
                ws.close()
                return False
            return True

        def _write(self, ws, data) -> None:
            if not self._alive(ws):
                self.websocket_pool.discard(ws)
                return
            try:
                ws.write_message(data, binary=True)
            except tornado.websocket.WebSocketClosedError:
                self.websocket_pool.discard(ws)

        def forward_to_websockets(self, frames):
            _cmd, _path, data = frames
            for ws in list(self.websocket_pool):
                self._write(ws, data)

        def send_scene(self, websocket):
            for node in zs.walk(self.tree):
                for data in (node.object, *node.properties, node.transform, node.animation):
                    if data is not None:
                        self._write(websocket, data)

    bridge = Bridge(host)
    print(f"zmq_url={bridge.zmq_url}")
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass
