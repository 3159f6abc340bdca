"""Plotting returns Figures, writes files only when asked, and never touches the session's
matplotlib backend or pyplot's figure registry."""

from __future__ import annotations

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")

from matplotlib.figure import Figure  # noqa: E402

from mobicoop import SimulationResult  # noqa: E402
from mobicoop.show import plotting  # noqa: E402

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _result(n_arms: int = 2, n: int = 50, stable: bool = True) -> SimulationResult:
    """A small synthetic result with the log keys the error plot reads (fixed seed)."""
    rng = np.random.default_rng(0)
    t = np.arange(n) * 1e-3
    k = 6 * (n_arms - 1)
    arrays = {
        "t": t,
        "object_position_error": rng.random(n) * 1e-3,
        "platform_position_error": rng.random(n) * 1e-4,
        "object_orientation_error": rng.random(n) * 1e-3,
        "platform_yaw_error": rng.random(n) * 1e-4,
        "internal_wrench": rng.standard_normal((n, k)),
        "internal_wrench_des": np.zeros((n, k)),
    }
    return SimulationResult(
        arrays=arrays,
        n_arms=n_arms,
        armature=np.zeros(3),
        gravity=np.array([0.0, 0.0, -9.81]),
        stable=stable,
        reason="" if stable else "object position error",
        fail_time_s=None if stable else float(t[-1]),
        wall_time_s=0.0,
        has_desired=True,
        metadata={
            "controller": "dynamic",
            "arm": "puma560",
            "n_arms": n_arms,
            "inertia_error": 0.3,
            "rate_hz": 1000.0,
        },
    )


def _rows():
    rows = []
    for c, speed in (("dynamic", 1.0), ("kinematic", 0.25)):
        for rate in (1000.0, 200.0, 50.0):
            for e in (0.0, 0.3):
                rows.append(
                    {
                        "controller": c,
                        "rate_hz": rate,
                        "inertia_error": e,
                        "seed": 0,
                        "speed": speed,
                        "stable": rate > 50.0,
                        "object_position_error_max_m": 1e-3 * e if rate > 50.0 else None,
                    }
                )
    return rows


@pytest.fixture
def backend_guard():
    """The backend before and after must be the same object name; pyplot must hold no
    figure that plotting created."""
    before = matplotlib.get_backend()
    import matplotlib.pyplot as plt

    n_before = len(plt.get_fignums())
    yield
    assert matplotlib.get_backend() == before
    assert len(plt.get_fignums()) == n_before


def _has_text(fig: Figure, needle: str) -> bool:
    texts = [fig.get_suptitle()]
    texts += [a.get_title() for a in fig.axes]
    return any(needle in s for s in texts)


@pytest.mark.parametrize("n_arms", [2, 3])
def test_plot_errors_returns_a_figure_and_names_the_true_internal_wrench(backend_guard, n_arms, tmp_path):
    fig = plotting.plot_errors(_result(n_arms))
    assert isinstance(fig, Figure)
    assert not list(tmp_path.iterdir()), "no path given: nothing may be written"
    assert _has_text(fig, "true internal force")
    assert _has_text(fig, "N^+ W_bar f_h")
    assert _has_text(fig, "dynamic controller")  # default title from the metadata
    # L = 2: six components; L = 3: one force and one moment norm per consecutive pair
    lines = len(fig.axes[2].get_lines())
    assert lines == (3 if n_arms == 2 else n_arms - 1)


def test_plot_errors_writes_a_png_when_given_a_path(backend_guard, tmp_path):
    path = tmp_path / "errors.png"
    fig = plotting.plot_errors(_result(stable=False), path, title="my run")
    assert isinstance(fig, Figure)
    assert path.read_bytes()[:8] == PNG_MAGIC
    assert "my run (UNSTABLE at t = 0.049 s)" in fig.get_suptitle()
    assert [p.name for p in tmp_path.iterdir()] == ["errors.png"]  # no temp file left


def test_plot_stability_map(backend_guard, tmp_path):
    fig = plotting.plot_stability_map(_rows())
    assert isinstance(fig, Figure)
    titles = [a.get_title() for a in fig.axes]
    assert any(s.startswith("dynamic controller") for s in titles)
    assert any(s.startswith("kinematic controller (speed x0.25)") for s in titles)
    path = tmp_path / "map.png"
    plotting.plot_stability_map(_rows(), path, title="t")
    assert path.read_bytes()[:8] == PNG_MAGIC


def test_plot_stability_map_reads_verdicts_and_csv_strings(backend_guard):
    rows = [
        {
            "controller": "dynamic",
            "rate_hz": "1000",
            "inertia_error": "0.3",
            "speed": "1",
            "stable": "True",
            "verdict": "oscillatory",
            "object_position_error_max_m": "",
        }
    ]
    fig = plotting.plot_stability_map(rows)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels == ["oscillatory"]


def test_plot_trajectories(backend_guard, tmp_path):
    import mobicoop

    system = mobicoop.load_system()
    traj = mobicoop.make_trajectory(system, check=False)
    path = tmp_path / "traj.png"
    fig = plotting.plot_trajectories(traj, path, n=40)
    assert isinstance(fig, Figure)
    assert path.read_bytes()[:8] == PNG_MAGIC
    assert _has_text(fig, "Desired object and platform trajectories")


def test_a_session_backend_stays_in_force(tmp_path):
    """The reported bug: after plotting, the session's own backend is still selected."""
    import subprocess
    import sys

    code = (
        "import matplotlib; matplotlib.use('svg'); import numpy as np\n"
        "from mobicoop.show import plotting\n"
        "rows = [{'controller': 'dynamic', 'rate_hz': 1000.0, 'inertia_error': 0.0,"
        " 'speed': 1.0, 'stable': True, 'object_position_error_max_m': 0.0}]\n"
        "plotting.plot_stability_map(rows)\n"
        "print(matplotlib.get_backend())\n"
    )
    import os
    from pathlib import Path

    root = str(Path(__file__).resolve().parent.parent)  # this source tree, wherever pytest runs
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([root, os.environ.get("PYTHONPATH", "")]))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path, env=env)
    assert out.returncode == 0, out.stderr[-3000:]
    assert out.stdout.strip() == "svg"


def test_plot_trajectories_of_a_run_draws_actual_and_desired(backend_guard, tmp_path):
    n = 30
    result = _result(n=n)
    t = result.arrays["t"]
    yaw = 0.3 * t / t[-1]
    pose = np.zeros((n, 7))
    pose[:, 0] = 0.1 * t
    pose[:, 5], pose[:, 6] = np.sin(yaw / 2), np.cos(yaw / 2)  # quaternion xyzw about z
    R = np.array([[[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]] for a in yaw])
    result.arrays.update(
        object_pose=pose,
        platform_pose=np.column_stack([0.1 * t, np.zeros(n), yaw]),
        object_position_des=pose[:, :3],
        object_rotation_des=R,
        platform_pose_des=np.column_stack([0.1 * t, np.zeros(n), yaw]),
    )
    path = tmp_path / "run.png"
    fig = plotting.plot_trajectories(result, path)
    assert path.read_bytes()[:8] == PNG_MAGIC
    angle = [ln for ln in fig.axes[1].get_lines() if ln.get_label() == "rotation angle (actual)"][0]
    desired = [ln for ln in fig.axes[1].get_lines() if ln.get_label() == "rotation angle (desired)"][0]
    np.testing.assert_allclose(angle.get_ydata(), yaw, atol=1e-12)  # log of the quaternion, rad
    np.testing.assert_allclose(desired.get_ydata(), yaw, atol=1e-12)
    assert _has_text(fig, "motion of the run")


def test_a_results_plot_trajectories_draws_its_run(backend_guard, tmp_path):
    """SimulationResult.plot_trajectories (it raised ImportError on every call): the run's
    object and platform motion and the desired motion it was given, from its own log."""
    import mobicoop

    result = mobicoop.run_scenario(duration_s=0.3, settle_s=0.0)
    path = tmp_path / "run.png"
    fig = result.plot_trajectories(path, title="my run")
    assert isinstance(fig, Figure) and path.read_bytes()[:8] == PNG_MAGIC
    assert _has_text(fig, "my run")
    lines = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    pose = result.object_pose
    for k, lab in enumerate("xyz"):
        actual = lines[f"{lab} - {lab}0 (actual)"]
        np.testing.assert_array_equal(actual.get_xdata(), result.t)
        np.testing.assert_allclose(actual.get_ydata(), pose[:, k] - pose[0, k], rtol=0, atol=1e-15)
        desired = lines[f"{lab} - {lab}0 (desired)"].get_ydata()
        des = result.object_position_des[:, k]
        np.testing.assert_allclose(desired, des - des[0], rtol=0, atol=1e-15)
    # the object really moved along x in these 0.3 s (the paper scenario starts moving)
    assert np.ptp(pose[:, 0]) > 1e-5
    top = {ln.get_label(): ln for ln in fig.axes[3].get_lines()}
    np.testing.assert_allclose(
        top["platform centre (actual)"].get_xdata(), result.platform_pose[:, 0], atol=0
    )
