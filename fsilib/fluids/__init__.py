"""The fluid models of the paper, one module each, behind the interface of :mod:`.base`.

``InVacuo()``, ``Potential(alpha, gamma)``, ``Viscous(alpha, gamma, beta)``,
``Acoustic(alpha, gamma, Omega)``; :func:`from_name` builds one from its name, and :data:`NAMES`
and :data:`PARAMETERS` list the models and the dimensionless parameters each takes — the one
registry that the command line, spec files, sweeps and the advisor read.

>>> from_name("viscous", alpha=2, gamma=0.2, beta=1000).parameters()
{'alpha': 2, 'gamma': 0.2, 'beta': 1000}
>>> PARAMETERS["acoustic"]
('alpha', 'gamma', 'Omega')
"""
from .acoustic import Acoustic
from .base import FluidKernels, FluidModel
from .potential import Potential
from .vacuo import InVacuo
from .viscous import Viscous

__all__ = ["FluidKernels", "FluidModel", "InVacuo", "Potential", "Viscous", "Acoustic", "NAMES", "PARAMETERS",
           "OPTIONS", "from_name"]

#: name -> model class, in the paper's order
REGISTRY = {"vacuo": InVacuo, "potential": Potential, "viscous": Viscous, "acoustic": Acoustic}
#: the models' names
NAMES = tuple(REGISTRY)
#: the dimensionless parameters of each model's constructor, in order
PARAMETERS = {"vacuo": (), "potential": ("alpha", "gamma"), "viscous": ("alpha", "gamma", "beta"),
              "acoustic": ("alpha", "gamma", "Omega")}
#: the non-numeric options of each model's constructor (keyword arguments with a default)
OPTIONS = {"vacuo": (), "potential": (), "viscous": ("closure",), "acoustic": ()}


def from_name(name, **params):
    """The fluid model ``name`` (one of :data:`NAMES`) with its parameters (:data:`PARAMETERS`).

    Raises ValueError naming an unknown model, a missing parameter or one the model does not take.
    """
    if name not in REGISTRY:
        raise ValueError(f"fluid = {name!r} is unknown: fluid must be one of {', '.join(NAMES)}")
    need = PARAMETERS[name]
    options = {k: params.pop(k) for k in list(params) if k in OPTIONS[name] and params[k] is not None}
    for k in params:
        if k not in need:
            takes = ", ".join(need) if need else "no parameters"
            raise ValueError(f"{k} is not a parameter of fluid {name!r}: it takes {takes}")
    for k in need:
        if params.get(k) is None:
            raise ValueError(f"{k} is missing: fluid {name!r} needs {', '.join(need)}")
    return REGISTRY[name](*(params[k] for k in need), **options)
