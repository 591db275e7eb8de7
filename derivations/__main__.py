"""``python -m derivations [--check]``: print every derivation into ``fsilib/_generated``.

Every module of this package that defines ``generate()`` is a derivation: ``generate()`` runs the
derivation's own symbolic checks (asserting them) and returns ``(description, kernels)``; its
kernels are written to ``fsilib/_generated/<module>.py``. With ``--check`` nothing is written and
the exit status is 1 when any committed file differs from what its derivation prints now.
"""
from __future__ import annotations

import argparse
import difflib
import importlib
import pkgutil
import re
import sys
import time
from pathlib import Path

import sympy as sp

import derivations
from derivations.codegen import render_module

GENERATED = Path(__file__).resolve().parent.parent / "fsilib" / "_generated"


def derivation_modules():
    """Names of the derivation modules, sorted (deterministic order)."""
    names = []
    for info in pkgutil.iter_modules(derivations.__path__):
        if info.name.startswith("_") or info.name == "codegen":
            continue
        module = importlib.import_module(f"derivations.{info.name}")
        if hasattr(module, "generate"):
            names.append(info.name)
    return sorted(names)


def rendered(only=None):
    """{path: text} for every generated file (or only those of the named derivations)."""
    out = {}
    for name in derivation_modules():
        if only and name not in only:
            continue
        module = importlib.import_module(f"derivations.{name}")
        description, kernels = module.generate()
        out[GENERATED / f"{name}.py"] = render_module(name, kernels, description)
    return out


def _recorded_sympy(files):
    """The SymPy releases named in the headers of the committed generated files."""
    found = set()
    for path in files:
        if path.exists():
            m = re.search(r"^# SymPy (\S+);", path.read_text(), flags=re.M)
            if m:
                found.add(m.group(1))
    return found


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m derivations", description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="compare with the committed files, write nothing")
    parser.add_argument("--only", nargs="+", metavar="NAME", help="only these derivation modules")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    files = rendered(args.only)
    status = 0
    if args.check:
        for path, text in files.items():
            old = path.read_text() if path.exists() else ""
            if old != text:
                status = 1
                diff = difflib.unified_diff(old.splitlines(), text.splitlines(), str(path), "derivation", lineterm="")
                print("\n".join(list(diff)[:40]))
        known = {p.name for p in files} | {"__init__.py"}
        for stray in sorted(GENERATED.glob("*.py")):
            if not args.only and stray.name not in known:
                print(f"{stray}: no derivation generates this file")
                status = 1
        print(("generated code matches its derivations" if status == 0 else "generated code is stale")
              + f" ({len(files)} files, {time.perf_counter() - start:.1f} s)")
        recorded = _recorded_sympy(files)
        if status and recorded - {sp.__version__}:
            print(f"the committed files were printed by SymPy {', '.join(sorted(recorded))}, this is SymPy "
                  f"{sp.__version__}: install the pinned release (pip install -r environment.txt) and check again")
        return status
    GENERATED.mkdir(parents=True, exist_ok=True)
    init = GENERATED / "__init__.py"
    init_text = '"""Generated code only: every module here is written by `python -m derivations`. Do not edit."""\n'
    if not init.exists() or init.read_text() != init_text:
        init.write_text(init_text)
    for path, text in files.items():
        if not path.exists() or path.read_text() != text:
            path.write_text(text)
            print(f"wrote {path.relative_to(GENERATED.parent.parent)}")
    print(f"{len(files)} generated files up to date ({time.perf_counter() - start:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
