#!/usr/bin/env python3
"""Every relative link and image of the project's Markdown resolves to a file in the tree.

    check_links.py REPO          README.md, docs/*.md and bench/*.md of REPO
    check_links.py --self-test   plant broken links in a scratch tree: each must be caught

A link is `[text](target)`, `![alt](target)`, a reference definition `[name]: target` or an
HTML `<img src>` / `<a href>`; links in code (fenced, indented or `inline`) are text, not links.
A path cited as `code` under one of the tree's top-level folders (`docs/FARM.md`) must
exist too. A target with a scheme (https:, mailto:) is left alone. A relative target must name a file or
folder inside REPO that git tracks (so that a code host shows it: an untracked or ignored file,
a build output or ../shared/ does not count); `#anchor`, alone or after a Markdown file, must
be one of that file's headings as a code host makes it (lower case, punctuation dropped,
spaces to hyphens, -1, -2 ... for repeats) or an explicit `id`/`name` anchor.
Exit status: 0 all resolve, 1 a broken link (each printed as file:line), 2 bad usage.
"""
import argparse
import glob
import os
import re
import subprocess
import sys
import tempfile
import urllib.parse

sys.dont_write_bytecode = True  # (no __pycache__ beside the sources)
from git_tree import tracked_files  # noqa: E402

INLINE = re.compile(r"\]\(\s*<?([^()\s<>]+(?:\([^()\s]*\)[^()\s<>]*)*)>?(?:\s+(?:\"[^\"]*\"|'[^']*'))?\s*\)")
REFDEF = re.compile(r"^ {0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s|$)")
HTML = re.compile(r"<(?:img|a|source)\b[^>]*?\b(?:src|href|srcset)\s*=\s*[\"']([^\"']+)[\"']", re.IGNORECASE)
HTML_ANCHOR = re.compile(r"<[a-z]+\b[^>]*?\b(?:id|name)\s*=\s*[\"']([^\"']+)[\"']", re.IGNORECASE)
SCHEME = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")
FENCE = re.compile(r"^ {0,3}(`{3,}|~{3,})")
HEADING = re.compile(r"^ {0,3}(#{1,6})\s+(.*?)\s*#*\s*$")


def prose_lines(text):
    """(line number, line) of the text outside code blocks, inline code spans blanked."""
    return [(n, re.sub(r"(`+)(.+?)\1", lambda s: " " * len(s.group(0)), line)) for n, line in prose_lines_raw(text)]


def prose_lines_raw(text):
    """(line number, line) of the text outside fenced and indented code blocks."""
    out, fence, prev_blank, in_indented = [], None, True, False
    for n, line in enumerate(text.splitlines(), 1):
        m = FENCE.match(line)
        if fence:
            if m and m.group(1)[0] == fence[0] and len(m.group(1)) >= len(fence):
                fence = None
            prev_blank = False
            continue
        if m:
            fence = m.group(1)
            continue
        blank = not line.strip()
        # an indented code block starts after a blank line (list items here indent by two)
        indented = (line.startswith("    ") or line.startswith("\t")) and (prev_blank or in_indented)
        in_indented = indented or (in_indented and blank)
        prev_blank = blank
        if indented:
            continue
        out.append((n, line))
    return out


def code_paths(text, top):
    """(line number, path) of each `inline code` token that names a path under one of the
    tree's top-level folders (`docs/FARM.md`, `tests/gpu/scenes/`), as the documents cite
    files; tokens with a placeholder or glob (`plate.####.exr`, `tests/<area>/`) are patterns."""
    for n, line in prose_lines_raw(text):
        for m in re.finditer(r"(`+)(.+?)\1", line):
            for tok in m.group(2).split():
                tok = tok.rstrip(",;:.)").lstrip("(")
                if "/" in tok and tok.split("/")[0] in top and not re.search(r"[*?#{}<>$%=\[\]]", tok):
                    yield n, tok.rstrip("/")


def slug(heading):
    """The anchor a code host gives a heading's text."""
    text = re.sub(r"!\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # images: their alt text
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)      # links: their text
    text = re.sub(r"<[^>]+>", "", text)                        # inline HTML
    text = text.replace("`", "").strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(text):
    seen, out = {}, set()
    for _, line in prose_lines(text):
        for a in HTML_ANCHOR.findall(line):
            out.add(a)
    fence = None
    for line in text.splitlines():
        m = FENCE.match(line)
        if fence or m:
            if fence and m and m.group(1)[0] == fence[0]:
                fence = None
            elif not fence and m:
                fence = m.group(1)
            continue
        h = HEADING.match(line)
        if h:
            s = slug(h.group(2))
            k = seen.get(s, 0)
            out.add(s if k == 0 else f"{s}-{k}")
            seen[s] = k + 1
    return out


def targets(text):
    for n, line in prose_lines(text):
        for rx in (INLINE, REFDEF, HTML):
            for t in rx.findall(line):
                yield n, t


class Tree:
    """The files a code host shows: git's tracked files, or every file where there is no git."""

    def __init__(self, root):
        self.root = os.path.realpath(root)
        try:
            self.files = set(tracked_files(self.root))
        except (subprocess.CalledProcessError, FileNotFoundError):
            self.files = None
        self.dirs = set()
        for f in self.files or ():
            d = os.path.dirname(f)
            while d:
                self.dirs.add(d)
                d = os.path.dirname(d)

    def has(self, rel):
        if self.files is None:
            return os.path.exists(os.path.join(self.root, rel))
        return rel in self.files or rel in self.dirs or rel == ""

    def top(self):
        """The top-level folders, the roots that `code` paths in the documents start from."""
        if self.files is None:
            return {d for d in os.listdir(self.root) if os.path.isdir(os.path.join(self.root, d))}
        return {f.split("/")[0] for f in self.files if "/" in f}

    def read(self, rel):
        with open(os.path.join(self.root, rel), encoding="utf-8", errors="replace") as f:
            return f.read()

    def documents(self):
        pats = ["README.md", "docs/*.md", "bench/*.md"]
        found = []
        for p in pats:
            for path in sorted(glob.glob(os.path.join(self.root, p))):
                rel = os.path.relpath(path, self.root)
                if self.files is None or rel in self.files:
                    found.append(rel)
        return found


def check(root):
    tree = Tree(root)
    problems, count = [], 0
    anchor_cache = {}
    for doc in tree.documents():
        text = tree.read(doc)
        for n, target in targets(text):
            if SCHEME.match(target) or target.startswith("//"):
                continue
            count += 1
            path, _, frag = target.partition("#")
            path = urllib.parse.unquote(path)
            if path.startswith("/"):
                rel = os.path.normpath(path.lstrip("/"))
            else:
                rel = os.path.normpath(os.path.join(os.path.dirname(doc), path)) if path else doc
            where = f"{doc}:{n}: {target}"
            if rel.startswith("..") or os.path.isabs(rel):
                problems.append(f"{where}: outside the tree (a code host cannot show it; write it as `code`)")
                continue
            rel = "" if rel == "." else rel
            if not tree.has(rel):
                problems.append(f"{where}: no such file in the tree" +
                                (" (it exists, but git does not track it)" if os.path.exists(os.path.join(tree.root, rel)) else ""))
                continue
            if frag and rel.endswith(".md"):
                if rel not in anchor_cache:
                    anchor_cache[rel] = anchors(tree.read(rel))
                if urllib.parse.unquote(frag) not in anchor_cache[rel]:
                    problems.append(f"{where}: no heading '#{frag}' in {rel}")
        for n, path in code_paths(text, tree.top()):
            count += 1
            if not tree.has(os.path.normpath(path)):
                problems.append(f"{doc}:{n}: `{path}`: no such file in the tree (cited as code)")
    return problems, count, len(tree.documents())


def run(root):
    problems, count, docs = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"check_links: {len(problems)} of {count} relative links broken")
        return 1
    print(f"check_links: {count} relative links and images in {docs} documents resolve")
    return 0


def self_test():
    ok = True

    def expect(what, cond):
        nonlocal ok
        print(("ok   " if cond else "FAIL ") + what)
        ok = ok and cond

    with tempfile.TemporaryDirectory() as root:
        def write(rel, text):
            os.makedirs(os.path.dirname(os.path.join(root, rel)) or root, exist_ok=True)
            with open(os.path.join(root, rel), "w") as f:
                f.write(text)

        write("docs/images/plate.png", "png")
        write("docs/TOOLS.md", "# Tools\n\n## cloudrender (`apps/cloudrender`)\n\n## Flags\n\n## Flags\n")
        good = ("# Project\n\n![the plate](docs/images/plate.png) see [tools](docs/TOOLS.md),\n"
                "[its flags](docs/TOOLS.md#flags-1), [the renderer](docs/TOOLS.md#cloudrender-appscloudrender),\n"
                "[up here](#project), [site](https://example.org/x.md), <img src=\"docs/images/plate.png\">\n"
                "[ref]: docs/TOOLS.md\n\n    [in code](nowhere.md)\n\n```\n[fenced](nowhere.md)\n```\n"
                "`[inline](nowhere.md)` `docs/TOOLS.md`, `docs/images/` `docs/plate.####.exr` `build/x`\n")
        write("README.md", good)
        write("bench/README.md", "# Bench\n\n[back](../README.md#project)\n")
        subprocess.run(["git", "-C", root, "init", "-q"], check=True)
        subprocess.run(["git", "-C", root, "add", "-A"], check=True)
        problems, count, _ = check(root)
        expect(f"good links pass ({count} checked)", problems == [] and count == 10)

        write("README.md", good + "![gone](docs/images/missing.png)\n[bad anchor](docs/TOOLS.md#flag)\n"
              "[outside](../shared/spec/SCENE.md) <img src='docs/images/nope.png'>\n[x]: docs/NOPE.md\n"
              "a cited file that moved: `docs/GONE.md`\n")
        write("docs/images/untracked.png", "png")
        write("bench/README.md", "# Bench\n\n[back](../README.md#nothing) ![u](../docs/images/untracked.png)\n")
        subprocess.run(["git", "-C", root, "add", "README.md", "bench/README.md"], check=True)
        problems, _, _ = check(root)
        for frag in ["missing.png", "#flag:", "outside the tree", "nope.png", "NOPE.md", "#nothing", "not track", "GONE.md"]:
            expect(f"a planted broken link is caught: {frag}", any(frag in p for p in problems))
        expect("nothing else is reported", len(problems) == 8)
    return 0 if ok else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("repo", nargs="?", default=".")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args()
    sys.exit(self_test() if a.self_test else run(a.repo))


if __name__ == "__main__":
    main()
