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
