"""The fluid models of the paper, one module each, behind the interface of :mod:`.base`.

``InVacuo()``, ``Potential(alpha, gamma)``, ``Viscous(alpha, gamma, beta)``,
``Acoustic(alpha, gamma, Omega)``. Import errors are tolerated while the models are being built.
"""
from .base import FluidKernels, FluidModel
from .vacuo import InVacuo

__all__ = ["FluidKernels", "FluidModel", "InVacuo"]

try:  # the models are added module by module
    from .potential import Potential  # noqa: F401
    __all__.append("Potential")
except ImportError:  # pragma: no cover
    pass
try:
    from .viscous import Viscous  # noqa: F401
    __all__.append("Viscous")
except ImportError:  # pragma: no cover
    pass
try:
    from .acoustic import Acoustic  # noqa: F401
    __all__.append("Acoustic")
except ImportError:  # pragma: no cover
    pass
