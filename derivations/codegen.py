"""Printing SymPy expressions into the runtime package ``fsilib/_generated``.

One printer interface, two backends (as in pydy's matrix generators):

* **mpmath** — every constant stays exact (``mpf(1)/mpf(3)``, ``mpmath.pi``), so the generated
  function is as precise as the working precision its caller sets with ``mpmath.workdps``;
* **numpy/scipy** — vectorised over numpy arrays, double precision.

Exponentially scaled Bessel functions are first-class symbols here, so that the rewrites that make
a kernel safe for large arguments are done *symbolically in the derivation* and merely printed:

* ``ScaledBesselI(nu, z)`` = e^{-z} I_nu(z)
* ``ScaledBesselK(nu, z)`` = e^{+z} K_nu(z)

They print to the runtime helpers of :mod:`fsilib._special` (which fix scipy's ``ive`` phase
convention for complex arguments, see docs/errata.md).

A derivation module describes what it wants printed as a list of :class:`Kernel`;
``python -m derivations`` renders each module's list with :func:`render_module` into
``fsilib/_generated/<name>.py``. Output is deterministic: same expressions, same bytes.
"""
from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import sympy as sp
from sympy.printing.numpy import SciPyPrinter
from sympy.printing.pycode import MpmathPrinter

__all__ = ["Kernel", "ScaledBesselI", "ScaledBesselK", "render_module", "to_unscaled"]


class ScaledBesselI(sp.Function):
    """e^{-z} I_nu(z): the modified Bessel function of the first kind, exponentially scaled."""

    nargs = 2

    def _eval_rewrite_as_besseli(self, nu, z, **kwargs):
        return sp.exp(-z) * sp.besseli(nu, z)

    def fdiff(self, argindex=2):
        nu, z = self.args
        if argindex != 2:
            raise sp.ArgumentIndexError(self, argindex)
        # d/dz [e^{-z} I_nu] = e^{-z} (I_{nu-1} - nu/z I_nu) - e^{-z} I_nu
        return ScaledBesselI(nu - 1, z) - nu / z * ScaledBesselI(nu, z) - ScaledBesselI(nu, z)


class ScaledBesselK(sp.Function):
    """e^{z} K_nu(z): the modified Bessel function of the second kind, exponentially scaled."""

    nargs = 2

    def _eval_rewrite_as_besselk(self, nu, z, **kwargs):
        return sp.exp(z) * sp.besselk(nu, z)

    def fdiff(self, argindex=2):
        nu, z = self.args
        if argindex != 2:
            raise sp.ArgumentIndexError(self, argindex)
        # d/dz [e^{z} K_nu] = e^{z} (-K_{nu-1} - nu/z K_nu) + e^{z} K_nu
        return -ScaledBesselK(nu - 1, z) - nu / z * ScaledBesselK(nu, z) + ScaledBesselK(nu, z)


def to_unscaled(expr: sp.Expr) -> sp.Expr:
    """Rewrite scaled Bessel symbols as exp(...)*besseli/besselk (for symbolic checks)."""
    return expr.replace(ScaledBesselI, lambda nu, z: sp.exp(-z) * sp.besseli(nu, z)).replace(
        ScaledBesselK, lambda nu, z: sp.exp(z) * sp.besselk(nu, z)
    )


class _MpmathBackend(MpmathPrinter):
    def _print_ScaledBesselI(self, e):
        return "_special.ive_mp(%s, %s)" % (self._print(e.args[0]), self._print(e.args[1]))

    def _print_ScaledBesselK(self, e):
        return "_special.kve_mp(%s, %s)" % (self._print(e.args[0]), self._print(e.args[1]))


class _NumpyBackend(SciPyPrinter):
    def _print_ScaledBesselI(self, e):
        return "_special.ive_np(%s, %s)" % (self._print(e.args[0]), self._print(e.args[1]))

    def _print_ScaledBesselK(self, e):
        return "_special.kve_np(%s, %s)" % (self._print(e.args[0]), self._print(e.args[1]))


_BACKENDS = {"mp": _MpmathBackend, "np": _NumpyBackend}


@dataclass(frozen=True)
class Kernel:
    """One expression to print as a function ``<name>_mp(*args)`` and ``<name>_np(*args)``.

    ``doc`` is the docstring of the generated function: say what it is and which equation of the
    paper it implements. ``backends`` restricts the printed forms (default: both).
    """

    name: str
    args: tuple
    expr: sp.Expr
    doc: str
    backends: tuple = field(default=("mp", "np"))


def _function_source(kernel: Kernel, backend: str) -> str:
    printer = _BACKENDS[backend](settings={"fully_qualified_modules": True, "inline": True})
    replacements, (reduced,) = sp.cse(
        [kernel.expr], symbols=sp.numbered_symbols("_x"), optimizations=None, order="canonical"
    )
    args = ", ".join(str(a) for a in kernel.args)
    lines = [f"def {kernel.name}_{backend}({args}):"]
    doc = kernel.doc.strip().replace('"""', "'''")
    lines.append('    """' + doc.replace("\n", "\n    ") + "\n")
    lines.append(f"    Backend: {'mpmath (exact constants)' if backend == 'mp' else 'numpy/scipy'}.")
    lines.append('    """')
    for sym, sub in replacements:
        lines.append(f"    {sym} = {printer.doprint(sub)}")
    lines.append(f"    return {printer.doprint(reduced)}")
    return "\n".join(lines) + "\n"


def inputs_hash(kernels) -> str:
    """sha256 over everything that determines the printed module (names, arguments, expressions)."""
    h = hashlib.sha256()
    for k in kernels:
        h.update(repr((k.name, tuple(str(a) for a in k.args), sp.srepr(k.expr), k.doc, k.backends)).encode())
    return h.hexdigest()


def render_module(derivation: str, kernels, description: str = "") -> str:
    """The full text of ``fsilib/_generated/<name>.py`` for the given derivation module."""
    header = [
        f"# Generated by derivations.{derivation} with `python -m derivations` -- DO NOT EDIT.",
        f"# SymPy {sp.__version__}; inputs sha256: {inputs_hash(kernels)}",
        "# Regenerate with `python -m derivations`; `python -m derivations --check` and",
        "# tests/test_generated.py fail when this file differs from what the derivation prints.",
        f'"""{description.strip() or "Kernels derived in derivations." + derivation}"""',
        "import mpmath",
        "import numpy",
        "import scipy.constants",
        "import scipy.special",
        "",
        "from fsilib import _special",
        "",
        "__all__ = [",
    ]
    names = [f"{k.name}_{b}" for k in kernels for b in k.backends]
    header += [f'    "{n}",' for n in names] + ["]", ""]
    body = []
    for k in kernels:
        for b in k.backends:
            body.append("\n" + _function_source(k, b))
    return "\n".join(header) + "".join(body)
