"""The notebooks as a reader finds them on a web viewer: stored with the outputs of a full run.

nbval executes every notebook under the test suite (in fast mode); these tests read the files as
committed, so a notebook saved without its outputs, with an error in them, or pointing outside the
repository fails here.
"""
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))

# a markdown link or image target: [text](target) or ![alt](target)
LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
# an HTML src/href attribute
HREF = re.compile(r"""(?:href|src)\s*=\s*["']([^"']+)["']""")
# a relative path that climbs out of its folder, anywhere in a cell's text (prose, code, outputs)
CLIMB = re.compile(r"(?<![\w./])((?:\.\./)+[\w.-][\w./-]*)")


def load(path):
    return json.loads(path.read_text(encoding="utf-8"))


def code_cells(nb):
    return [c for c in nb["cells"] if c["cell_type"] == "code"]


def source(cell):
    return "".join(cell["source"])


def local_targets(text):
    """Link targets of a cell that name a file (no URL scheme, no in-page anchor)."""
    targets = LINK.findall(text) + HREF.findall(text)
    return [t.split("#")[0] for t in targets
            if not re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", t) and not t.startswith("#") and t.split("#")[0]]


def test_the_suite_has_at_least_eight_notebooks():
    assert len(NOTEBOOKS) >= 8, [p.name for p in NOTEBOOKS]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_code_cell_was_executed_in_order(path):
    """Each code cell has an execution count, counted up from 1 in reading order (one run, top to bottom)."""
    counts = [c.get("execution_count") for c in code_cells(load(path))]
    assert counts, f"{path.name} has no code cell"
    missing = [i for i, n in enumerate(counts) if n is None]
    assert not missing, f"{path.name}: code cells {missing} stored without execution"
    assert counts == list(range(1, len(counts) + 1)), f"{path.name}: execution counts {counts} (not one run in order)"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_no_stored_error(path):
    for i, cell in enumerate(code_cells(load(path))):
        for out in cell.get("outputs", []):
            assert out["output_type"] != "error", f"{path.name}, code cell {i}: {out.get('ename')}: {out.get('evalue')}"
            if out["output_type"] == "stream" and out.get("name") == "stderr":
                assert "Traceback" not in "".join(out["text"]), f"{path.name}, code cell {i}: a traceback on stderr"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_at_least_one_figure_is_stored(path):
    figures = sum(1 for c in code_cells(load(path)) for out in c.get("outputs", [])
                  if "image/png" in out.get("data", {}) or "image/svg+xml" in out.get("data", {}))
    assert figures >= 1, f"{path.name} stores no figure"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_the_last_code_cell_asserts(path):
    assert re.search(r"^\s*assert\b", source(code_cells(load(path))[-1]), re.M), f"{path.name} does not end with its assert cell"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_links_stay_in_the_repository_and_resolve(path):
    """Relative links resolve to files of the repository; no absolute path, no sibling checkout."""
    nb = load(path)
    for i, cell in enumerate(nb["cells"]):
        text = source(cell)
        for climb in CLIMB.findall(text):  # read from the notebook's folder or from the repository's root
            places = [(base / climb).resolve() for base in (path.parent, ROOT)]
            assert any(p.is_relative_to(ROOT) and p.exists() for p in places), \
                f"{path.name}, cell {i}: {climb} is not a file of the repository"
        for target in (local_targets(text) if cell["cell_type"] == "markdown" else []):
            assert not target.startswith("/"), f"{path.name}, cell {i}: absolute link {target}"
            resolved = (path.parent / target).resolve()
            assert resolved.is_relative_to(ROOT), f"{path.name}, cell {i}: {target} leaves the repository"
            assert resolved.exists(), f"{path.name}, cell {i}: {target} does not exist"


def test_the_checks_catch_what_they_look_for(tmp_path):
    """The helpers above fire on a constructed bad notebook (so a pass means something)."""
    assert local_targets("see [the errata](../docs/errata.md#e3) and ![f](fig.png) and [w](https://x.org)") == ["../docs/errata.md", "fig.png"]
    assert local_targets('<img src="../../outside.png">') == ["../../outside.png"]
    outside = (ROOT / "notebooks" / "../../outside.png").resolve()
    assert not outside.is_relative_to(ROOT)
    assert CLIMB.findall("read ../docs/errata.md and ../../x/paper.md, not a/../b") == ["../docs/errata.md", "../../x/paper.md"]
