"""Checks a built book for mathematics that did not render: a ``$`` delimiter left in the page text.

MyST turns ``$…$`` and ``$$…$$`` into math elements; one it could not parse (a display block broken
across the lines of a list item, an unbalanced ``$``) stays in the page as raw TeX. Code, math
elements and scripts are removed first; what remains is the text a reader sees.

    python docs/check_rendered.py BUILD_DIR
"""
import re
import sys
from html.parser import HTMLParser
from pathlib import Path

SKIPPED = {"pre", "code", "script", "style"}
RAW_MATH = re.compile(r"\$\$|\$[^$\s][^$]*\\[a-zA-Z]+[^$]*\$")
VOID = {"br", "img", "hr", "meta", "link", "input", "col", "area", "base", "embed", "source", "track", "wbr"}


class _Text(HTMLParser):
    """The page's text outside code, scripts and math elements (class "math…")."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.stack, self.parts = [], []

    def handle_starttag(self, tag, attrs):
        if tag in VOID:
            return
        hidden = tag in SKIPPED or any(k == "class" and v and v.split()[0].startswith("math") for k, v in attrs)
        self.stack.append(hidden or (self.stack[-1] if self.stack else False))

    def handle_endtag(self, tag):
        if tag not in VOID and self.stack:
            self.stack.pop()

    def handle_data(self, data):
        if not (self.stack and self.stack[-1]):
            self.parts.append(data)


def visible_text(page):
    parser = _Text()
    parser.feed(page)
    return "".join(parser.parts)


def unrendered(build):
    """(page, excerpt) of every raw math delimiter left in the pages of ``build``."""
    found = []
    for path in sorted(Path(build).rglob("*.html")):
        text = visible_text(path.read_text(encoding="utf-8"))
        for m in RAW_MATH.finditer(text):
            found.append((str(path.relative_to(build)), text[max(0, m.start() - 60):m.end() + 60].replace("\n", " ")))
    return found


if __name__ == "__main__":
    assert visible_text('<p>a <span class="math">\\(x\\)</span> b</p>') == "a  b"
    assert RAW_MATH.search("the shock $$\\frac{a}{b}") and not RAW_MATH.search("costs $5 and $6")
    bad = unrendered(sys.argv[1])
    for page, excerpt in bad:
        print(f"{page}: unrendered math: …{excerpt}…")
    sys.exit(1 if bad else 0)
