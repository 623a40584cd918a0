"""The SciPy cross-check of the calibration (examples/python/scipy_cross_check.py): Ceres through
wheeltrack.calibrate and scipy.optimize.least_squares over wheeltrack.simulate, with the residual
rebuilt in NumPy/SciPy, reach the same fit of the twin trace."""

import importlib.util

import pytest

from conftest import SOURCE_DIR

# The two fits minimise the same cost from the same start, so they differ by the optimisers'
# stopping tolerances only: the bound, 1 combined SE (sqrt(SE_ceres^2 + SE_scipy^2)).
MAX_DIFFERENCE_IN_COMBINED_SE = 1.0
# The residual rebuilt in SciPy (filter, resampling) against the C++ one at Ceres' optimum: the
# same doubles up to the round-off of two implementations of the filter.
COST_RELATIVE_TOLERANCE = 1e-6
# The SEs of both come from forward-difference Jacobians with the same step at nearby points.
SE_RELATIVE_TOLERANCE = 0.05
# The two minima: both optimisers stop on a relative cost change of about 1e-6 per iteration
# (Ceres' function tolerance, SciPy's ftol), a few iterations from convergence; measured 7.7e-7.
MINIMUM_COST_RELATIVE_TOLERANCE = 1e-5


def load_example():
    path = SOURCE_DIR / "examples" / "python" / "scipy_cross_check.py"
    spec = importlib.util.spec_from_file_location("scipy_cross_check", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_scipy_and_ceres_fits_agree_within_their_standard_errors():
    report = load_example().cross_check()
    for row in report["parameters"]:
        print(row)
        assert row["difference_in_combined_se"] < MAX_DIFFERENCE_IN_COMBINED_SE, row["name"]
        assert row["scipy_se"] == pytest.approx(row["ceres_se"], rel=SE_RELATIVE_TOLERANCE)
    assert report["residuals"] == report["ceres"]["residuals"]
    assert report["scipy"]["cost_at_ceres_optimum"] == pytest.approx(
        report["ceres"]["cost"], rel=COST_RELATIVE_TOLERANCE)
    # Neither optimiser stopped far from the other's minimum.
    assert report["scipy"]["cost"] == pytest.approx(report["ceres"]["cost"],
                                                   rel=MINIMUM_COST_RELATIVE_TOLERANCE)
