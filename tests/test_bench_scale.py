"""The benchmark ladder's bookkeeping (scripts/bench_scale.py, scripts/scale_report.py):
rows from a run's records, the best known front, ratios, gaps and medians, on a made-up
mission whose figures are computed by hand."""

import csv
import math
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import bench_scale  # noqa: E402  (scripts, found through the path above)
import scale_report  # noqa: E402

MISSION = Path("instances/ladder/t6_s9.json")
RECORDS = {
    "setup": {"load_s": 0.5, "geometry_s": 0.2, "validate_s": 0.3, "evals_per_s": 1000.0,
              "reference": [100.0, 10.0], "wall_s": 3.0},
    "cp": {"status": "feasible", "bound": 80.0, "front": [[88.0, 20.0]],
           "timeline": [(12.0, 88.0)], "wall_s": 61.0, "valid": True},
    "ga": {"status": "ok", "front": [[90.0, 12.0], [95.0, 9.0]], "valid": True,
           "timeline": [(1.0, 120.0), (9.0, 95.0), (30.0, 90.0)], "wall_s": 61.0},
    "hybrid": {"status": "ok", "front": [[90.0, 11.0]], "first_plan_s": 0.1,
               "timeline": [(2.0, 90.0), (61.5, 89.0), (70.0, 50.0)], "valid": True,
               "wall_s": 71.0},
}


@pytest.fixture
def metrics(tmp_path):
    """The made-up mission's rows through the CSV and back, with a relaxed value of 80."""
    path = tmp_path / "runs.csv"
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, bench_scale.COLUMNS)
        writer.writeheader()
        for method, record in RECORDS.items():
            writer.writerow(bench_scale.row_of(MISSION, method, 60.0, 1, record))
    runs = scale_report.read_runs(path, 60.0, 1)
    return scale_report.mission_metrics(runs, {"t6_s9": 80.0})["t6_s9"]


def test_best_at_10_s_and_at_the_limit_come_from_the_timeline(metrics):
    """GA: 95 by 10 s, 90 by 60 s; the hybrid's 89 at 61.5 s is within the 2 s overrun,
    its 50 at 70 s is not; CP has nothing by 10 s."""
    assert metrics["ga"]["best_10s/ref"] == pytest.approx(0.95)
    assert metrics["ga"]["best_limit/relaxed"] == pytest.approx(90 / 80)
    assert metrics["hybrid"]["best_limit/ref"] == pytest.approx(0.89)
    assert metrics["cp"]["best_10s/ref"] is None
    assert metrics["cp"]["best_limit/bound"] == pytest.approx(88 / 80)


def test_gaps_are_against_the_union_of_fronts_and_reference(metrics):
    """Best known: (88, 20), (90, 11), (95, 9) (the reference (100, 10) is dominated).
    Normalised by ideal (88, 9) and nadir (95, 20), reference point 1.1: HV 0.79441...;
    the hybrid's single point (2/7, 2/11) covers (1.1 - 2/7) (1.1 - 2/11), the GA's
    (2/7, 3/11) and (1, 0) cover (1.1 - 2/7) (1.1 - 3/11) + 0.1 * 3/11."""
    x, y = 2 / 7, 2 / 11
    best = 1.1 * 0.1 + (1.1 - x) * (1 - y) + 0.1 * y
    assert metrics["hybrid"]["hv_gap"] == pytest.approx((best - (1.1 - x) * (1.1 - y)) / best)
    assert metrics["ga"]["hv_gap"] == pytest.approx(
        (best - (1.1 - x) * (1.1 - 3 / 11) - 0.1 * 3 / 11) / best)
    assert metrics["ga"]["front_size"] == 2


def test_a_missing_value_is_infinitely_bad_in_a_median():
    """One run of three without a plan leaves the median of the two; two of three make
    it 'none'; the cell says how many had none."""
    assert scale_report.cell([1.0, None, 3.0], ".1f") == "3.0 (1/3 none)"
    assert scale_report.cell([1.0, None, None], ".1f") == "none (2/3 none)"
    assert scale_report.median([2.0, 1.0, 5.0]) == (2.0, 0)
    assert math.isinf(scale_report.median([None])[0])
