"""Generated code only: every module here is written by `python -m derivations`. Do not edit."""
