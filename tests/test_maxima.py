"""The maximum of a continuous history, against closed forms."""
import math

import mpmath
import numpy as np

from fsilib.maxima import max_abs


def test_damped_sine_maximum_double():
    # f = e^{-t/10} sin 3t: f' = 0 where tan 3t = 30, first root is the global max on [0, 10]
    f = lambda t: np.exp(-np.asarray(t) / 10) * np.sin(3 * np.asarray(t))
    t_star = math.atan(30.0) / 3
    value, where = max_abs(f, 10.0, 200)
    assert abs(where - t_star) < 1e-7
    assert abs(value - f(np.array([t_star]))[0]) < 1e-14


def test_damped_sine_maximum_mpmath():
    with mpmath.workdps(40):
        t_star = mpmath.atan(30) / 3
        exact = mpmath.exp(-t_star / 10) * mpmath.sin(3 * t_star)
    f = lambda t: np.array([mpmath.exp(-x / 10) * mpmath.sin(3 * x) for x in t], dtype=object)
    value, where = max_abs(f, 10, 200, digits=30)
    assert abs(value - exact) < mpmath.mpf(10) ** -28


def test_end_point_maximum_is_found():
    f = lambda t: np.asarray(t) ** 2
    value, where = max_abs(f, 3.0, 50)
    assert value == 9.0 and where == 3.0


def test_newton_keeps_an_exact_root_of_the_derivative():
    # f = 1 − (t − 1)²: from t = 0.9 one Newton step lands on t = 1.0, where f' = 0.0 exactly (at a root
    # f' is a sum that cancels, so an exact zero is a common outcome of the rounding). The root must be
    # kept: it was bisected to 0.95 (f 2.5e-3 low), and max_abs reported that
    from fsilib.maxima import _newton

    x, done = _newton(lambda t: -2 * (t - 1.0), lambda t: -2 + 0 * t, np.array([0.9]), np.array([0.5]),
                      np.array([1.5]), tol=np.array([1e-9]))
    assert done[0] and x[0] == 1.0
    f = lambda t: 1 - (np.asarray(t) - 1.0) ** 2
    value, t_at = max_abs(f, 2.0, 21, grid=np.array([0.0, 0.3, 0.6, 0.9, 1.2, 1.5, 1.8, 2.0]),
                          derivative=lambda t: -2 * (np.asarray(t) - 1.0), second_derivative=lambda t: -2 + 0 * np.asarray(t))
    assert value == 1.0 and t_at == 1.0


def test_a_refined_point_off_the_crest_goes_to_brent():
    # a wrong f'' (1e9 x too large) makes Newton's steps tiny: it stops at once, off the crest, and
    # says converged. The guard (f at ±δ not above f) sends the candidate to Brent's method, which
    # finds the maximum of cos(t − 1) at t = 1; without it the sampled 0.99875 was reported
    f = lambda t: np.cos(np.asarray(t) - 1.0)
    grid = 0.05 + 0.1 * np.arange(20)
    value, t_at = max_abs(f, 2.0, 20, grid=grid, derivative=lambda t: -np.sin(np.asarray(t) - 1.0),
                          second_derivative=lambda t: -1e9 * np.cos(np.asarray(t) - 1.0))
    assert abs(value - 1.0) < 1e-12 and abs(t_at - 1.0) < 1e-5


def test_newton_keeps_a_converged_candidate_whose_step_is_below_an_ulp():
    """At the root the sign of f' is rounding noise: f' = max(r − x, 1e-300) is positive there, as at the
    bracket's left end, so the bracket narrows to [r, hi] and the step −1e-300 leaves x = r on its edge.
    Such a step is within tol: the candidate is converged at r (it was bisected away, then ~10 more steps)."""
    from fsilib.maxima import _newton

    r = 2.0 / 3.0
    calls = []

    def fp(x):
        calls.append(np.size(x))
        return np.maximum(r - np.asarray(x, dtype=float), 1e-300)

    x, done = _newton(fp, lambda x: -np.ones(np.size(x)), [r, 0.25], [r - 0.5, 0.0], [r + 0.5, 1.0], tol=1e-9)
    assert done.all() and x[0] == r and abs(x[1] - r) <= 1e-9
    assert len(calls) <= 4          # the sign at lo, then Newton: two steps for the candidate started off the root
