"""Load distributions (mobicoop.kernels.distribution): properties, hand-worked cases and an
independent LP for the infeasible QP (the compiled forms against the readable reference:
tests/test_reference.py). Fixed seeds; tolerances at each assert."""

import numpy as np
import pytest

from mobicoop import distribution as dist
from mobicoop.exceptions import ConfigurationError
from mobicoop.kernels import torque_aware as qp
from mobicoop.kernels.grasp import grasp_map, grasp_map_bar, internal_basis

NAMES = ("equal", "min-norm", "non-squeezing")
SPLIT = {
    "equal": dist.split_equal,
    "min-norm": dist.split_min_norm,
    "non-squeezing": dist.split_non_squeezing,
}
INTERNAL = {
    "equal": dist.internal_equal,
    "min-norm": dist.internal_min_norm,
    "non-squeezing": dist.internal_non_squeezing,
}


def random_case(rng, L):
    s = rng.normal(scale=0.4, size=(L, 3))
    f_b = np.concatenate([rng.normal(scale=50.0, size=3), rng.normal(scale=10.0, size=3)])
    f_int = rng.normal(scale=20.0, size=6 * (L - 1))
    return s, f_b, f_int


# ----------------------------------------------------------------------------- properties
@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("L", [1, 2, 3, 4])
def test_split_realises_object_wrench_and_internal_inverts_it(name, L):
    rng = np.random.default_rng(100 + L)
    for _ in range(5):
        s, f_b, f_int = random_case(rng, L)
        f_h = SPLIT[name](f_b, f_int, s)
        assert f_h.shape == (6 * L,)
        np.testing.assert_allclose(grasp_map(s) @ f_h, f_b, rtol=0, atol=1e-10)
        back = INTERNAL[name](f_h.reshape(L, 6), s)
        assert back.shape == (6 * (L - 1),)
        np.testing.assert_allclose(back, f_int, rtol=0, atol=1e-10)


def test_equal_internal_is_the_reports_measured_form():
    # L = 2: f_int = (W_1 f_h1 - W_2 f_h2) / 2 (docs/errata.md, item 4)
    rng = np.random.default_rng(3)
    s = rng.normal(size=(2, 3))
    f_h = rng.normal(size=(2, 6))
    Wb = grasp_map_bar(s)
    want = (Wb[:6, :6] @ f_h[0] - Wb[6:, 6:] @ f_h[1]) / 2
    np.testing.assert_allclose(dist.internal_equal(f_h, s), want, rtol=0, atol=1e-12)


def test_non_squeezing_with_unit_virtual_inertia_is_min_norm():
    # rho = 1 m: the Erhart-Hirche metric is the identity, so the two coincide for any
    # grasp geometry, also with the COM far from the grasp centroid
    assert dist.VIRTUAL_INERTIA_RADIUS_M == 1.0
    rng = np.random.default_rng(5)
    for L in (1, 2, 3, 4):
        s, f_b, f_int = random_case(rng, L)
        s = s + np.array([0.3, -0.2, 0.1])  # centroid away from the COM
        np.testing.assert_allclose(
            dist.split_non_squeezing(f_b, f_int, s), dist.split_min_norm(f_b, f_int, s), rtol=0, atol=1e-10
        )


@pytest.mark.parametrize("L", [1, 2, 3, 4])
def test_non_squeezing_split_has_zero_internal_loading(L):
    rng = np.random.default_rng(300 + L)
    s, f_b, _ = random_case(rng, L)
    f_h = dist.split_non_squeezing(f_b, np.zeros(6 * (L - 1)), s).reshape(L, 6)
    force, moment = dist.internal_loading(f_h, s)
    assert force <= 1e-10 and moment <= 1e-10


def test_dispatchers_and_codes():
    rng = np.random.default_rng(7)
    s, f_b, f_int = random_case(rng, 3)
    assert tuple(dist.DISTRIBUTION_CODES) == dist.DISTRIBUTIONS
    for name in dist.DISTRIBUTIONS:
        code = dist.distribution_code(name)
        ref = "non-squeezing" if name == "qp" else name  # qp: internal = non-squeezing's
        f_h = dist.split(code, f_b, f_int, s)
        np.testing.assert_array_equal(f_h, SPLIT[ref](f_b, f_int, s))
        np.testing.assert_array_equal(
            dist.internal(code, f_h.reshape(3, 6), s), INTERNAL[ref](f_h.reshape(3, 6), s)
        )
    with pytest.raises(ValueError, match="unknown load-distribution code"):
        dist.split(9, f_b, f_int, s)


@pytest.mark.parametrize("bad", ["Equal", "minnorm", "", None, 3])
def test_bad_names_refused(bad):
    with pytest.raises(ConfigurationError) as err:
        dist.check_distribution(bad)
    for name in dist.DISTRIBUTIONS:
        assert name in str(err.value)


def test_good_names_accepted():
    for name in dist.DISTRIBUTIONS:
        assert dist.check_distribution(name) == name


# ----------------------------------------------------------------------------- hand-worked
M_BLOCK, G0, HALF = 10.0, 9.81, 0.25  # the paper's block: 10 kg, grasps 0.25 m either side
S_SYM = np.array([[HALF, 0.0, 0.0], [-HALF, 0.0, 0.0]])  # symmetric about the COM, world x
F_REST = np.array([0.0, 0.0, M_BLOCK * G0, 0.0, 0.0, 0.0])  # f_b = -m g at rest


def test_non_squeezing_block_at_rest_by_hand():
    f_h = dist.split_non_squeezing(F_REST, np.zeros(6), S_SYM).reshape(2, 6)
    # each gripper carries m g / 2 = 49.05 N upward and no moment
    np.testing.assert_allclose(f_h, [[0, 0, 49.05, 0, 0, 0]] * 2, rtol=0, atol=1e-12)
    force, moment = dist.internal_loading(f_h, S_SYM)
    assert force <= 1e-12 and moment <= 1e-12
    assert dist.gripper_moment_max(f_h) <= 1e-12
    # in the report's (equal) definition this is NOT zero internal wrench: the moment part
    # (s_1 - s_2) x f / 2 = 0.5 x_hat x 49.05 z_hat / 2 = -12.2625 y_hat
    np.testing.assert_allclose(dist.internal_equal(f_h, S_SYM), [0, 0, 0, 0, -12.2625, 0], rtol=0, atol=1e-12)


def test_equal_block_at_rest_bends_by_hand():
    f_h = dist.split_equal(F_REST, np.zeros(6), S_SYM).reshape(2, 6)
    # n_i = -s_i x f / 2: |n_i| = 0.25 m x 49.05 N = 12.2625 N m, opposite on the two sides
    np.testing.assert_allclose(
        f_h, [[0, 0, 49.05, 0, 12.2625, 0], [0, 0, 49.05, 0, -12.2625, 0]], rtol=0, atol=1e-12
    )
    force, moment = dist.internal_loading(f_h, S_SYM)
    assert force <= 1e-12
    assert moment == pytest.approx(12.2625, abs=1e-12)
    assert dist.gripper_moment_max(f_h) == pytest.approx(12.2625, abs=1e-12)


def test_squeeze_wrench_report_basis_form_and_loading():
    q = dist.squeeze_wrench(2, 1, 2, 30.0, S_SYM)
    # gripper 2 lies along -x of gripper 1, so the push direction u is -x
    np.testing.assert_allclose(q, [-30.0, 0, 0, 0, 0, 0], rtol=0, atol=1e-12)
    # a squeeze is symmetric in (i, j)
    np.testing.assert_array_equal(dist.squeeze_wrench(2, 2, 1, 30.0, S_SYM), q)
    # gripper 2 along +x of gripper 1: the report's [f, 0, 0, 0, 0, 0]
    np.testing.assert_allclose(
        dist.squeeze_wrench(2, 1, 2, 30.0, -S_SYM), [30.0, 0, 0, 0, 0, 0], rtol=0, atol=1e-12
    )
    # the same coordinates add the same squeeze forces in every distribution (W f_h = 0)
    f_sq = [[-30.0, 0, 0, 0, 0, 0], [30.0, 0, 0, 0, 0, 0]]
    for name in NAMES:
        added = SPLIT[name](F_REST, q, S_SYM) - SPLIT[name](F_REST, np.zeros(6), S_SYM)
        np.testing.assert_allclose(added.reshape(2, 6), f_sq, rtol=0, atol=1e-12)
    f_ns = dist.split_non_squeezing(F_REST, q, S_SYM).reshape(2, 6)
    force, moment = dist.internal_loading(f_ns, S_SYM)
    assert force == pytest.approx(30.0, abs=1e-12) and moment <= 1e-12


def test_squeeze_wrench_three_arms_is_internal():
    rng = np.random.default_rng(11)
    s = rng.normal(scale=0.3, size=(3, 3))
    q = dist.squeeze_wrench(3, 1, 3, 12.0, s)
    assert q.shape == (12,)
    f_h = dist.split_equal(np.zeros(6), q, s).reshape(3, 6)
    u = (s[2] - s[0]) / np.linalg.norm(s[2] - s[0])
    np.testing.assert_allclose(
        f_h, [[*(12 * u), 0, 0, 0], [0] * 6, [*(-12 * u), 0, 0, 0]], rtol=0, atol=1e-12
    )


@pytest.mark.parametrize(
    "args", [(1, 1, 2, 1.0), (2, 1, 1, 1.0), (2, 0, 2, 1.0), (2, 1, 3, 1.0), (2, 1, 2, float("nan"))]
)
def test_squeeze_wrench_bad_input(args):
    with pytest.raises(ConfigurationError):
        dist.squeeze_wrench(*args, np.zeros((args[0], 3)) + np.arange(args[0])[:, None])


# ----------------------------------------------------------------------------- torque-aware QP
def qp_case(seed, L=2, nr=15):
    rng = np.random.default_rng(seed)
    s = rng.normal(scale=0.3, size=(L, 3))
    J = rng.normal(scale=0.5, size=(6 * L, nr))
    tau_o = rng.normal(scale=5.0, size=nr)
    return s, J, tau_o


def test_qp_equals_min_norm_when_no_limit_is_active():
    s, J, tau_o = qp_case(1)
    f_b = F_REST + np.array([3.0, -2.0, 1.0, 0.5, -0.4, 0.3])
    f_mn = dist.split_min_norm(f_b, np.zeros(6), s)
    lim = np.abs(J.T @ f_mn + tau_o) + 5.0  # every limit 5 N m away
    for always in (False, True):  # fast path and through proxsuite
        solver = qp.TorqueAwareSplit(always_solve=always)
        res = solver(f_b, np.zeros(6), s, J, tau_o, lim)
        assert res.feasible and res.solved and res.max_violation == 0.0
        np.testing.assert_allclose(res.f_h, f_mn, rtol=0, atol=1e-6)  # solver tolerance
        assert solver.qp_solves == int(always)


def test_qp_respects_limits_and_object_wrench():
    s, J, tau_o = qp_case(2)
    f_b = F_REST + np.array([5.0, 0.0, -3.0, 1.0, 0.0, -0.5])
    f_ref = dist.split_non_squeezing(f_b, np.zeros(6), s)
    tau_ref = J.T @ f_ref + tau_o
    # limits met by a known split f* = f_ref + Z y0 (so feasible), but not by f_ref
    Z = np.linalg.solve(grasp_map_bar(s), internal_basis(2))
    y0 = np.random.default_rng(20).normal(scale=20.0, size=6)
    tau_star = J.T @ (f_ref + Z @ y0) + tau_o
    lim = np.abs(tau_star) + 0.1
    over = np.abs(tau_ref) > lim
    assert over.sum() >= 2  # limits active at the reference
    solver = qp.TorqueAwareSplit()
    res = solver(f_b, np.zeros(6), s, J, tau_o, lim)
    assert res.solved and res.feasible
    assert solver.qp_solves == 1
    tau = J.T @ res.f_h + tau_o
    assert np.all(np.abs(tau) <= lim)  # the margin covers the solver tolerance
    np.testing.assert_allclose(grasp_map(s) @ res.f_h, f_b, rtol=0, atol=1e-10)
    # no farther from the reference than the feasible split we built (it is the closest)
    assert np.linalg.norm(res.f_h - f_ref) <= np.linalg.norm(Z @ y0) + 1e-9
    # in this case the joints over their limit at f_ref end on it (less the 1e-5 margin)
    np.testing.assert_allclose(np.abs(tau[over]), lim[over], rtol=0, atol=2e-5)
    # warm-started second call on the same problem gives the same answer
    res2 = solver(f_b, np.zeros(6), s, J, tau_o, lim)
    np.testing.assert_allclose(res2.f_h, res.f_h, rtol=0, atol=1e-6)


def test_qp_infeasible_returns_flag_and_least_violating_solution():
    from scipy.optimize import linprog

    s, J, tau_o = qp_case(3)
    f_b = F_REST
    lim = np.full(15, 0.05)  # far too weak to hold 98 N
    res = qp.TorqueAwareSplit()(f_b, np.zeros(6), s, J, tau_o, lim)
    assert res.solved and not res.feasible and res.max_violation > 1.0
    np.testing.assert_allclose(grasp_map(s) @ res.f_h, f_b, rtol=0, atol=1e-10)
    tau = J.T @ res.f_h + tau_o
    total = np.maximum(np.abs(tau) - lim, 0).sum()
    assert res.max_violation == pytest.approx(np.max(np.abs(tau) - lim), abs=1e-12)
    # the least total violation, by an independent LP (HiGHS) over the same wrenches
    f_ref = dist.split_non_squeezing(f_b, np.zeros(6), s)
    Z = np.linalg.solve(grasp_map_bar(s), internal_basis(2))
    A = J.T @ Z
    t0 = J.T @ f_ref + tau_o
    nr, ny = 15, 6
    I = np.eye(nr)
    A_ub = np.block([[A, -I], [-A, -I]])
    b_ub = np.concatenate([lim - t0, lim + t0])
    lp = linprog(
        np.concatenate([np.zeros(ny), np.ones(nr)]),
        A_ub=A_ub,
        b_ub=b_ub,
        bounds=[(None, None)] * ny + [(0, None)] * nr,
        method="highs",
    )
    assert lp.status == 0
    assert total == pytest.approx(lp.fun, rel=1e-6)


def test_qp_single_arm_has_no_freedom():
    s, J, tau_o = qp_case(4, L=1, nr=9)
    f_b = F_REST
    f_ref = dist.split_non_squeezing(f_b, np.zeros(0), s)
    tau = J.T @ f_ref + tau_o
    res = qp.qp_split(f_b, np.zeros(0), s, J, tau_o, np.abs(tau) + 1.0)
    assert res.feasible and res.max_violation == 0.0
    np.testing.assert_array_equal(res.f_h, f_ref)
    lim = np.abs(tau)
    lim[0] -= 2.0
    res = qp.qp_split(f_b, np.zeros(0), s, J, tau_o, lim)
    assert not res.feasible and res.max_violation == pytest.approx(2.0, abs=1e-9)


def test_qp_never_raises_on_bad_cycle():
    s, J, tau_o = qp_case(5)
    res = qp.qp_split(F_REST, np.zeros(6), s, J, tau_o * np.nan, np.ones(15))
    assert not res.feasible and not res.solved


def test_qp_bad_settings_refused():
    with pytest.raises(ConfigurationError):
        qp.TorqueAwareSplit(torque_weight=-1.0)
    with pytest.raises(ConfigurationError):
        qp.TorqueAwareSplit(slack_penalty=0.0)


def test_non_squeezing_off_centre_block_by_hand():
    # grasps at x = +0.3 and -0.1 m: centroid c = 0.1 m from the COM, r_i = +-0.2 m.
    # Weight 98.1 N up: moment about c, n_c = -c x f = 9.81 N m about +y;
    # J_c(yy) = 2 rho^2 + 2 (0.2)^2 = 2.08 m^2, alpha = 9.81 / 2.08 about +y;
    # f_iz = 49.05 - alpha r_i (y x x = -z), n_i = rho^2 alpha about +y (rho = 1 m)
    s = np.array([[0.3, 0.0, 0.0], [-0.1, 0.0, 0.0]])
    alpha = 9.81 / 2.08
    f_h = dist.split_non_squeezing(F_REST, np.zeros(6), s).reshape(2, 6)
    np.testing.assert_allclose(
        f_h,
        [[0, 0, 49.05 - 0.2 * alpha, 0, alpha, 0], [0, 0, 49.05 + 0.2 * alpha, 0, alpha, 0]],
        rtol=0,
        atol=1e-12,
    )


def test_dispatchers_callable_from_compiled_code():
    from numba import njit

    @njit
    def cycle(code, f_b, f_int, s):  # what a controller's compiled cycle does
        f_h = dist.split(code, f_b, f_int, s)
        return f_h, dist.internal(code, f_h.reshape(s.shape[0], 6), s)

    rng = np.random.default_rng(13)
    s, f_b, f_int = random_case(rng, 3)
    for name in dist.DISTRIBUTIONS:
        f_h, back = cycle(dist.distribution_code(name), f_b, f_int, s)
        np.testing.assert_allclose(grasp_map(s) @ f_h, f_b, rtol=0, atol=1e-10)
        np.testing.assert_allclose(back, f_int, rtol=0, atol=1e-10)


def test_qp_accepts_unlimited_joints():
    # the platform joints have no torque limit in the URDF: inf means "no constraint"
    s, J, tau_o = qp_case(2)
    f_b = F_REST + np.array([5.0, 0.0, -3.0, 1.0, 0.0, -0.5])
    f_ref = dist.split_non_squeezing(f_b, np.zeros(6), s)
    Z = np.linalg.solve(grasp_map_bar(s), internal_basis(2))
    y0 = np.random.default_rng(20).normal(scale=20.0, size=6)
    lim = np.abs(J.T @ (f_ref + Z @ y0) + tau_o) + 0.1
    lim[:3] = np.inf
    res = qp.TorqueAwareSplit()(f_b, np.zeros(6), s, J, tau_o, lim)
    assert res.solved and res.feasible
    assert np.all(np.abs(J.T @ res.f_h + tau_o) <= lim)
    lim[5] = np.nan  # a NaN limit is a bad cycle, not an exception
    res = qp.TorqueAwareSplit()(f_b, np.zeros(6), s, J, tau_o, lim)
    assert not res.solved and not res.feasible


def test_qp_warm_started_sequence_agrees_with_cold_solves():
    # a run of changing cycles (wrench, Jacobian, limits; feasible and infeasible ones)
    # through one warm-started solver vs a fresh solver per cycle
    s, J, tau_o = qp_case(6)
    rng = np.random.default_rng(60)
    Z = np.linalg.solve(grasp_map_bar(s), internal_basis(2))
    warm = qp.TorqueAwareSplit()
    for k in range(12):
        Jk = J + 0.05 * rng.normal(size=J.shape)
        f_b = F_REST + rng.normal(scale=3.0, size=6)
        f_ref = dist.split_non_squeezing(f_b, np.zeros(6), s)
        lim = np.abs(Jk.T @ (f_ref + Z @ rng.normal(scale=20.0, size=6)) + tau_o) + 0.1
        if k in (5, 6, 9):
            lim = lim * 0.05  # infeasible cycles
        a = warm(f_b, np.zeros(6), s, Jk, tau_o, lim)
        b = qp.TorqueAwareSplit()(f_b, np.zeros(6), s, Jk, tau_o, lim)
        assert a.solved and b.solved and a.feasible == b.feasible == (k not in (5, 6, 9))
        # same optimum to solver accuracy (eps_abs 1e-6 on the residuals; a warm start may
        # stop up to ~0.01 N away along a flat direction of the cost)
        viol = [np.maximum(np.abs(Jk.T @ r.f_h + tau_o) - lim, 0).sum() for r in (a, b)]
        cost = [0.5 * np.sum((r.f_h - f_ref) ** 2) for r in (a, b)]
        assert viol[0] == pytest.approx(viol[1], rel=1e-6, abs=1e-9)
        assert cost[0] == pytest.approx(cost[1], rel=1e-3)
        np.testing.assert_allclose(a.f_h, b.f_h, rtol=0, atol=0.05)
    assert warm.soft_solves >= 3


def test_qp_torque_weight_lowers_torque_usage():
    s, J, tau_o = qp_case(7)
    f_b = F_REST
    f_ref = dist.split_non_squeezing(f_b, np.zeros(6), s)
    lim = np.abs(J.T @ f_ref + tau_o) + 50.0  # nothing active
    lim[:3] = np.inf
    plain = qp.TorqueAwareSplit()(f_b, np.zeros(6), s, J, tau_o, lim)
    weighted = qp.TorqueAwareSplit(torque_weight=1e4)(f_b, np.zeros(6), s, J, tau_o, lim)
    usage = [np.sum(((J.T @ r.f_h + tau_o)[3:] / lim[3:]) ** 2) for r in (plain, weighted)]
    assert weighted.feasible and usage[1] < 0.9 * usage[0]
    np.testing.assert_allclose(grasp_map(s) @ weighted.f_h, f_b, rtol=0, atol=1e-10)


def test_at_rest_non_squeezing_loads_nothing_and_equal_bends():
    """The distribution issue's target at rest (the paper system held still, exact model,
    the hold before t = 0 and after): non-squeezing <= 0.1 N / 0.1 N m of internal loading
    and gripper moment; the report's equal split shows its bending moment (about 12 N m)."""
    import mobicoop

    still = {"object": [{"t": 0}], "platform": [{"t": 0}]}
    ns = mobicoop.run_scenario(load_distribution="non-squeezing", trajectory=still, duration_s=0.3)
    m = ns.metrics()
    assert m["internal_loading_force_max_N"] <= 0.1 and m["internal_loading_moment_max_Nm"] <= 0.1
    assert m["gripper_moment_max_Nm"] <= 0.1 and m["torque_feasible"]
    eq = mobicoop.run_scenario(load_distribution="equal", trajectory=still, duration_s=0.3).metrics()
    assert 11.0 < eq["internal_loading_moment_max_Nm"] < 13.5 and not eq["torque_feasible"]
