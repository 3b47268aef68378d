"""The statistics of a fit on problems whose answer is known from outside: a linear
model (ordinary least squares: the estimate (X'X)^-1 X'y, its covariance s^2 (X'X)^-1),
an exact confounding (a column the others make), and the draws of a fit's record."""

import json
import math

import numpy as np
import pytest

from pam import calibration as cal
from pam.calibration import estimate


def linear(x_matrix, y):
    def residual(b):
        return x_matrix @ b - y

    def jacobian(b):
        return x_matrix

    return residual, jacobian


def test_a_linear_model_gets_the_textbook_estimate_and_covariance():
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, 1.0, 400)
    x_matrix = np.column_stack([np.ones_like(t), t, np.sin(6 * t)])
    truth = np.array([2.0, -1.0, 0.5])
    y = x_matrix @ truth + rng.normal(0.0, 0.1, t.size)
    residual, jacobian = linear(x_matrix, y)
    names = ["a", "b", "c"]
    solution = estimate.solve(residual, jacobian, names, np.zeros(3), np.full(3, -10.0),
                              np.full(3, 10.0))
    ols = np.linalg.solve(x_matrix.T @ x_matrix, x_matrix.T @ y)
    s2 = np.sum((x_matrix @ ols - y) ** 2) / (t.size - 3)
    cov = s2 * np.linalg.inv(x_matrix.T @ x_matrix)
    unc = estimate.uncertainty(solution)
    assert np.allclose(solution.x, ols, rtol=0, atol=1e-9)
    assert np.allclose(unc.covariance, cov, rtol=1e-9)
    assert np.allclose(unc.stderr, np.sqrt(np.diag(cov)), rtol=1e-9)
    assert np.allclose(np.diag(unc.correlation), 1.0)
    assert all(unc.identifiable) and solution.converged


def test_columns_of_very_different_size_keep_their_errors():
    """An offset (a column of 1) beside a gain (a column of the signal, 1e5 larger): the
    inverse taken with unit columns, so the small one's error is not lost."""
    rng = np.random.default_rng(3)
    signal = 4e5 + 5e4 * np.sin(np.linspace(0, 20, 500))
    x_matrix = np.column_stack([np.ones_like(signal), signal])
    y = x_matrix @ np.array([2e3, 1.0]) + rng.normal(0, 1e3, signal.size)
    residual, jacobian = linear(x_matrix, y)
    solution = estimate.solve(residual, jacobian, ["offset", "gain"], np.array([0.0, 0.9]),
                              np.array([-1e5, 0.5]), np.array([1e5, 2.0]))
    unc = estimate.uncertainty(solution)
    exact = unc.sigma ** 2 * np.linalg.inv(x_matrix.T @ x_matrix)
    assert np.allclose(unc.covariance, exact, rtol=1e-6)
    # beside a free gain the offset is known far worse than alone (sigma/sqrt(m))
    assert unc.stderr[0] > 5 * unc.sigma / math.sqrt(signal.size)


def test_a_column_the_others_make_is_not_identifiable():
    rng = np.random.default_rng(1)
    t = np.linspace(0.0, 1.0, 300)
    x_matrix = np.column_stack([t, 2.0 * t, np.cos(3 * t)])  # a and b: only a + 2b counts
    y = x_matrix @ np.array([1.0, 1.0, 1.0]) + rng.normal(0, 0.05, t.size)
    residual, jacobian = linear(x_matrix, y)
    solution = estimate.solve(residual, jacobian, ["a", "b", "c"], np.zeros(3),
                              np.full(3, -5.0), np.full(3, 5.0))
    unc = estimate.uncertainty(solution)
    assert unc.identifiable == (False, False, True)
    assert np.isnan(unc.stderr[:2]).all() and np.isfinite(unc.stderr[2])
    # c's error is that with a and b held: the OLS of c alone on what they leave
    rest = y - x_matrix[:, :2] @ solution.x[:2]
    column = x_matrix[:, 2]
    assert unc.stderr[2] == pytest.approx(unc.sigma / np.linalg.norm(column), rel=1e-9)
    assert solution.x[2] == pytest.approx(column @ rest / (column @ column), rel=1e-6)


def record(tmp_path, **changes):
    entry = {"format": 1, "names": ["zeta", "d1", "d", "p2.offset"],
             "kinds": {"zeta": "model", "d1": "model", "d": "model", "p2.offset": "offset"},
             "estimates": {"zeta": 30.0, "d1": 0.007, "d": 0.008, "p2.offset": 2000.0},
             "identifiable": {"zeta": True, "d1": True, "d": False, "p2.offset": True},
             "covariance": [[0.01, 1e-8, None, 0.0], [1e-8, 1e-10, None, 0.0],
                            [None, None, None, None], [0.0, 0.0, None, 100.0]],
             "bounds": {"zeta": [29.9, None], "d1": [0.0, 0.01], "d": [0.006, 0.01],
                        "p2.offset": [None, None]},
             "set": {"model": 1}, "loop": False}
    entry.update(changes)
    path = tmp_path / "fit.json"
    path.write_text(json.dumps(entry))
    return path


def test_draws_follow_the_fit_truncated_to_its_bounds(tmp_path):
    fit = cal.load(record(tmp_path))
    assert fit.identifiable == ("zeta", "d1") and fit.unknown == {"d": (0.006, 0.01)}
    assert fit.bounds["zeta"] == (29.9, math.inf)
    draws = cal.draw(fit, 4000, seed=11)
    assert draws == cal.draw(fit, 4000, seed=11)  # the same sets from the same seed
    zeta = np.array([d["zeta"] for d in draws])
    d1 = np.array([d["d1"] for d in draws])
    d = np.array([d["d"] for d in draws])
    assert zeta.min() >= 29.9 and "p2.offset" not in draws[0]
    # the normal truncated below at mean - 1 sd: its mean is mean + sd * phi(-1)/(1 - Phi(-1))
    from scipy.stats import truncnorm

    assert zeta.mean() == pytest.approx(truncnorm.mean(-1, np.inf, 30.0, 0.1), abs=0.005)
    assert np.corrcoef(zeta, d1)[0, 1] == pytest.approx(1e-8 / (0.1 * 1e-5), abs=0.05)
    assert d.min() >= 0.006 and d.max() <= 0.01 and abs(d.mean() - 0.008) < 1e-4


def test_summary_gives_the_probability_and_the_percentiles():
    verdicts = np.array([[True, False], [True, True], [False, False], [True, False]])
    a1 = np.array([[1.0, 10.0], [2.0, 20.0], [3.0, np.nan], [4.0, 40.0]])
    out = cal.summary(verdicts, {"A1_Pa": a1})
    assert out["p_undesirable"].tolist() == [0.75, 0.25]
    assert np.allclose(out["A1_p05_Pa"], [np.percentile([1, 2, 3, 4], 5),
                                          np.percentile([10, 20, 40], 5)])
    assert np.allclose(out["A1_p95_Pa"], [np.percentile([1, 2, 3, 4], 95),
                                          np.percentile([10, 20, 40], 95)])


@pytest.mark.parametrize(("changes", "words"), [
    ({"format": 2}, "not a fit.json of pam fit"),
    ({"estimates": None}, None),
    ({"covariance": [[1.0]]}, "'covariance' is not 4 x 4"),
    ({"kinds": {"zeta": "offset", "d1": "offset", "d": "offset", "p2.offset": "offset"}},
     "no model parameter to draw"),
])
def test_a_bad_record_is_named(tmp_path, changes, words):
    path = record(tmp_path, **changes)
    if words is None:  # a key missing
        entry = json.loads(path.read_text())
        del entry["estimates"]
        path.write_text(json.dumps(entry))
        words = "no 'estimates'"
    with pytest.raises(cal.RecordError) as error:
        cal.load(path)
    assert words in str(error.value) and str(path) in str(error.value)
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(cal.RecordError, match="not JSON"):
        cal.load(tmp_path / "bad.json")
