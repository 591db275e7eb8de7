"""The interface every fluid model implements (paper Eq. 36).

A fluid model turns a set of Laplace variables s into the transforms of the fluid response
functions of Eq. (36),

    f_n(t) = ∫ C_i^n(t-τ) ẍ_i(τ) dτ - Σ_m ∫ C_m^n(t-τ) ẍ_m(τ) dτ,

that is Ĉ_i^n(s) (a vector over the beam modes n) and Ĉ_m^n(s) (a symmetric matrix, row n,
column m). These depend on the fluid parameters (alpha, gamma, beta, Omega) and on s, N and Q,
never on W or M: compute them once per s-grid and reuse them across a W sweep.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["FluidKernels", "FluidModel"]


@dataclass(frozen=True)
class FluidKernels:
    """Laplace-domain fluid kernels on an s-grid.

    Attributes
    ----------
    C_i : array (len(s), N)
        Ĉ_i^n(s), the modal force on mode n from a unit impulse of the imposed acceleration.
    C : array (len(s), N, N)
        Ĉ_m^n(s) at [k, n-1, m-1], the modal force on mode n from a unit impulse of ẍ_m.
    Q : int
        Number of vertical fluid modes q = 0..Q-1 summed (0 for in vacuo).
    tail_estimate : float
        Estimate of the truncation error of the q-series in C (absolute, max over entries).
    """

    C_i: np.ndarray
    C: np.ndarray
    Q: int
    tail_estimate: float = 0.0
    settings: dict = field(default_factory=dict)


class FluidModel:
    """Base class: subclasses set ``name`` and ``instantaneous`` and implement ``kernels``.

    The parameters accept decimal strings (:func:`fsilib.validation.check_real`): the model stores
    the exact decimal as an mpf, which its double paths round to the nearest double (bit-identical
    to the float input) and its high-precision paths to the working precision. ``given`` keeps each
    parameter as it was given (a string stripped, a number as is), for echoing and ``repr``.
    """

    #: the CLI name of the model: "vacuo", "potential", "viscous", "acoustic"
    name = "base"
    #: True when Ĉ does not depend on s (no memory): in vacuo and potential flow
    instantaneous = False

    def kernels(self, s, N, Q=None, digits=None) -> FluidKernels:  # pragma: no cover - interface
        """Ĉ_i(s) and Ĉ(s) of Eq. (36) for N beam modes on the array of Laplace variables s."""
        raise NotImplementedError

    #: the parameters as given to the constructor, by their paper names
    given: dict = {}

    def parameters(self) -> dict:
        """The model's dimensionless parameters, by their paper names (an exact mpf for a string)."""
        return {}

    def options(self) -> dict:
        """The model's non-numeric choices (e.g. the viscous closure), part of any cache key; {} if none."""
        return {}

    def _remember(self, **given):
        """Keep the parameters as given (strings stripped) in ``given``."""
        self.given = {k: v.strip() if isinstance(v, str) else v for k, v in given.items()}

    def __repr__(self):
        args = ", ".join(f"{k}={v!r}" for k, v in (self.given or self.parameters()).items())
        return f"{type(self).__name__}({args})"
