"""The live viewer's server process (started by :class:`mobicoop.show.visualization.Viewer`
through :func:`server_main`): meshcat's ZMQ-to-websocket bridge behind a token, on a private
``ipc://`` socket, answering every command (the rules: :mod:`mobicoop.show._viewer_server`).

Imported only in that process: it needs tornado and meshcat's server at import time.
"""

from __future__ import annotations

import hmac
import os
import sys
from typing import Any, cast
from urllib.parse import urlparse

import tornado.web
import tornado.websocket
from meshcat.servers import zmqserver as zs

__all__ = ["server_main", "serve", "Bridge", "INDEX_HTML", "MAX_PENDING_BYTES"]

#: Unsent bytes to one websocket client above which it is closed (a client that does not
#: read; the scene is sent again to a client that reconnects).
MAX_PENDING_BYTES = 64_000_000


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


def server_main(host: str, parent: int, folder: str) -> None:  # pragma: no cover - subprocess
    """The viewer's server process: reads its token from stdin, binds ZMQ on
    ``ipc://<folder>/zmq`` and the page on ``host``, prints the two URLs, serves."""
    from .._procs import die_with_parent

    die_with_parent(parent)
    token = sys.stdin.readline().strip().encode()
    if len(token) < 32:
        raise SystemExit("no token on standard input")
    serve(host, folder, token)


def serve(host: str, folder: str, token: bytes) -> None:  # pragma: no cover - subprocess
    """Bind, print ``zmq_url=`` and ``web_url=`` on stdout, and serve until interrupted."""
    bridge = Bridge(host, folder, token)
    print(f"zmq_url={bridge.zmq_url}")
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass


def allowed_hosts(host: str, port: int) -> set[str]:
    """The ``Host`` headers a page of this server may send: loopback names and ``host``."""
    names = {"127.0.0.1", "localhost", "[::1]"}
    if host not in ("0.0.0.0", "::", ""):
        names.add(f"[{host}]" if ":" in host else host)
    return {f"{n}:{port}" for n in names}


class Handler(zs.WebSocketHandler):
    """A websocket of a browser page of this host that carries the token."""

    def check_origin(self, origin):
        return urlparse(origin).netloc == self.request.host

    def get(self, *args, **kwargs):
        if self.request.host not in allowed_hosts(self.bridge.web_host, self.bridge.fileserver_port):
            self.set_status(403)
            return self.finish("unknown Host")
        if "Origin" not in self.request.headers:  # not a browser page
            self.set_status(403)
            return self.finish("websocket clients must send an Origin header")
        given = self.get_query_argument("token", "").encode()
        if not hmac.compare_digest(given, self.bridge.token):
            self.set_status(403)
            return self.finish("a valid token is needed")
        return super().get(*args, **kwargs)

    def open(self):
        self.bridge.websocket_pool.add(self)
        self.bridge.send_scene(self)

    def on_close(self):
        self.bridge.websocket_pool.discard(self)


class Index(tornado.web.RequestHandler):
    """The page at ``/static/``: meshcat's viewer, connecting with the token of its URL's
    fragment."""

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


class _App(tornado.web.Application):
    """Listens on ``web_host`` only (meshcat's bridge calls ``listen(port)``)."""

    web_host = "127.0.0.1"

    def listen(self, port, address=None, **kwargs):
        return super().listen(port, self.web_host if address is None else address, **kwargs)


class Bridge(zs.ZMQWebSocketBridge):
    """meshcat's bridge on ``ipc://<folder>/zmq``, every command checked for the token and
    answered, every write to a websocket guarded."""

    def __init__(self, web_host: str, folder: str, token: bytes):
        self.web_host, self.token = web_host, token
        super().__init__(zmq_url=f"ipc://{os.path.join(folder, 'zmq')}", host="127.0.0.1")
        self.zmq_socket = Replies(cast(Any, self).zmq_socket)  # set by meshcat's __init__
        shown = "127.0.0.1" if web_host in ("0.0.0.0", "::", "") else web_host
        if ":" in shown:
            shown = f"[{shown}]"
        self.web_url = f"http://{shown}:{self.fileserver_port}/static/"

    def make_app(self):
        app = _App(
            [
                (r"/static/", Index),
                (r"/static/index.html", Index),
                (r"/static/(.*)", zs.StaticFileHandlerNoCache, {"path": zs.VIEWER_ROOT}),
                (r"/", Handler, {"bridge": self}),
            ]
        )
        app.web_host = self.web_host
        return app

    def handle_zmq(self, frames):
        self.zmq_socket.answered = False
        try:
            if not frames or not hmac.compare_digest(frames[0], self.token):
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
