"""The equation → code index of the book: which docstrings of fsilib and derivations cite which
equation of the paper, read from the source (so the index cannot drift from the code).

    python docs/equation_index.py            # prints the Markdown table

A citation is "Eq. 3", "Eq. (3)", "Eqs. (37)–(40)", "Eqs. 63-64" or "Eqs. (3), (16), (17)" in a
module, class or function docstring; a range cites every equation in it.
"""
from __future__ import annotations

import ast
import importlib
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("fsilib", "derivations")
#: "Eq." or "Eqs." followed by numbers, parenthesised or not, joined by commas, "and" or dashes
CITATION = re.compile(r"Eqs?\.\s*((?:\(?\d{1,2}\)?(?:\s*(?:[–—-]|,|and|&)\s*)?)+)")
NUMBER = re.compile(r"\d{1,2}")
LAST_EQUATION = 64


def cited(text):
    """The equation numbers a text cites (ranges expanded), in order of first appearance."""
    out = []
    for m in CITATION.finditer(text):
        group = m.group(1)
        parts = re.split(r"\s*(?:,|and|&)\s*", group)
        for part in parts:
            nums = [int(n) for n in NUMBER.findall(part)]
            if len(nums) == 2 and re.search(r"[–—-]", part) and nums[0] < nums[1]:
                nums = list(range(nums[0], nums[1] + 1))
            out += [n for n in nums if 1 <= n <= LAST_EQUATION and n not in out]
    return out


def _generated(path):
    return "_generated" in path.parts


def _public(node, prefix):
    """(dotted name, node) of the public classes and functions under ``node``, methods named by their class."""
    for child in ast.iter_child_nodes(node):
        if isinstance(child, (ast.FunctionDef, ast.ClassDef)) and not child.name.startswith("_"):
            name = f"{prefix}.{child.name}"
            yield name, child
            if isinstance(child, ast.ClassDef):
                yield from _public(child, name)


def _public_path(name):
    """``pkg._private.obj`` as ``pkg.obj`` when the package re-exports it (readers import it from there)."""
    parts = name.split(".")
    private = next((i for i, part in enumerate(parts) if part.startswith("_") and i > 0), None)
    if private is None or private + 1 >= len(parts):
        return name
    package, obj = ".".join(parts[:private]), parts[private + 1]
    try:
        exported = getattr(importlib.import_module(package), obj, None)
        home = importlib.import_module(".".join(parts[:private + 1]))
    except ImportError:
        return name
    if exported is not None and exported is getattr(home, obj, None):
        return ".".join(parts[:private] + parts[private + 1:])
    return name


def citations(root=ROOT):
    """{equation: [(dotted object name, first docstring line)]} over the packages' hand-written code."""
    index = {}
    for package in PACKAGES:
        for path in sorted((root / package).rglob("*.py")):
            if _generated(path.relative_to(root)):
                continue
            module = ".".join(path.relative_to(root).with_suffix("").parts).replace(".__init__", "")
            tree = ast.parse(path.read_text(encoding="utf-8"))
            for name, node in [(module, tree)] + list(_public(tree, module)):
                doc = ast.get_docstring(node) or ""
                for eq in cited(doc):
                    index.setdefault(eq, []).append((_public_path(name), doc.strip().splitlines()[0] if doc.strip() else ""))
    return index


def markdown(root=ROOT):
    """The index as a Markdown page: one row per equation of the paper."""
    index = citations(root)
    lines = ["# Equation → code index", "",
             "Which part of fsilib (and of the SymPy derivations) implements or uses each equation of the paper,",
             "read from the docstrings by `docs/equation_index.py` when the book is built.", "",
             "| Eq. | where |", "|---|---|"]
    for eq in range(1, LAST_EQUATION + 1):
        where = index.get(eq, [])
        names = sorted({name for name, _ in where})
        cell = ", ".join(f"`{n}`" for n in names[:12]) + (f" and {len(names) - 12} more" if len(names) > 12 else "")
        lines.append(f"| ({eq}) | {cell or '—'} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(markdown())
