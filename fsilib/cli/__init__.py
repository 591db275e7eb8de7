"""The subcommands of ``python -m fsilib`` (the entry point, parser and dispatch are in fsilib.__main__)."""
