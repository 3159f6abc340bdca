"""Sections of ``report.md`` beyond the claims: the run tables, a real robot's effort
limits, force control with a limit active, rigid against compliant grasps, the gains and
the load distributions. Each function reads ``summary.json``'s numbers and returns lines.
"""

from __future__ import annotations

from .cells import num, seed_range, stat, verdicts
from .paper_runs import LIMITED_RUNS

__all__ = [
    "COLS",
    "run_table",
    "limits_text",
    "grasp_section",
    "limited_section",
    "gains_section",
    "distributions_section",
]

COLS = (
    ("object pos. max [mm]", "object_position_error_max_m", 1e3),
    ("object orient. max [mrad]", "object_orientation_error_max_rad", 1e3),
    ("platform pos. max [mm]", "platform_position_error_max_m", 1e3),
    ("internal force max [N]", "internal_force_error_max_N", 1.0),
    ("internal moment max [N m]", "internal_moment_error_max_Nm", 1.0),
    ("torque use max [-]", "torque_usage_max", 1.0),
    ("torque feasible", "torque_feasible", 1.0),
)


def limits_text(runs: dict) -> str:
    """Which of the report's results survive the PUMA's real effort limits, in words,
    from the runs (the torque use of the report's own runs, and what applying the limits
    does)."""

    def usage(n):
        return stat(runs.get(n), "torque_usage_max", "max")

    def verdicts_of(n):
        return verdicts(runs.get(n))

    parts = []
    for label, base in (
        ("dynamic (Fig. 4)", "dynamic_30"),
        ("kinematic ¼ speed (Fig. 5)", "kinematic_quarter_30"),
    ):
        u = usage(base)
        if u is None:
            continue
        feas = "within" if u <= 1.0 else "beyond"
        parts.append(
            f"The report's {label} run needs up to {num(u, 1, 3)}× an effort limit "
            f"({feas} the ratings, worst seed) with the report's equal split. With the "
            f"limits applied (saturate) it is {verdicts_of(base + '_saturate')} "
            "(internal force error up to "
            f"{seed_range(runs.get(base + '_saturate'), 'internal_force_error_max_N')} N); "
            f"with the torque-aware QP under the same limits it is "
            f"{verdicts_of(base + '_qp_saturate')} with torque use "
            f"{seed_range(runs.get(base + '_qp_saturate'), 'torque_usage_max')} and object error "
            f"{seed_range(runs.get(base + '_qp_saturate'), 'object_position_error_max_m', 1e3)} mm."
        )
    parts.append(
        "So the report's tracking results survive the real limits only with a distribution "
        "that does not bend the object (the equal split's bending moments load joint 5 "
        "beyond its 20.1 N m rating at rest); its stability claims above are for the "
        "unlimited actuators the report assumed."
    )
    return " ".join(parts)


_GRASP_COLS = (
    ("object pos. max [mm]", "object_position_error_max_m", 1e3),
    ("internal force max [N]", "internal_force_error_max_N", 1.0),
    ("internal moment max [N m]", "internal_moment_error_max_Nm", 1.0),
    ("grasp slip margin min [-]", "grasp_slip_margin_min", 1.0),
    ("torque use max [-]", "torque_usage_max", 1.0),
    ("contact force error max [N]", "contact_force_error_max_N", 1.0),
)


def grasp_section(runs: dict) -> list[str]:
    """report.md's comparison of the three controllers on rigid and compliant grasps."""
    from ..sim.compliance import DEFAULT_STIFFNESS

    def seeds_of(m):  # the seed whose metrics the run's top level holds
        return (m.get("seeds") or [0])[0]

    lines = [
        "## Rigid and compliant grasps, three controllers",
        "",
        "±30 % inertia errors, 1 kHz, the default settle. Rigid grasps are the report's "
        "loops; compliant grasps are 6-D spring-dampers between gripper and object "
        f"(`--grasp compliant`, stiffness {', '.join(f'{k:.3g}' for k in DEFAULT_STIFFNESS)} "
        "N/m and N m/rad per grasp-frame axis, derived for two 60 mm rubber pads in "
        "`mobicoop.model.grasp_model`). The impedance controller (`--controller impedance`) servoes "
        "each gripper on its own encoders with an internal impedance and tracks a contact "
        "force with an object-level impedance. The slip margin is 1 unloaded, 0 at the pads' "
        "friction-cone, centre-of-pressure or torsion limit (friction 0.8, grip 800 N). The "
        "contact task presses the object on a wall with 20 N while lifting it 10 cm in 4 s "
        "(settled 1 s in contact; `mobicoop/data/contact_scenario.json`, figure "
        "`fig_contact_task.png`).",
        "",
        "| run | verdict (per seed) | " + " | ".join(c[0] for c in _GRASP_COLS) + " |",
        "|---|---|" + "---|" * len(_GRASP_COLS),
    ]
    rows = [
        ("paper, dynamic, rigid", "dynamic_30"),
        ("paper, dynamic, compliant", "dynamic_30_compliant"),
        ("paper, dynamic, compliant ×10 stiffness", "dynamic_30_compliant_stiff10"),
        ("paper, kinematic (full speed), rigid", "kinematic_full_30"),
        ("paper, kinematic (full speed), compliant", "kinematic_full_30_compliant"),
        ("paper, impedance, rigid", "impedance_30"),
        ("paper, impedance, compliant", "impedance_30_compliant"),
        ("fast, dynamic, rigid", "fast_dynamic_30"),
        ("fast, dynamic, compliant", "fast_dynamic_30_compliant"),
        ("fast, kinematic, rigid", "fast_kinematic_30"),
        ("fast, kinematic, compliant", "fast_kinematic_30_compliant"),
        ("fast, impedance, rigid", "fast_impedance_30"),
        ("fast, impedance, compliant", "fast_impedance_30_compliant"),
        ("contact task, impedance, rigid", "contact_impedance_rigid"),
        ("contact task, impedance, compliant", "contact_impedance_compliant"),
        ("contact task, dynamic, rigid", "contact_dynamic_rigid"),
        ("contact task, dynamic, compliant", "contact_dynamic_compliant"),
    ]
    for label, n in rows:
        m = runs.get(n)
        if not m or "skipped" in m:
            continue
        cells = [seed_range(m, key, sc) for _, key, sc in _GRASP_COLS]
        lines.append(f"| {label} | {verdicts(m)} | " + " | ".join(cells) + " |")
    words = []
    d, i = runs.get("dynamic_30_compliant"), runs.get("impedance_30_compliant")
    if d and "skipped" not in d:
        words.append(
            f"The report's dynamic controller on the default compliant grasps is {verdicts(d)}"
            + (f" (seed {seeds_of(d)}: {d.get('verdict_reason')})" if d.get("verdict_reason") else "")
            + "; with ten times the stiffness it is "
            f"{verdicts(runs.get('dynamic_30_compliant_stiff10'))}."
        )
    if i and "skipped" not in i:
        words.append(
            f"The impedance controller on compliant grasps is {verdicts(i)} with object error "
            f"{seed_range(i, 'object_position_error_max_m', 1e3)} mm."
        )
    c = runs.get("contact_impedance_compliant")
    if c and "skipped" not in c:
        words.append(
            "In the contact task it holds the 20 N with a contact-force error of "
            f"{seed_range(c, 'contact_force_error_max_N')} N; the dynamic controller, which has no "
            "force loop toward the environment, misses it by "
            f"{seed_range(runs.get('contact_dynamic_rigid'), 'contact_force_error_max_N')} N on rigid "
            f"grasps and is {verdicts(runs.get('contact_dynamic_compliant'))} on compliant ones."
        )
    if words:
        lines += ["", " ".join(words)]
    return lines


def limited_section(runs: dict) -> list[str]:
    """report.md's rows with a limit active (the PUMA's effort limits applied), in words
    and as a table: what the back-calculation anti-windup and the QP's fallback do."""
    lines = [
        "## Force control with a limit active",
        "",
        "The PUMA's effort limits applied (`--torque-limits saturate`), dynamic controller, "
        "±30 %, 1 kHz: the paper scenario with an internal wrench the joints cannot "
        "deliver (a 30 N m twist about the grasp line, which joint 6, rated 21.3 N m, "
        "carries; an 80 N squeeze), under each distribution, the fast scenario, and the "
        "report's runs with its equal split (which asks joint 5 for 1.2 of its rating at "
        "rest). The internal-wrench servo unwinds by back-calculation: its integral is "
        "driven back by the part of its command the limits block, computed from the "
        "controller's own command, limits and Jacobians (`mobicoop.controllers.force_servo`). "
        "Errors are against the desired internal wrench, so an unrealisable request shows "
        "as the part of it that was not delivered.",
        "",
        "| run | verdict (per seed) | saturated instants [-] | torque use max [-] | "
        "internal force error max [N] | internal moment error max [N m] | "
        "QP fallback cycles | object pos. max [mm] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    names = [
        *LIMITED_RUNS,
        "dynamic_30_saturate",
        "kinematic_quarter_30_saturate",
        "dynamic_30_qp_saturate",
        "kinematic_quarter_30_qp_saturate",
    ]
    for n in names:
        m = runs.get(n)
        if not m or "skipped" in m:
            continue
        lines.append(
            f"| {n} | {verdicts(m)} | {seed_range(m, 'torque_saturated_fraction')} | "
            f"{seed_range(m, 'torque_usage_max')} | {seed_range(m, 'internal_force_error_max_N')} | "
            f"{seed_range(m, 'internal_moment_error_max_Nm')} | "
            f"{seed_range(m, 'allocation_fallback_cycles')} | "
            f"{seed_range(m, 'object_position_error_max_m', 1e3)} |"
        )
    words = []
    q = runs.get("dynamic_30_twist30_qp_saturate")
    e = runs.get("dynamic_30_twist30_equal_saturate")
    if q and "skipped" not in q and e and "skipped" not in e:
        words.append(
            "With the twist the QP keeps every command within the limits (torque use "
            f"{seed_range(q, 'torque_usage_max')}) and gives up the part of the twist joint 6 "
            f"cannot carry ({seed_range(q, 'internal_moment_error_max_Nm')} N m of the 30 N m); "
            "its internal force stays at "
            f"{seed_range(q, 'internal_force_error_max_N')} N. The equal split under the same "
            f"limits saturates ({seed_range(e, 'torque_saturated_fraction')} of the instants) "
            "and turns the blocked twist into an internal force error of "
            f"{seed_range(e, 'internal_force_error_max_N')} N."
        )
    d = runs.get("dynamic_30_saturate")
    if d and "skipped" not in d:
        words.append(
            "The report's equal split with the limits applied is "
            f"{verdicts(d)}: joint 5 saturates at rest, so the bending moment the split "
            "asks for cannot be delivered and the servo holds the internal wrench where the "
            "wrist is at its limit (internal force error "
            f"{seed_range(d, 'internal_force_error_max_N')} N, moment "
            f"{seed_range(d, 'internal_moment_error_max_Nm')} N m)."
        )
    if words:
        lines += ["", " ".join(words)]
    return lines


def run_table(runs: dict, names) -> list[str]:
    lines = [
        "| run | verdict (per seed) | settle [s] | " + " | ".join(c[0] for c in COLS) + " |",
        "|---|---|---|" + "---|" * len(COLS),
    ]
    for n in names:
        m = runs.get(n)
        if m is None:
            continue
        if "skipped" in m:
            lines.append(f"| {n} | skipped: {m['skipped']} |" + " |" * (len(COLS) + 1))
            continue
        cells = [seed_range(m, key, sc) for _, key, sc in COLS]
        lines.append(f"| {n} | {verdicts(m)} | {num(m.get('settle_s'))} | " + " | ".join(cells) + " |")
    return lines


def gains_section(lim: dict, bounded: dict) -> list[str]:
    """ "Gains and the limits they give": the default gains (mobicoop.controllers.gains)
    beside the limits this run measured and predicted (docs/gains.md points here)."""
    from ..controllers.gains import DynamicGains

    g = DynamicGains()
    pred = lim.get("predicted", {})
    out = [
        "## Gains and the limits they give",
        "",
        f"Default gains (both controllers): ω_n = {g.object_omega:g} rad/s, ζ = {g.object_zeta:g} "
        f"(object and platform servos), K_i = {g.integral:g} s⁻¹ (internal wrench). Limits at "
        "±30 % (worst seed); the settle is the default at each rate.",
        "",
        "| controller | predicted ρ < 1 [Hz] | predicted damped [Hz] | simulated ok [Hz] "
        "| held (seed, s) | simulated bounded [Hz] |",
        "|---|---|---|---|---|---|",
    ]
    for key, label in (
        ("dynamic_min_rate_hz", "dynamic, full speed"),
        ("kinematic_min_rate_hz", "kinematic, ¼ speed, fixed gains"),
        ("kinematic_min_rate_hz_current_gains", "kinematic, ¼ speed, current gains"),
    ):
        c = key.split("_")[0] if key in pred else None
        conf = (lim.get("confirmed") or {}).get(key) or {}
        held = f"{conf.get('seed')}, {num(conf.get('duration_s'))}" if conf else "—"
        out.append(
            f"| {label} | {num(pred.get(f'{c}_rho_min_rate_hz'), 1, 4) if c else '—'} | "
            f"{num(pred.get(key), 1, 4) if c else '—'} | {num(lim.get(key), 1, 4)} | {held} | "
            f"{num(bounded.get(key), 1, 4)} |"
        )
    return out


def distributions_section(runs: dict) -> list[str]:
    """report.md's comparison of the load distributions on the paper scenario."""
    lines = [
        "## Load distributions",
        "",
        "The paper scenario at ±30 % (dynamic controller, 1 kHz) with each distribution of "
        "the object wrench over the grippers (`--load-distribution`): the report's equal "
        "split (eq. 25), the minimum-norm split of the grasp map at the object's centre of "
        "mass, Erhart and Hirche's non-squeezing split (virtual inertia radius 1 m, where it "
        "coincides with the minimum-norm one), and the torque-aware QP (proxsuite; the "
        "non-squeezing split kept within the effort limits). Internal loading is the "
        "Erhart-Hirche internal part of the true grasp wrenches (largest gripper force and "
        "moment): zero when nothing squeezes, stretches, twists or bends the object.",
        "",
        "| distribution | verdict | object pos. max [mm] | internal force error max [N] | "
        "internal loading max [N] / [N m] | gripper moment max [N m] | torque use max [-] | "
        "feasible under the PUMA's limits |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for label, n in (
        ("equal (report)", "dynamic_30_equal"),
        ("min-norm", "dynamic_30_min_norm"),
        ("non-squeezing", "dynamic_30_non_squeezing"),
        ("qp", "dynamic_30_qp"),
        ("qp, limits applied", "dynamic_30_qp_saturate"),
    ):
        m = runs.get(n)
        if not m or "skipped" in m:
            continue
        lines.append(
            f"| {label} | {verdicts(m)} | {seed_range(m, 'object_position_error_max_m', 1e3)} | "
            f"{seed_range(m, 'internal_force_error_max_N')} | "
            f"{seed_range(m, 'internal_loading_force_max_N')} / "
            f"{seed_range(m, 'internal_loading_moment_max_Nm')} | "
            f"{seed_range(m, 'gripper_moment_max_Nm')} | {seed_range(m, 'torque_usage_max')} | "
            f"{seed_range(m, 'torque_feasible')} |"
        )
    return lines
