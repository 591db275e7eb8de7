"""The ``reference`` subcommand of ``python -m fsilib``."""
from __future__ import annotations

import os
from pathlib import Path

from .._io import sha256_file
from .catalogue import CASES
from .io import generate, regenerate
from .schema import SpecError, load_spec


def main(args):
    """The ``reference`` subcommand (called by fsilib.__main__): returns the exit status."""
    if args.list:
        for name, spec in CASES.items():
            print(f"{name}: {spec['description']}")
        return 0
    if args.from_sidecar:
        new, same = regenerate(args.from_sidecar, args.out)
        for f, ok in same.items():
            print(f"{'identical' if ok else 'DIFFERS'}: {os.path.join(args.out, f)}")
        return 0 if all(same.values()) else 1
    if args.case:
        if args.case not in CASES:
            raise SpecError(f"--case {args.case!r} is unknown: python -m fsilib reference --list shows the catalogue")
        spec, source = CASES[args.case], {"case": args.case}
        cmd = ["python", "-m", "fsilib", "reference", "--case", args.case, "--out", args.out]
    else:
        spec = load_spec(args.spec)
        source = {"spec_file": str(Path(args.spec).resolve()), "spec_sha256": sha256_file(args.spec)}
        cmd = ["python", "-m", "fsilib", "reference", "--spec", args.spec, "--out", args.out]
    side = generate(spec, args.out, command_line=cmd, source=source)
    for f in side["files"]:
        print(os.path.join(args.out, f))
    print(os.path.join(args.out, side["name"] + ".json"))
    return 0
