"""Meshcat visualisation of a system and of simulation results (extra ``viz``).

Needs the optional package ``meshcat`` (``pip install 'mobicoop[viz]'``); it is imported
only inside the functions below, so ``import mobicoop`` never needs it.

* :class:`Viewer`: a live meshcat viewer (Pinocchio's ``MeshcatVisualizer`` on the system
  URDF's visual geometry) with :meth:`Viewer.display` for one configuration and
  :meth:`Viewer.play` for a :class:`~mobicoop.record.results.SimulationResult`.
* :func:`export_html`: a self-contained offline HTML animation of a result (meshcat's
  ``Animation`` baked into ``static_html()``; opens from disk, no server, no network).
* :func:`view`: start a live viewer on a system and print its URL.

Where the viewer listens. meshcat 0.3.2's own server (``meshcat.servers.zmqserver``)
binds its web server with ``app.listen(port)``, i.e. on every interface (0.0.0.0 and
[::]), while printing a 127.0.0.1 URL, and takes websockets from any client. The
:class:`Viewer` starts its own subclass of meshcat's server instead (same protocol, same
page): the web server listens on ``host`` only (127.0.0.1 unless told otherwise), the
ZMQ command socket always on 127.0.0.1, and a websocket is accepted only from a browser
page (an ``Origin`` header naming the viewer's own host). The server process dies with
the process that started it (:mod:`mobicoop._procs`).

The HTML export starts no server and opens no port: an offline viewer
(``Viewer(..., offline=True)``) keeps the scene in meshcat's own scene tree in this
process and builds ``static_html()`` with meshcat's own code, as its server would.

Overlays drawn for a result (under the meshcat path ``overlays/``):

* the object's actual frame (opaque triad, x red, y green, z blue) and desired frame
  (translucent, larger triad) from ``object_pose`` and ``object_position_des`` /
  ``object_rotation_des``;
* the platform's desired path (green line) and actual path (orange line) on the floor,
  from ``platform_pose_des`` and ``platform_pose``, plus a translucent marker at the
  desired platform pose;
* the grasp wrenches ``f_h``: per arm, the force (red arrow) and the moment (violet arrow)
  applied on the object at its grasp point, world axes, lengths proportional to the
  magnitudes (``force_scale`` [m/N], ``moment_scale`` [m/(N m)]; by default the largest
  force of the run is drawn 0.35 m long and the largest moment 0.25 m).

Desired overlays are left out when the result has no desired values (for example a run
under a controller that reports none).
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path
from typing import Any, cast

import numpy as np
import pinocchio as pin

from ..exceptions import ConfigurationError
from ..outputs import check_writable, write_atomic
from ..record.results import SimulationResult
from .overlays import (  # the drawing of the robot's overlays
    OVERLAY_NODE,
    ROBOT_NODE,
    _finite_rows,
    _homogeneous,
    _last_finite,
    _meshcat,
    _Overlays,
    _Pose,
    _quat_xyzw,
    _Vec3,
)

__all__ = ["Viewer", "export_html", "view"]


def _positive(name: str, x, integer: bool = False) -> float:
    ok = isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) and x > 0
    if integer:
        ok = ok and float(x).is_integer()
    if not ok:
        kind = "a positive integer" if integer else "a positive number"
        raise ConfigurationError(f"{name} must be {kind}, got {x!r}")
    return x


class Viewer:
    """A live meshcat viewer of a :class:`~mobicoop.model.system.System`.

    Args:
        system: The system to draw (its URDF's visual geometry, primitives only).
        zmq_url: Connect to a running ``meshcat-server`` at this ZMQ URL; None starts a
            private local server (a subprocess, stopped by :meth:`close`, at exit or when
            this process dies; see :mod:`mobicoop.show._viewer_server`). Every exchange with
            the server is bounded (:class:`~mobicoop.show._viewer_server.ViewerTimeout`).
        open: Open the viewer URL in a web browser.
        host: Address the started server's web page listens on (127.0.0.1: this machine
            only; "0.0.0.0" exposes it to the network on purpose).
        offline: Start no server: record the scene for :meth:`static_html` only.

    Use as a context manager to stop the server it started::

        with Viewer(system) as viewer:
            print(viewer.url())
            viewer.play(result)
    """

    def __init__(
        self,
        system,
        zmq_url: str | None = None,
        open: bool = False,
        host: str = "127.0.0.1",
        offline: bool = False,
    ):
        mc = _meshcat()
        from pinocchio.visualize import MeshcatVisualizer

        if not isinstance(host, str) or not host or len(host) > 255:
            raise ConfigurationError(f"host must be an address such as '127.0.0.1', got {host!r}")
        self.system = system
        self.visual_model = pin.buildGeomFromUrdfString(system.model, system.urdf, pin.GeometryType.VISUAL)
        self._viz = MeshcatVisualizer(system.model, None, self.visual_model)
        window: Any
        if offline:
            window = _OfflineWindow()
        elif zmq_url is None:
            window = _start_server(host)
        else:  # somebody's meshcat-server: its protocol (no token), every exchange bounded
            from ._viewer_server import PrivateWindow

            window = PrivateWindow(str(zmq_url), "", None)
            window.web_url = window._exchange([b"url"]).decode("utf-8", "replace")
        self._viz.initViewer(viewer=mc.Visualizer(window=window), open=open)
        self.vis = self._viz.viewer
        self._overlays: _Overlays | None = None
        self._closed = False
        try:
            self._viz.loadViewerModel(rootNodeName=ROBOT_NODE)
            self.set_camera()
            self.display(system.q0)
        except BaseException:
            self.close()
            raise

    # -------------------------------------------------------------- basics
    def url(self) -> str | None:
        """The viewer's web URL (``http://127.0.0.1:<port>/static/`` for a local server;
        None for an offline viewer)."""
        return self.vis.url()

    def static_html(self) -> str:
        """The scene as one self-contained HTML page (meshcat's ``static_html``)."""
        return self.vis.static_html()

    def display(self, q: np.ndarray) -> None:
        """Draw the robots and the object at configuration q (length ``system.nq``)."""
        q = np.asarray(q, float)
        if q.shape != (self.system.nq,):
            raise ConfigurationError(f"q must have {self.system.nq} entries, got shape {q.shape}")
        self._viz.display(q)

    def set_camera(self, target=(0.0, 0.0, 0.45), offset=(1.5, -1.9, 1.1)) -> None:
        """Orbit the camera around ``target`` from ``target + offset`` (world axes) [m]."""
        self.vis["/Cameras/default"].set_transform(_homogeneous(np.eye(3), np.asarray(target, float)))
        dx, dy, dz = (float(x) for x in offset)
        # the camera object lives in meshcat's y-up "rotated" frame: (x, z, -y)
        self.vis["/Cameras/default/rotated/<object>"].set_property("position", [dx, dz, -dy])

    # -------------------------------------------------------------- results
    def load_result(
        self, result: SimulationResult, force_scale: float | None = None, moment_scale: float | None = None
    ) -> None:
        """Create the overlays of ``result`` (object triads, platform paths, wrench arrows)."""
        _check_result(result, self.system)
        self._overlays = _Overlays(self.system, result, force_scale, moment_scale)
        self._overlays.load(self.vis)

    def show_sample(self, result: SimulationResult, k: int) -> None:
        """Draw sample k of ``result``: robots, object and overlays."""
        if self._overlays is None or self._overlays.result is not result:
            self.load_result(result)
        assert self._overlays is not None, "load_result sets the overlays"
        self.display(result.q[k])
        root = self.vis[OVERLAY_NODE]
        for name, pose in self._overlays.poses(k).items():
            root[name].set_transform(pose.matrix())

    def play(self, result: SimulationResult, speed: float = 1.0, fps: float = 30.0) -> None:
        """Play ``result`` in the viewer: ``speed`` 1 is real time, 2 twice as fast.

        Draws at most ``fps`` frames per wall-clock second, skipping samples as needed, and
        returns when the last sample has been drawn.
        """
        _positive("speed", speed)
        _positive("fps", fps)
        _check_result(result, self.system)
        t = np.asarray(result.t, float)
        if len(t) == 0:
            return
        start = time.perf_counter()
        shown = -1
        while True:
            t_now = t[0] + (time.perf_counter() - start) * speed
            k = min(max(int(np.searchsorted(t, t_now, side="right")) - 1, 0), len(t) - 1)
            if k != shown:
                self.show_sample(result, k)
                shown = k
            if k == len(t) - 1:
                return
            time.sleep(1.0 / fps)

    # -------------------------------------------------------------- lifetime
    def close(self) -> None:
        """Disconnect, and stop the meshcat server if this viewer started it."""
        if self._closed:
            return
        self._closed = True
        window = self.vis.window
        try:
            if window.zmq_socket is not None:
                window.zmq_socket.close(linger=0)
        finally:
            proc = getattr(window, "server_proc", None)
            if proc is not None and proc.poll() is None:
                proc.kill()
                proc.wait(timeout=10)
            cleanup = getattr(window, "cleanup", None)
            if cleanup is not None:
                cleanup()  # the private folder of the command socket

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"<mobicoop.show.visualization.Viewer of {self.system.spec.name!r} at {self.url()}>"


def _check_result_type(result) -> None:
    from ..record.results import SimulationResult as _Result

    if not isinstance(result, _Result):
        raise ConfigurationError(f"expected a SimulationResult, got {type(result).__name__}")


def _check_result(result: SimulationResult, system) -> None:
    _check_result_type(result)
    q = np.asarray(result.q)
    if q.ndim != 2 or q.shape[1] != system.nq:
        raise ConfigurationError(
            f"result configurations have shape {q.shape}, the system needs (N, {system.nq}); "
            f"pass the system the result was simulated with"
        )
    if np.asarray(result.f_h).shape[1:] != (system.n_arms, 6):
        raise ConfigurationError(
            f"result wrenches f_h have shape {np.asarray(result.f_h).shape}, the system needs "
            f"(N, {system.n_arms}, 6)"
        )


def _frame_samples(t: np.ndarray, fps: float, max_frames: int, speed: float):
    """Sample indices of the animation frames and their key times [frames at ``fps``].

    Frames fall every ``speed / fps`` seconds of simulated time (the nearest sample), plus
    the last sample; more than ``max_frames`` of them are thinned to ``max_frames`` evenly
    spread ones. Key times are the samples' own times, so playback is time-exact.
    """
    t0, t1 = float(t[0]), float(t[-1])
    step = speed / fps
    times = t0 + step * np.arange(math.floor((t1 - t0) / step + 1e-9) + 1)
    if times[-1] < t1 - 1e-12:
        times = np.append(times, t1)
    if len(times) > max_frames:
        times = np.linspace(t0, t1, max_frames) if max_frames > 1 else times[:1]
    idx = np.clip(np.searchsorted(t, times), 1, max(len(t) - 1, 1))
    idx = np.where(
        np.abs(t[idx - 1] - times) <= np.abs(t[np.minimum(idx, len(t) - 1)] - times),
        idx - 1,
        np.minimum(idx, len(t) - 1),
    )
    idx = np.unique(idx)
    return idx, (t[idx] - t0) / speed * fps


def _camera_for(result: SimulationResult):
    xy = _finite_rows(np.asarray(result.platform_pose)[:, :2])
    c = xy.mean(axis=0) if len(xy) else np.zeros(2)
    extent = float(np.ptp(xy, axis=0).max()) if len(xy) else 0.0
    d = 1.0 + 0.5 * extent
    return (c[0], c[1], 0.45), (1.5 * d, -1.9 * d, 1.1 * d)


def export_html(
    result: SimulationResult,
    path: str | os.PathLike,
    system=None,
    fps: float = 30,
    max_frames: int = 300,
    speed: float = 1.0,
    loop: bool = False,
    force_scale: float | None = None,
    moment_scale: float | None = None,
    title: str | None = None,
) -> Path:
    """Write a self-contained offline HTML animation of ``result`` (autoplays on load).

    The page embeds meshcat's viewer script and the scene; it opens from disk in any
    WebGL browser with no server and no network. The animation plays ``result`` at
    ``speed`` times real time once (or for ever with ``loop=True``) and stops on the last
    sample; the viewer's "Open Controls" panel has play / pause / reset and a time slider.

    Args:
        result: A run of ``system``.
        path: Output file; written atomically (temp file, then rename).
        system: The simulated system (default: the one the result records, rebuilt by
            :meth:`~mobicoop.record.results.SimulationResult.system`: a UR5 run is drawn on UR5s).
        fps: Animation frames per second of playback.
        max_frames: Upper bound on the number of frames (longer runs are subsampled more
            coarsely; playback speed is unchanged).
        speed: Playback speed (1 = real time).
        loop: Repeat the animation.
        force_scale, moment_scale: Arrow lengths [m/N], [m/(N m)] (default: automatic).
        title: Page title.

    Returns:
        The path written.
    """
    mc = _meshcat()
    _positive("fps", fps)
    _positive("max_frames", max_frames, integer=True)
    _positive("speed", speed)
    path = check_writable(Path(path), "HTML")
    if system is None:
        _check_result_type(result)
        system = result.system()
    _check_result(result, system)
    t = np.asarray(result.t, float)
    if len(t) == 0:
        raise ConfigurationError("the result has no samples to animate")
    idx, keys = _frame_samples(t, float(fps), int(max_frames), float(speed))

    with Viewer(system, offline=True) as viewer:  # no server, no port
        viewer.set_camera(*_camera_for(result))
        viewer.load_result(result, force_scale, moment_scale)
        viewer.show_sample(result, 0)
        overlays = viewer._overlays
        assert overlays is not None, "load_result sets the overlays"
        vis = viewer.vis
        anim = mc.animation.Animation(default_framerate=fps)
        model, data = system.model, system.model.createData()
        gmodel = viewer.visual_model
        gdata = gmodel.createData()
        robot_nodes = [
            (
                viewer._viz.getViewerNodeName(g, pin.GeometryType.VISUAL),
                cast(_Vec3, tuple(float(x) for x in g.meshScale)),  # meshScale: 3 values
            )
            for g in gmodel.geometryObjects
        ]
        for k, key in zip(idx, keys, strict=True):
            frame = anim.at_frame(vis, float(key))
            q = _last_finite(result.q, int(k))
            pin.forwardKinematics(model, data, system.q0 if q is None else q)
            pin.updateGeometryPlacements(model, data, gmodel, gdata)
            for gi, (node, scale) in enumerate(robot_nodes):
                M = gdata.oMg[gi]
                # the robot's geometry keeps its size: no scale track (a third less data)
                _set_keyframe(
                    frame[node], _Pose(M.rotation, M.translation, scale), with_scale=scale != (1.0, 1.0, 1.0)
                )
            for name, pose in overlays.poses(int(k)).items():
                _set_keyframe(frame[f"{OVERLAY_NODE}/{name}"], pose)
        vis.set_animation(anim, play=True, repetitions=1_000_000 if loop else 1)
        html = vis.static_html()
    html = _finish_html(html, title or _default_title(result))
    write_atomic(path, lambda f: f.write(html.encode("utf-8")), binary=True)
    return path


def _set_keyframe(f, pose: _Pose, with_scale: bool = True) -> None:
    """Position, quaternion (and scale) of one node in one animation frame."""
    f.set_property("position", "vector3", [float(x) for x in pose.p])
    f.set_property("quaternion", "quaternion", _quat_xyzw(pose.R))
    if with_scale:
        f.set_property("scale", "vector3", [float(x) for x in pose.scale])


def _default_title(result: SimulationResult) -> str:
    m = result.metadata
    parts = [f"{k}={m[k]}" for k in ("controller", "rate_hz", "inertia_error", "speed") if k in m]
    return "mobicoop run" + (" (" + ", ".join(parts) + ")" if parts else "")


def _finish_html(html: str, title: str) -> str:
    import html as html_lib

    return html.replace("<title>MeshCat</title>", f"<title>{html_lib.escape(title)}</title>", 1)


def view(system=None, open: bool = False, host: str = "127.0.0.1") -> Viewer:
    """Start a live viewer on ``system`` (default: the shipped two-PUMA system), print its
    URL and return the :class:`Viewer` (its page listens on ``host``, 127.0.0.1 by
    default)."""
    _meshcat()
    if system is None:
        from ..model.catalog import default_system

        system = default_system()
    viewer = Viewer(system, open=open, host=host)
    print(f"mobicoop viewer: {viewer.url()}")
    return viewer


# ---------------------------------------------------------------------- servers
class _Replies:
    """Stands for the ZMQ reply socket of meshcat's bridge: keeps the last reply."""

    def __init__(self):
        self.last = b""

    def send(self, data: bytes) -> None:
        self.last = data


class _OfflineWindow:
    """A meshcat ``ViewerWindow`` without a server: commands go straight into meshcat's
    own scene tree (its ``ZMQWebSocketBridge.handle_zmq``, run in this process with no
    socket bound), and :meth:`get_scene` returns the page meshcat's server would."""

    server_proc = None
    zmq_socket = None
    web_url = None

    def __init__(self):
        from meshcat.servers.tree import SceneTree
        from meshcat.servers.zmqserver import ZMQWebSocketBridge

        bridge = ZMQWebSocketBridge.__new__(ZMQWebSocketBridge)  # no __init__: no sockets
        bridge.tree = SceneTree()
        bridge.websocket_pool = set()
        bridge.zmq_socket = _Replies()
        self._bridge = bridge

    def send(self, command) -> None:
        import umsgpack

        data = command.lower()
        self._bridge.handle_zmq(
            [data["type"].encode("utf-8"), data["path"].encode("utf-8"), umsgpack.packb(data)]
        )

    def get_scene(self) -> str:
        self._bridge.handle_zmq([b"get_scene"])
        return self._bridge.zmq_socket.last.decode("utf-8")

    def open(self):
        raise ConfigurationError("an offline viewer has no page to open; use static_html()")

    def close(self) -> None:
        pass


_SERVER_CODE = (
    "import sys; from mobicoop.show._viewer_process import server_main; "
    "server_main(sys.argv[1], int(sys.argv[2]), sys.argv[3])"
)


def _start_server(host: str):
    """Start the viewer's private meshcat server (a subprocess, :mod:`mobicoop.show._viewer_server`)
    and connect to it: ZMQ on a Unix socket in a private folder, a token on every command
    and in the page's URL, every exchange bounded in time."""
    import atexit
    import select
    import subprocess
    import sys

    from ._viewer_server import TIMEOUT_S, PrivateWindow, new_token, private_folder, remove_folder

    _meshcat()
    env = dict(os.environ)
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    env["PYTHONPATH"] = os.pathsep.join([root, *filter(None, [env.get("PYTHONPATH")])])
    folder = private_folder()
    token = new_token()
    try:
        proc = subprocess.Popen(
            [sys.executable, "-u", "-c", _SERVER_CODE, host, str(os.getpid()), folder],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            env=env,
            start_new_session=True,
            bufsize=0,  # unbuffered: select() then sees every line still unread
        )
    except BaseException:
        remove_folder(folder)
        raise
    assert proc.stdout is not None and proc.stdin is not None, "PIPE gives pipes"
    urls: dict[str, str] = {}
    try:
        proc.stdin.write(token.encode() + b"\n")  # never on the command line (ps shows it)
        proc.stdin.close()
        deadline = time.monotonic() + 10 * TIMEOUT_S  # a first start imports tornado, zmq...
        while len(urls) < 2:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([proc.stdout], [], [], left)[0]:
                raise ConfigurationError(
                    f"the meshcat server did not start within {10 * TIMEOUT_S:g} s on host {host!r}"
                )
            line = proc.stdout.readline().decode("utf-8", "replace").strip()
            if not line:
                if proc.poll() is not None:
                    raise ConfigurationError(
                        f"the meshcat server did not start on host {host!r} (exit status "
                        f"{proc.returncode}); give an address of this machine"
                    )
                continue
            key, sep, val = line.partition("=")
            if sep and key in ("zmq_url", "web_url"):
                urls[key] = val
        proc.stdout.close()
        window = PrivateWindow(urls["zmq_url"], f"{urls['web_url']}#token={token}", token, proc)
    except BaseException:
        proc.kill()
        proc.wait()
        remove_folder(folder)
        raise

    def cleanup(p=proc, folder=folder):
        if p.poll() is None:
            p.kill()
            p.wait()
        remove_folder(folder)

    window.cleanup = cleanup
    atexit.register(cleanup)
    return window
