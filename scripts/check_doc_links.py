#!/usr/bin/env python3
"""Every relative link in the project's markdown resolves: to a file or folder inside the
repository, and where it names a heading (`page.md#anchor`, `#anchor`), to a heading of that
page (GitHub's anchors). Links inside code are not links and are skipped; http(s) and mailto
links are not checked.

    scripts/check_doc_links.py [FILE.md ...]   (default: README.md, ARCHITECTURE.md, docs/*.md,
                                                 bench/results/*.md)
Exit status 1 with one line per broken link (file:line: target: why).
"""

import glob
import os
import re
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
FENCE = re.compile(r"^\s*(```|~~~)")
CODE_SPAN = re.compile(r"(`+).*?\1")


def prose(path):
    """The page with fenced code blanked and inline code removed, line numbers kept (a link's
    text may span lines)."""
    fenced, out = False, []
    with open(path, encoding="utf-8") as f:
        for line in f:
            if FENCE.match(line):
                fenced = not fenced
                out.append("")
            else:
                out.append("" if fenced else CODE_SPAN.sub("", line.rstrip("\n")))
    return "\n".join(out)


def slug(heading):
    text = re.sub(r"<[^>]+>", "", heading).strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path, cache={}):
    if path not in cache:
        seen, out = {}, set()
        fenced = False
        with open(path, encoding="utf-8") as f:
            for line in f:
                if FENCE.match(line):
                    fenced = not fenced
                    continue
                m = None if fenced else re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
                if m:
                    s = slug(m.group(1))
                    k = seen.get(s, 0)
                    seen[s] = k + 1
                    out.add(s if k == 0 else f"{s}-{k}")
        cache[path] = out
    return cache[path]


def check(path):
    errors = []
    base = os.path.dirname(os.path.abspath(path))
    text = prose(path)
    for m in LINK.finditer(text):
        n = text.count("\n", 0, m.end()) + 1
        target = m.group(1)
        if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I):  # http:, https:, mailto:
            continue
        file_part, _, anchor = target.partition("#")
        dest = os.path.abspath(path) if not file_part else os.path.normpath(
            os.path.join(base, file_part))
        where = f"{os.path.relpath(path, ROOT)}:{n}: {target}"
        if os.path.commonpath([dest, ROOT]) != ROOT:
            errors.append(f"{where}: outside the repository")
        elif not os.path.exists(dest):
            errors.append(f"{where}: no such file")
        elif anchor and dest.endswith(".md") and anchor.lower() not in anchors(dest):
            errors.append(f"{where}: no heading with anchor #{anchor}")
    return errors


def main(argv):
    files = argv or [os.path.join(ROOT, p) for p in ["README.md", "ARCHITECTURE.md"]] + sorted(
        glob.glob(os.path.join(ROOT, "docs", "*.md")) +
        glob.glob(os.path.join(ROOT, "bench", "results", "*.md")))
    errors = []
    for f in files:
        errors += check(f)
    for e in errors:
        print(e)
    print(f"check_doc_links: {len(files)} files, {len(errors)} broken links")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
