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
    """Base class: subclasses set ``name`` and the class attributes below and implement ``kernels``.

    The parameters accept decimal strings (:func:`fsilib.validation.check_real`): the model stores
    the exact decimal as an mpf, which its double paths round to the nearest double (bit-identical
    to the float input) and its high-precision paths to the working precision. ``given`` keeps each
    parameter as it was given (a string stripped, a number as is), for echoing and ``repr``.

    Everything a caller needs to know about a model is asked of it here (the command line, spec
    files, sweeps, the solvers and the advisor never compare a model's name): its parameters, its
    singularities, its kernels at s → ∞ and at s = 0, the potential flow it contains, its chunking
    of W sweeps, its validity warnings and its time-domain kernels.
    """

    #: the CLI name of the model: "vacuo", "potential", "viscous", "acoustic"
    name = "base"
    #: the dimensionless parameters of the constructor, in order, by their paper names (Eqs. 3, 16-17)
    parameter_names: tuple = ()
    #: the non-numeric options of the constructor (keyword arguments with a default)
    option_names: tuple = ()
    #: the parameters a design curve may sweep besides W (:func:`fsilib.sweeps.sweep`)
    swept_parameters: tuple = ()
    #: command-line physics options accepted although the model does not depend on them (reported as not used)
    ignored_parameters: tuple = ()
    #: True when Ĉ does not depend on s (no memory): in vacuo and potential flow
    instantaneous = False
    #: the singularities of Ĥ(s) for the inversion (fsilib.laplace): "imaginary-axis" (poles within
    #: |Im s| <= max(ω_N, 1)) or "imaginary-axis-infinite" (infinitely many poles on it: Talbot refused)
    singularities = "imaginary-axis"
    #: the chunk ratio of :func:`fsilib.sweeps.chunk_W` for a W sweep of a model with memory
    chunk_ratio = 2.0
    #: the time-domain fluid kernels of the model (:func:`fsilib.kernels.fluid_kernel`)
    kernel_names: tuple = ()
    #: the time-domain kernels singular at t = 0 (tabulated for t > 0 only)
    kernels_singular_at_zero: tuple = ()
    #: the conditions of :func:`fsilib.advisor.conditions` the model needs, in the order its reasons are
    #: given (None: no domain of its own, never recommended), a note appended to a condition's reason,
    #: and the domain in words
    assumptions = None
    assumption_notes: dict = {}
    domain = ""
    #: True when a solve at ``digits`` is accurate only to its frequency coverage, at great cost (the CLI refuses it)
    slow_at_digits = False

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

    def kernels_at_infinity(self, N, Q=None, digits=None):
        """(Ĉ(∞), Ĉ_i(∞)): the instantaneous part of the kernels of Eq. (36); here Ĉ(1), Ĉ_i(1), exact
        for a model without memory (a model with memory overrides it)."""
        kern = self.kernels(np.array([1.0 + 0j]), N, Q=Q, digits=digits)
        return kern.C[0], kern.C_i[0]

    def static_C_i(self, N):
        """Ĉ_i(0) (a double array over the N modes) for the static response Ĥ(0), or None when the model
        does not give it in closed form (the static gain is then not subtracted)."""
        return None

    def potential_part(self):
        """The :class:`~fsilib.fluids.potential.Potential` flow contained in the model (its q-series
        sets the number of vertical fluid modes), or None."""
        return None

    def estimate_reach(self, coverage):
        """The frequency the inversion's error-estimate series must reach to see the poles of Ĥ(s) that
        a series covering ``coverage`` misses, or None for the default of :mod:`fsilib.laplace`
        (poles within the coverage: nothing beyond it to see)."""
        return None

    def estimate_settings(self, coverage, method):
        """The error-estimate settings of an inversion of this model's transforms covering ``coverage``
        by ``method``: ``{"check_coverage": reach / coverage}`` (reach from :meth:`estimate_reach`) when
        the model has a reach and the method a second series, else ``{}`` (the default of
        :mod:`fsilib.laplace`; Talbot refuses such singularities itself)."""
        from ..laplace._registry import lookup

        reach = self.estimate_reach(coverage)
        if reach is None or "check_coverage" not in lookup(method).keys:
            return {}
        return {"check_coverage": reach / float(coverage)}

    def warn_validity(self, t_max, stacklevel=3):
        """Issue the model's :class:`~fsilib.warnings.ValidityWarning` for a solution over 0 <= t <= t_max;
        returns the margin checked (None when the model has no such check)."""
        return None

    def time_kernel(self, name, t, m, n, N, Q=None, digits=None, method="dehoog", max_frequency=None,
                    order=None):
        """The time-domain kernel ``name`` (one of ``kernel_names``) on t: a
        :class:`fsilib.kernels.KernelValues` (called by :func:`fsilib.kernels.fluid_kernel`, which
        checked the arguments)."""
        raise ValueError(f"fluid = {self!r} has no fluid kernels: fluid must be Potential, Viscous or Acoustic")

    @classmethod
    def option_defaults(cls) -> dict:
        """The default of each option of ``option_names`` (the constructor's keyword defaults)."""
        import inspect

        sig = inspect.signature(cls.__init__).parameters
        return {k: sig[k].default for k in cls.option_names}

    def _remember(self, **given):
        """Keep the parameters as given (strings stripped) in ``given``."""
        self.given = {k: v.strip() if isinstance(v, str) else v for k, v in given.items()}

    def __repr__(self):
        args = ", ".join(f"{k}={v!r}" for k, v in (self.given or self.parameters()).items())
        return f"{type(self).__name__}({args})"
