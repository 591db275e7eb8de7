"""File writing shared by the whole library: atomic writes and file hashes.

Every file fsilib writes goes through :class:`AtomicFiles` (or :func:`atomic_write` for one file):
it is written under a temporary name in its destination folder and renamed only when complete, so
a reader never sees a half-written file, and on any error the temporaries are removed.
"""
from __future__ import annotations

import hashlib
import os
import tempfile
from pathlib import Path


def new_file_mode():
    """The permissions ``open()`` gives a new file (0o666 less the umask): mkstemp makes 0600 files."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


class AtomicFiles:
    """Temporaries in one folder, renamed together by :meth:`commit`; a context manager.

    Leaving the ``with`` block without a complete commit (an error while writing or renaming)
    removes every temporary that has not been renamed yet.
    """

    def __init__(self, folder):
        self.folder = Path(folder)
        self.pending = []  # (temporary path, final path) in the order of the renames

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        for tmp, _ in self.pending:
            if os.path.exists(tmp):
                os.remove(tmp)
        self.pending = []
        return False

    def temporary(self, name):
        """The path of a new empty temporary for ``folder/name`` (hidden, ending in .tmp)."""
        fd, tmp = tempfile.mkstemp(dir=self.folder, prefix=f".{name}.", suffix=".tmp")
        os.close(fd)
        self.pending.append((tmp, self.folder / name))
        return tmp

    def commit(self, remove_first=()):
        """Give the temporaries a new file's permissions, remove the paths ``remove_first``, then rename
        the temporaries to their final names in the order they were made."""
        mode = new_file_mode()
        for tmp, _ in self.pending:
            os.chmod(tmp, mode)
        for path in remove_first:
            path = Path(path)
            if path.is_file() or path.is_symlink():
                os.remove(path)
        for tmp, final in self.pending:
            os.replace(tmp, final)
        self.pending = []


def atomic_write(path, writer):
    """Write the file ``path`` by calling ``writer(temporary path)``; renamed to ``path`` when complete.

    The folder of ``path`` must exist. Returns ``path`` as a string.
    """
    path = Path(path)
    with AtomicFiles(path.parent) as files:
        writer(files.temporary(path.name))
        files.commit()
    return str(path)


def sha256_file(path):
    """The sha256 hex digest of a file's bytes, read in 1 MiB chunks."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()
