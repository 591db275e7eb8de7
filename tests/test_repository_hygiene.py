"""The repository stands alone and its code says what it is, not how it got there.

Every text file of the repository (code, tests, benchmarks, notebooks' sources, docs, README) is
read: none names a path outside the repository (a sibling checkout, an absolute path of a
machine) or a tracker issue by number. The patterns are written so that this file does not
match itself.
"""
import json
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TEXT = {".py", ".md", ".toml", ".txt", ".cfg", ".ipynb", ".csv", ".json", ".yml", ".yaml", ""}

FORBIDDEN = {
    "a sibling checkout": re.compile(r"\.\./s[h]ared\b"),
    "an absolute path of this machine": re.compile(r"/w[o]rk/(?:main|wt-|s[h]ared|\.library)"),
    "a tracker issue number": re.compile(r"\b[Ii]ss[u]es? ?#?\d+\b"),
}


def tracked_files():
    try:
        names = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    except (OSError, subprocess.CalledProcessError):  # not a git checkout: every file under the root
        names = [str(p.relative_to(ROOT)) for p in ROOT.rglob("*") if p.is_file() and ".git" not in p.parts]
    return [ROOT / n for n in names if (ROOT / n).suffix in TEXT and (ROOT / n).is_file()]


def readable_text(path):
    """The text a reader sees: a notebook's cell sources (its outputs are a run's record), any other file whole."""
    text = path.read_text(encoding="utf-8", errors="replace")
    if path.suffix == ".ipynb":
        return "\n".join("".join(c["source"]) for c in json.loads(text)["cells"])
    return text


FILES = tracked_files()


def test_the_repository_is_read():
    assert len(FILES) > 50 and any(p.name == "README.md" for p in FILES)


@pytest.mark.parametrize("what", sorted(FORBIDDEN))
def test_no_file_names(what):
    pattern = FORBIDDEN[what]
    hits = [f"{p.relative_to(ROOT)}:{readable_text(p)[:m.start()].count(chr(10)) + 1}: {m.group(0)}"
            for p in FILES for m in [pattern.search(readable_text(p))] if m]
    assert not hits, f"{what}: " + "; ".join(hits)


def test_the_patterns_match_what_they_forbid():
    assert FORBIDDEN["a sibling checkout"].search("see ../" + "shared/paper/paper.md")
    assert FORBIDDEN["an absolute path of this machine"].search("/" + "work/main/fsilib")
    assert FORBIDDEN["a tracker issue number"].search("(is" + "sue 6)") and FORBIDDEN["a tracker issue number"].search("Is" + "sue #12")
    assert not FORBIDDEN["a tracker issue number"].search("a known issue with the grid")
