"""Every hand-written module of fsilib stays within 600 lines (the generated code in fsilib/_generated/ aside).

A module over the limit is split along its concepts, into a package whose ``__init__`` re-exports
the names its readers use or into a sibling module it re-exports from (responses → inverted,
spectra → tip_basis); the modules still over it today are listed in ``STILL_OVER``.
"""
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent / "fsilib"
LIMIT = 600
# modules over the limit today: this list must only shrink (split a module, then delete its entry)
STILL_OVER = set()


def _modules():
    return sorted(p for p in ROOT.rglob("*.py") if "_generated" not in p.relative_to(ROOT).parts)


def _lines(path):
    return len(path.read_text(encoding="utf-8").splitlines())


@pytest.mark.parametrize("path", _modules(), ids=lambda p: str(p.relative_to(ROOT)))
def test_module_within_the_line_limit(path):
    name = str(path.relative_to(ROOT))
    if name in STILL_OVER:
        pytest.skip(f"{name} is still over {LIMIT} lines (STILL_OVER)")
    assert _lines(path) <= LIMIT, f"{name}: {_lines(path)} lines; split it along its concepts"


def test_still_over_lists_only_modules_over_the_limit():
    """An entry whose module was split or shrunk is removed, so the list cannot hide a new one."""
    present = {str(p.relative_to(ROOT)): _lines(p) for p in _modules()}
    stale = sorted(n for n in STILL_OVER if present.get(n, 0) <= LIMIT)
    assert stale == [], f"remove from STILL_OVER: {stale}"


def test_split_modules_keep_the_names_their_readers_import():
    """A split module re-exports what moved out of it: the same objects, under the old import path."""
    import fsilib.inverted
    import fsilib.responses

    for name in ("InvertedSolution", "SharedKernels", "MAX_INVERSION_PERIODS"):
        assert getattr(fsilib.responses, name) is getattr(fsilib.inverted, name), name
    assert {"InvertedSolution", "SharedKernels"} <= set(fsilib.responses.__all__)

    import fsilib.spectra
    import fsilib.tip_basis

    assert fsilib.spectra.TipEvaluator is fsilib.tip_basis.TipEvaluator
    assert all(hasattr(fsilib.spectra, name) for name in fsilib.spectra.__all__)
