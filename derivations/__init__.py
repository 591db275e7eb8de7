"""SymPy derivations of the paper, one module per derivation.

Each module exposes functions returning SymPy expressions, asserts its own checks, and (through
``generate()``) hands the kernels it derives to :mod:`derivations.codegen`, which prints them into
``fsilib/_generated``. The runtime package ``fsilib`` never imports SymPy.
"""
