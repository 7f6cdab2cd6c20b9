#!/usr/bin/env python3
"""Checks the relative links of the repository's Markdown pages.

    python3 .ci/check_links.py [FILE_OR_DIR ...]

Without arguments it reads README.md, BENCHMARKS.md and every ``*.md``
under docs/. For every inline link or image, ``[text](target)`` and
``![alt](target)``, and every reference definition ``[label]: target``
outside code (fenced blocks and inline code spans are skipped):

- a target with a scheme (``https:``, ``mailto:``) is not checked;
- a relative path must name a file or folder of the tree, relative to
  the page that links to it;
- an anchor (``page.md#heading`` or ``#heading``) must be one of the
  anchors the target page's headings get, as GitHub makes them
  (lowercase, punctuation dropped, spaces to hyphens, ``-1``, ``-2``
  for repeats), or an explicit ``<a id="...">`` / ``<a name="...">``.

Prints every broken link as ``page:line: target: why`` and exits with 1
if there is one. Standard library only.
"""

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

INLINE = re.compile(r"!?\[(?:[^\[\]]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
HEADING = re.compile(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
HTML_ID = re.compile(r"<a\s+(?:id|name)=\"([^\"]+)\"")
FENCE = re.compile(r"^\s{0,3}(```|~~~)")
CODE_SPAN = re.compile(r"(`+)(.+?)\1")
SCHEME = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")


def prose_lines(text: str):
    """(line number, line) of the lines outside fenced code blocks."""
    fence = None
    for number, line in enumerate(text.splitlines(), start=1):
        m = FENCE.match(line)
        if m:
            if fence is None:
                fence = m.group(1)
            elif m.group(1) == fence:
                fence = None
            continue
        if fence is None:
            yield number, line


def slug(heading: str) -> str:
    """The anchor GitHub gives a heading's text (before de-duplication)."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # links: their text
    text = re.sub(r"<[^>]+>", "", text)  # inline HTML
    text = text.strip().lower()
    text = "".join(c for c in text if c.isalnum() or c in " -_")
    return text.replace(" ", "-")


def anchors(page: Path, cache: dict) -> set:
    """Every anchor of a Markdown page."""
    if page not in cache:
        seen: dict = {}
        found = set()
        text = page.read_text(encoding="utf-8")
        for _, line in prose_lines(text):
            found.update(HTML_ID.findall(line))
            m = HEADING.match(line)
            if not m:
                continue
            base = slug(m.group(2))
            n = seen.get(base, 0)
            seen[base] = n + 1
            found.add(base if n == 0 else f"{base}-{n}")
        cache[page] = found
    return cache[page]


def targets(line: str):
    """The link targets of one line of prose, code spans left out."""
    line = CODE_SPAN.sub("", line)
    yield from INLINE.findall(line)
    m = REFERENCE.match(line)
    if m:
        yield m.group(1)


def check(page: Path, cache: dict) -> list:
    """The broken links of one page, as messages."""
    problems = []
    rel_page = page.relative_to(ROOT)
    for number, line in prose_lines(page.read_text(encoding="utf-8")):
        for target in targets(line):
            if SCHEME.match(target):
                continue
            path_part, _, fragment = target.partition("#")
            dest = (page.parent / path_part).resolve() if path_part else page
            where = f"{rel_page}:{number}: {target}"
            try:
                rel_dest = dest.relative_to(ROOT).as_posix()
            except ValueError:
                problems.append(f"{where}: points outside the repository")
                continue
            if not dest.exists():
                problems.append(f"{where}: no such file")
                continue
            if fragment:
                if dest.is_dir() or dest.suffix != ".md":
                    problems.append(f"{where}: an anchor into a file that is not Markdown")
                elif fragment not in anchors(dest, cache):
                    problems.append(f"{where}: no heading with this anchor in {rel_dest}")
    return problems


def pages(args: list) -> list:
    """The Markdown files named, or found under the folders named."""
    if not args:
        args = ["README.md", "BENCHMARKS.md", "docs"]
    found = []
    for arg in args:
        path = (ROOT / arg) if not Path(arg).is_absolute() else Path(arg)
        if path.is_dir():
            found.extend(sorted(path.rglob("*.md")))
        elif path.exists():
            found.append(path.resolve())
    return found


def main(argv: list) -> int:
    cache: dict = {}
    checked = pages(argv)
    problems = [p for page in checked for p in check(page, cache)]
    for p in problems:
        print(p)
    print(f"{len(checked)} pages, {len(problems)} broken links")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
