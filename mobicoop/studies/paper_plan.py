"""What ``mobicoop paper`` runs: the plan of its runs, bisections and holds
(:class:`PaperPlan`; its fast form shortens everything for CI)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["PaperPlan"]


@dataclass(frozen=True)
class PaperPlan:
    """What ``mobicoop paper`` runs (the fast plan shortens everything for CI).

    Attributes:
        duration_s: Simulated time per run (None: the whole trajectory).
        seeds: Error seeds of every run and limit (5; the fast plan: 2).
        map_rates, map_errors: The stability-map grid (seed 0).
        error_range, error_resolution: Bisection of the dynamic controller's largest
            ok inertia error at 1 kHz.
        rate_range, rate_resolution: Bisection of the lowest ok control rates [Hz].
        analysis_poses, analysis_refine: Frozen poses of the predicted limits (evenly
            spread, then refinement rounds around the worst one).
        hold_s: The long hold confirming each lowest-ok rate: the decisive seed is run
            at the found rate for at least this long [s] (the fast plan: 2 s).
        confirm_steps: Rates tried above the found one (by ``rate_resolution``) when the
            long hold is not ok.
        workers: Processes.
    """

    duration_s: float | None = None
    seeds: tuple[int, ...] = (0, 1, 2, 3, 4)
    map_rates: tuple[float, ...] = (1000.0, 200.0, 120.0, 60.0, 30.0)
    map_errors: tuple[float, ...] = (0.0, 0.3, 0.6, 0.9)
    error_range: tuple[float, float] = (0.5, 0.95)
    error_resolution: float = 0.05
    rate_range: tuple[float, float] = (10.0, 1000.0)
    rate_resolution: float = 2.0
    analysis_poses: int = 9
    analysis_refine: int = 2
    hold_s: float = 20.0
    confirm_steps: int = 3
    workers: int = 2

    @classmethod
    def fast(cls) -> PaperPlan:
        return cls(
            duration_s=1.0,
            seeds=(0, 1),
            map_rates=(1000.0, 120.0, 10.0),
            map_errors=(0.0, 0.5),
            error_resolution=0.15,
            rate_resolution=40.0,
            analysis_poses=2,
            analysis_refine=0,
            hold_s=2.0,
            confirm_steps=1,
        )
