"""One function per figure of the paper, one module per figure (``fig2``, ``fig3``, ...).

Every function returns ``(fig, data)``: a :class:`matplotlib.figure.Figure` made with the object
API (no pyplot global state, no rcParams changes) and a dict of column name → 1-D array (names
carry "dimensionless" or units) ready for CSV — except :func:`fig9`, which returns
``(fig, data_a, data_b)``: its panels (a) over β and (b) over Ω have different abscissae, one CSV each
(:func:`fig9_panels` draws them as two figures).

The swept figures (7-10) take ``executor`` and ``progress`` as :func:`fsilib.sweeps.sweep` does:
``executor=None`` runs the points on a process pool (one worker per core), ``"serial"`` in this
process, or on any Executor / dask Client given.
"""
from ._common import new_figure
from .fig2 import fig2a, fig2b
from .fig3 import fig3
from .fig4 import fig4
from .fig5 import fig5
from .fig6 import fig6
from .fig7 import fig7a, fig7b
from .fig8 import fig8
from .fig9 import fig9, fig9_panels
from .fig10 import fig10
from .record_spectrum import record_spectrum

__all__ = ["new_figure", "fig2a", "fig2b", "fig3", "fig4", "fig5", "fig6", "fig7a", "fig7b", "fig8", "fig9", "fig9_panels", "fig10",
           "record_spectrum"]
