"""The book's generated pages: the equation → code index (docs/equation_index.py).

The citation parser is checked on written-out examples; the index must cite every equation of
the paper (1)-(64) somewhere in the hand-written code, and Eq. (3) in fsilib.parameters, the
module that converts SI inputs with it.
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "docs"))

import equation_index  # noqa: E402


def test_citations_are_parsed():
    assert equation_index.cited("Eqs. (37)–(40)") == [37, 38, 39, 40]
    assert equation_index.cited("Eqs. (3), (16), (17)") == [3, 16, 17]
    assert equation_index.cited("the sine shock (Eq. 63) and Eqs. 63-64") == [63, 64]
    assert equation_index.cited("Eq. 3 and Eq. (5)") == [3, 5]
    assert equation_index.cited("no equation, 2 < 3") == []


def test_every_equation_of_the_paper_is_implemented_somewhere():
    index = equation_index.citations(ROOT)
    missing = [eq for eq in range(1, 65) if eq not in index]
    assert not missing, f"equations cited by no docstring: {missing}"
    assert any(name == "fsilib.parameters" for name, _ in index[3])
    assert "| (63) |" in equation_index.markdown(ROOT)
    # an object a package re-exports is named where readers import it from, not by its private module
    names = {name for name, _ in index[40]}
    assert "fsilib.laplace.invert" in names and not any("._" in n for n in names)
