"""Smoke test of the speed benchmark: schema only, no timing is asserted."""

import json
import math

import pytest

from mobicoop.studies.bench import BENCH_KEYS, SCALING_SIZES, format_table, run_bench

pytest.importorskip("mujoco")


def _positive_finite(x) -> bool:
    return isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x) and x > 0


@pytest.mark.e2e
def test_tiny_bench_schema(tmp_path):
    path = tmp_path / "bench.json"
    out = run_bench(path, tiny=True, verbose=False)
    on_disk = json.loads(path.read_text())
    assert on_disk == json.loads(json.dumps(out))
    assert set(on_disk) == set(BENCH_KEYS) | {"tiny"}
    assert on_disk["tiny"] is True
    nested = ("machine", "step_breakdown_us", "distribution_us")
    scalars = [k for k in BENCH_KEYS if not k.startswith("scaling_") and k not in nested]
    for key in scalars:
        assert _positive_finite(on_disk[key]), (key, on_disk[key])
    for key in [k for k in BENCH_KEYS if k.startswith("scaling_")]:
        d = on_disk[key]
        assert set(d) == {str(L) for L in SCALING_SIZES} == {"1", "2", "4", "8"}
        assert all(_positive_finite(x) for x in d.values()), (key, d)
    parts = on_disk["step_breakdown_us"]
    assert {"measurement", "controller", "dynamics", "projection", "errors", "log", "sum", "loop"} <= set(
        parts
    )
    assert all(_positive_finite(x) for x in parts.values()), parts
    assert parts["sum"] == pytest.approx(sum(v for k, v in parts.items() if k not in ("sum", "loop")))
    dist = on_disk["distribution_us"]
    assert set(dist) == {"equal", "min-norm", "non-squeezing", "qp", "qp_limit_active"}
    assert all(_positive_finite(x) for x in dist.values()), dist
    machine = on_disk["machine"]
    for key in ("platform", "cpu_count", "python", "pin", "numpy"):
        assert machine[key]
    # Our loops are closed to the projection tolerance; MuJoCo's soft welds are not.
    assert on_disk["grasp_gap_max"] < 1e-9
    assert "real-time factor" in format_table(on_disk)
    assert not list(tmp_path.glob(".*.tmp"))  # atomic write left no temp file


def test_bench_refuses_unwritable_path(tmp_path):
    from mobicoop.exceptions import ConfigurationError

    with pytest.raises(ConfigurationError):
        run_bench(tmp_path / "missing" / "bench.json", tiny=True, verbose=False)
