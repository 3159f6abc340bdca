"""The trajectory file: its format and its strict parsing into a :class:`TrajectorySpec`
(anchored to a system by :class:`mobicoop.model.trajectory.Trajectory`).

File format (JSON; see the README)::

    {"object_frame": "world" | "platform",
     "object":   [{"t": 0, "position": [dx, dy, dz], "rotation": [rx, ry, rz]}, ...],
     "platform": [{"t": 0, "pose": [dx, dy, dyaw]}, ...],
     "internal_wrench": [fx, fy, fz, nx, ny, nz]            (or 6(L-1) values,
                        or [{"t": 0, "wrench": [...]}, ...]),
     "internal_wrench_frame": "world" | "object"}

Object positions are displacements [m] from the initial object pose and rotations are
rotation vectors [rad] relative to the initial orientation, world axes; with
``"object_frame": "platform"`` both are taken in the moving platform frame (relative to
the object's initial pose in it). Platform poses are displacements (x, y [m], yaw [rad])
from its initial pose, world axes. A missing section means "stay".

The desired internal wrench (6(L-1) values: L-1 blocks [force; moment] in the basis of
the report's N, see :mod:`mobicoop.kernels.grasp`) is in world axes by default. With
``"internal_wrench_frame": "object"`` it is given in the axes of the *desired* object
frame and turns with it: at each instant every 3-vector of every 6-block (each force and
each moment) is rotated by the desired object rotation R_d(t) (world from object), so a
constant squeeze stays a squeeze while the object turns (in world axes it would become
shear). The points and the basis are unchanged; only the axes differ.

The file is parsed strictly (:func:`loads_strict`, :func:`parse_trajectory`): UTF-8,
at most :data:`MAX_FILE_BYTES` bytes and :data:`MAX_DEPTH` levels of nesting, no
duplicate keys, no NaN or Infinity, no unknown key at any level (the message lists the
valid ones), at most :data:`MAX_WAYPOINTS` waypoints per section, waypoint times in
[0, :data:`MAX_TIME_S`] s strictly increasing and at least :data:`MIN_SPACING_S` apart,
values at most :data:`MAX_ABS_VALUE` in magnitude. Bad values are echoed, cut to 60
characters.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from .._reading import read_regular
from ..exceptions import TrajectoryError

__all__ = [
    "TrajectorySpec",
    "load_trajectory",
    "loads_strict",
    "paper_scenario_path",
    "parse_trajectory",
    "MAX_FILE_BYTES",
]


@dataclass(frozen=True)
class TrajectorySpec:
    """A parsed trajectory file: waypoint arrays, before anchoring to a system.

    ``internal_wrench_frame`` is "world" (the wrenches are in world axes) or "object"
    (in the desired object's axes; :class:`~mobicoop.model.trajectory.Trajectory` rotates them to the world).
    """

    object_frame: str
    object_times: np.ndarray
    object_positions: np.ndarray
    object_rotations: np.ndarray
    platform_times: np.ndarray
    platform_poses: np.ndarray
    wrench_times: np.ndarray
    wrenches: np.ndarray
    internal_wrench_frame: str = "world"
    #: The optional "contact" section, validated (:func:`mobicoop.model.contact.parse_contact`).
    contact: dict | None = None

    @property
    def duration(self) -> float:
        """Time of the last waypoint of any section [s] (nominal speed)."""
        return float(max(self.object_times[-1], self.platform_times[-1], self.wrench_times[-1]))


#: Largest trajectory file [bytes].
MAX_FILE_BYTES = 4_000_000
#: Deepest nesting of JSON arrays and objects (the format needs 4).
MAX_DEPTH = 16
#: Most waypoints in one section.
MAX_WAYPOINTS = 10_000
#: Latest waypoint time [s] (nominal speed).
MAX_TIME_S = 1e5
#: Smallest spacing of consecutive waypoint times [s].
MIN_SPACING_S = 1e-3
#: Largest magnitude of any waypoint value [m, rad, N, N m].
MAX_ABS_VALUE = 1e6
#: Longest ``name`` / ``description`` string [characters].
MAX_TEXT = 10_000

TOP_KEYS = (
    "object_frame",
    "contact",
    "object",
    "platform",
    "internal_wrench",
    "internal_wrench_frame",
    "description",
    "name",
)
WAYPOINT_KEYS = {
    "object": ("t", "position", "rotation"),
    "platform": ("t", "pose"),
    "internal_wrench": ("t", "wrench"),
}
INTERNAL_WRENCH_FRAMES = ("world", "object")


def _echo(value, n: int = 60) -> str:
    """repr of a bad value, cut to ``n`` characters (so a message stays one short line)."""
    r = repr(value)
    return r if len(r) <= n else r[: n - 3] + "..."


def _is_number(x) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool)


def _as_array(value, n, where):
    if (
        not isinstance(value, list | tuple | np.ndarray)
        or len(value) != n
        or not all(_is_number(x) or isinstance(x, np.floating | np.integer) for x in value)
    ):
        raise TrajectoryError(f"{where}: expected a list of {n} numbers, got {_echo(value)}")
    try:
        arr = np.array([float(x) for x in value])
    except OverflowError as exc:  # an integer beyond float range
        raise TrajectoryError(f"{where}: values must be finite, got {_echo(value)}") from exc
    if not np.all(np.isfinite(arr)):
        raise TrajectoryError(f"{where}: values must be finite, got {_echo(value)}")
    if np.any(np.abs(arr) > MAX_ABS_VALUE):
        raise TrajectoryError(
            f"{where}: values must be at most {MAX_ABS_VALUE:g} in magnitude, got {_echo(value)}"
        )
    return arr


def _times(points, where):
    ts = []
    for k, p in enumerate(points):
        t = p["t"]
        ok = _is_number(t)
        try:
            ok = ok and math.isfinite(t) and 0 <= t <= MAX_TIME_S
        except OverflowError:  # an integer beyond float range
            ok = False
        if not ok:
            raise TrajectoryError(
                f"{where}[{k}].t must be a finite time in [0, {MAX_TIME_S:g}] s, got {_echo(t)}"
            )
        ts.append(float(t))
    for k, (a, b) in enumerate(zip(ts, ts[1:], strict=False)):
        if b <= a:
            raise TrajectoryError(f"{where}: waypoint times must be strictly increasing, got {_echo(ts)}")
        if b - a < MIN_SPACING_S * (1 - 1e-9):  # 0.009 - 0.008 is 0.00099999... in binary
            raise TrajectoryError(
                f"{where}[{k + 1}].t: waypoints must be at least {MIN_SPACING_S:g} s apart, got "
                f"{a!r} then {b!r}"
            )
    return np.array(ts)


def _section(data: dict, key: str, fields: tuple[tuple[str, int], ...]):
    """Times and value arrays of one waypoint section (missing section: stay at t = 0)."""
    points = data.get(key, [{"t": 0.0}])
    if not isinstance(points, list) or not points:
        raise TrajectoryError(f"'{key}' must be a non-empty list of waypoints, got {_echo(points)}")
    if len(points) > MAX_WAYPOINTS:
        raise TrajectoryError(f"'{key}' has {len(points)} waypoints, more than the cap of {MAX_WAYPOINTS}")
    valid = WAYPOINT_KEYS[key]
    for k, p in enumerate(points):
        if not isinstance(p, dict):
            raise TrajectoryError(f"{key}[{k}]: each waypoint must be a JSON object, got {_echo(p)}")
        bad = [x for x in p if x not in valid]
        if bad:
            raise TrajectoryError(f"{key}[{k}]: unknown key {_echo(bad[0])}; valid keys: {list(valid)}")
        if "t" not in p:
            raise TrajectoryError(f"{key}[{k}]: each waypoint needs a time 't', got {_echo(p)}")
    times = _times(points, key)
    values = [
        np.array([_as_array(p.get(name, [0.0] * n), n, f"{key}[{k}].{name}") for k, p in enumerate(points)])
        for name, n in fields
    ]
    return times, values


def parse_trajectory(data: dict, n_internal: int = 6) -> TrajectorySpec:
    """Validate a trajectory dict (the JSON file's content) into a :class:`TrajectorySpec`.

    Strict: unknown keys at any level are refused (with the valid ones listed), values
    must have the documented types, sizes and ranges (caps: :data:`MAX_WAYPOINTS`
    waypoints per section, times in [0, :data:`MAX_TIME_S`] s at least
    :data:`MIN_SPACING_S` apart, values within :data:`MAX_ABS_VALUE`).

    Args:
        data: The file's content (a dict).
        n_internal: Size of the internal wrench, 6(L-1).
    """
    if not isinstance(data, dict):
        raise TrajectoryError(f"a trajectory must be a JSON object, got {type(data).__name__}")
    if isinstance(n_internal, bool) or not isinstance(n_internal, int) or not 0 <= n_internal <= 6 * 31:
        raise TrajectoryError(f"n_internal must be 6(L - 1) for 1 <= L <= 32, got {_echo(n_internal)}")
    extra = [k for k in data if k not in TOP_KEYS]
    if extra:
        raise TrajectoryError(f"unknown trajectory key {_echo(extra[0])}; valid keys: {list(TOP_KEYS)}")
    for key in ("name", "description"):
        v = data.get(key, "")
        if not isinstance(v, str) or len(v) > MAX_TEXT:
            raise TrajectoryError(
                f"'{key}' must be a string of at most {MAX_TEXT} characters, got {_echo(v)}"
            )
    frame = data.get("object_frame", "world")
    if frame not in ("world", "platform"):
        raise TrajectoryError(f"object_frame must be 'world' or 'platform', got {_echo(frame)}")
    wframe = data.get("internal_wrench_frame", "world")
    if wframe not in INTERNAL_WRENCH_FRAMES:
        raise TrajectoryError(f"internal_wrench_frame must be 'world' or 'object', got {_echo(wframe)}")
    ot, (op, orot) = _section(data, "object", (("position", 3), ("rotation", 3)))
    pt, (pp,) = _section(data, "platform", (("pose", 3),))
    w = data.get("internal_wrench", [0.0] * n_internal)
    if isinstance(w, list) and w and isinstance(w[0], dict):
        wt, (ww,) = _section(data, "internal_wrench", (("wrench", n_internal),))
    else:
        wt = np.array([0.0])
        ww = _as_array(w, n_internal, "internal_wrench")[None, :]
    contact = None
    if "contact" in data:
        from .contact import parse_contact

        contact = parse_contact(data["contact"])
    return TrajectorySpec(frame, ot, op, orot, pt, pp, wt, ww, wframe, contact)


def _no_duplicates(pairs):
    seen = {}
    for k, v in pairs:
        if k in seen:
            raise TrajectoryError(f"duplicate key {_echo(k)} in a JSON object (each key once)")
        seen[k] = v
    return seen


def _no_constant(name):
    raise TrajectoryError(f"{name} is not a number JSON allows (give a finite number)")


#: A JSON string, or an unterminated one up to the end of the input (no backtracking).
_STRING = re.compile(rb'"(?:[^"\\]++|\\.)*+"?', re.DOTALL)


def _nesting_depth(raw: bytes) -> int:
    """Deepest nesting of [ and { outside strings, in time linear in ``len(raw)``.

    Each string is removed by one match that never backtracks (possessive repeats) and
    that runs to the end of the input when the string is unterminated, so the scan of a
    long run of escaped quotes is one pass (a plain ``"(?:[^"\\]|\\.)*"`` would retry
    from every quote: quadratic). An unterminated string is then refused by the parser.
    """
    text = _STRING.sub(b"", raw)
    b = np.frombuffer(text, dtype=np.uint8)
    step = ((b == ord("[")) | (b == ord("{"))).astype(np.int64) - ((b == ord("]")) | (b == ord("}"))).astype(
        np.int64
    )
    return int(np.cumsum(step).max()) if len(step) else 0


def loads_strict(raw: bytes, where: str):
    """Parse JSON bytes strictly: UTF-8, size and depth capped, no duplicate keys, no NaN.

    Raises :class:`TrajectoryError` naming ``where`` and the problem.
    """
    if len(raw) > MAX_FILE_BYTES:
        raise TrajectoryError(f"{where} has {len(raw)} bytes, more than the cap of {MAX_FILE_BYTES} bytes")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise TrajectoryError(f"{where} is not valid UTF-8 (byte {exc.start})") from exc
    depth = _nesting_depth(raw)
    if depth > MAX_DEPTH:
        raise TrajectoryError(
            f"{where} nests arrays or objects {depth} deep, more than the cap of {MAX_DEPTH}"
        )
    try:
        return json.loads(text, object_pairs_hook=_no_duplicates, parse_constant=_no_constant)
    except TrajectoryError as exc:  # from the hooks
        raise TrajectoryError(f"{where}: {exc}") from exc
    except json.JSONDecodeError as exc:
        raise TrajectoryError(f"{where} is not valid JSON: {exc.msg} (line {exc.lineno})") from exc
    except (ValueError, RecursionError) as exc:  # e.g. an integer of more than 4300 digits
        raise TrajectoryError(f"{where} is not valid JSON: {_echo(str(exc))}") from exc


def load_trajectory(path: str | Path, n_internal: int = 6) -> TrajectorySpec:
    """Read and validate a JSON trajectory file (see :func:`loads_strict`,
    :func:`parse_trajectory`)."""
    path = Path(path)
    where = f"trajectory file {_echo(str(path))}"
    raw = read_regular(path, where, TrajectoryError, MAX_FILE_BYTES)
    return parse_trajectory(loads_strict(raw, where), n_internal)


def paper_scenario_path() -> Path:
    """The shipped paper scenario (``mobicoop/data/paper_scenario.json``)."""
    return Path(str(resources.files("mobicoop") / "data" / "paper_scenario.json"))
