"""Surrogates: exact on a quadratic, R^2 / max relative error / cross-validation."""

import numpy as np

from ridecomfort.study import surrogate


def quadratic(X):
    x, y, z = X.T
    return 5 + x - 2 * y + 0.5 * z + 0.3 * x * y - 0.7 * y * z + 1.5 * x**2 + 0.2 * z**2


def test_quadratic_surrogate_is_exact_on_a_quadratic():
    rng = np.random.default_rng(0)
    lower, upper = np.array([-1.0, 0.0, 2.0]), np.array([1.0, 3.0, 5.0])
    X = lower + rng.uniform(size=(30, 3)) * (upper - lower)
    model = surrogate.fit(X, quadratic(X), lower, upper)
    Xv = lower + rng.uniform(size=(200, 3)) * (upper - lower)
    check = surrogate.validate(model, Xv, quadratic(Xv))
    assert check.r2[0] > 1 - 1e-12
    assert check.max_relative_error[0] < 1e-10
    cv = surrogate.cross_validate(X, quadratic(X), lower, upper, folds=5)
    assert cv.max_relative_error[0] < 1e-9


def test_quadratic_surrogate_reports_a_cubic_misfit():
    # the best quadratic of x^3 on [0, 1] misses it: the check must show an error
    rng = np.random.default_rng(1)
    lower, upper = np.zeros(2), np.ones(2)
    X = rng.uniform(size=(40, 2))
    model = surrogate.fit(X, 1 + 4 * X[:, 0] ** 3, lower, upper)
    Xv = rng.uniform(size=(200, 2))
    check = surrogate.validate(model, Xv, 1 + 4 * Xv[:, 0] ** 3)
    assert 0.99 < check.r2[0] < 1 - 1e-6
    assert check.max_relative_error[0] > 1e-3


def test_gaussian_process_surrogate_fits_a_smooth_response():
    rng = np.random.default_rng(2)
    lower, upper = np.zeros(2), np.ones(2)
    X = rng.uniform(size=(40, 2))
    f = lambda X: np.sin(3 * X[:, 0]) + X[:, 1] ** 2  # noqa: E731
    model = surrogate.fit(X, f(X), lower, upper, kind="gp")
    Xv = rng.uniform(size=(100, 2))
    check = surrogate.validate(model, Xv, f(Xv))
    assert check.r2[0] > 0.999
