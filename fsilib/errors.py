"""Exceptions of fsilib that are not bad input (bad input raises :class:`ValueError`, see
:mod:`fsilib.validation`).

:class:`ConvergenceError` is raised when a computation asked for a tolerance it could not reach:
it never returns a silent, unconverged result, and it carries what *was* reached so that the
caller can decide (accept it, raise the truncation limit, raise the precision).
"""
from __future__ import annotations

__all__ = ["ConvergenceError"]


class ConvergenceError(RuntimeError):
    """A requested tolerance was not reached.

    Parameters
    ----------
    message : str
        One line saying what was asked, what was reached and why it stopped.
    reached : dict, optional
        What was reached, e.g. ``{"N": 12, "last_change": {...}, "error_estimate": {...},
        "tol": 1e-8, "history": [...]}``; also available as attributes of the exception
        (``exc.reached["N"]``) and, for the common keys, as ``exc.N``, ``exc.last_change``,
        ``exc.error_estimate``.
    result : object, optional
        The last (unconverged) result computed, for inspection.
    """

    def __init__(self, message, reached=None, result=None):
        super().__init__(message)
        self.reached = dict(reached or {})
        self.result = result

    @property
    def N(self):
        """Number of beam modes of the last attempt (None if not recorded)."""
        return self.reached.get("N")

    @property
    def last_change(self):
        """The last change of each monitored quantity (dict; None if not recorded)."""
        return self.reached.get("last_change")

    @property
    def error_estimate(self):
        """The error estimate of the last result (dict; None if not recorded)."""
        return self.reached.get("error_estimate")
