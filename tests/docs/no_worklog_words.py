#!/usr/bin/env python3
"""The project's files and messages speak of the project, not of the work that made it.

A measurement is dated by commit and machine; a note says what the code does and why. Words
of a work log (a numbered work period, "this one", "earlier ones": WORD below) tell a reader
nothing they can check, so no tracked file may hold one, and no commit message after the
baseline (the history before it cannot be rewritten).

    no_worklog_words.py REPO [--base COMMIT]   check REPO's tracked files and its commits after COMMIT
    no_worklog_words.py --self-test            plant mentions in a scratch repository: each must be caught

Exit status: 0 clean, 1 a mention found (each printed as file:line or commit), 77 (a skip
for ctest) where REPO is not a git checkout.

This file holds the pattern list, so it is the one tracked file the check leaves out; it
spells the word in two halves, so that the tree itself holds no mention of it.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

sys.dont_write_bytecode = True  # (no __pycache__ beside the sources)
from git_tree import git, tracked_files  # noqa: E402

# Commits up to this one (the point where this check came in) are history; later ones are
# checked. Override with --base.
BASELINE = "1b1aa2f"

# The word for a period of work, in any form: singular, plural, possessive, hyphenated.
WORD = "ses" + "sion"
PATTERNS = [re.compile(rf"\b{WORD}s?\b", re.IGNORECASE)]

# Technical senses of the word that are no work log, kept narrow: a login or terminal one
# and a POSIX process one (setsid), should a script or doc ever need to say so.
ALLOWED = [
    re.compile(rf"\b(login|ssh|tmux|screen|terminal|shell|process)\s+{WORD}s?\b", re.IGNORECASE),
    re.compile(rf"\b{WORD}\s+(leader|id)\b", re.IGNORECASE),
]

SELF = "tests/docs/no_worklog_words.py"


def mentions(text):
    """The line numbers (1-based) and lines of text that hold a work-log word."""
    found = []
    for n, line in enumerate(text.splitlines(), 1):
        rest = line
        for allowed in ALLOWED:
            rest = allowed.sub(" ", rest)
        if any(p.search(rest) for p in PATTERNS):
            found.append((n, line.strip()))
    return found


def check_files(repo):
    problems = []
    for rel in tracked_files(repo):
        if rel == SELF:
            continue
        path = os.path.join(repo, rel)
        if not os.path.isfile(path) or os.path.islink(path):
            continue
        with open(path, "rb") as f:
            data = f.read()
        if b"\0" in data[:8192]:  # binary: images, EXR frames
            continue
        for n, line in mentions(data.decode("utf-8", "replace")):
            problems.append(f"{rel}:{n}: {line}")
    return problems


def check_commits(repo, base):
    """Messages of the commits after base; a note (and no check) where base is unknown."""
    try:
        git(repo, "rev-parse", "--verify", "--quiet", base + "^{commit}")
    except subprocess.CalledProcessError:
        return [], f"baseline {base} not in this clone (shallow?): commit messages not checked"
    log = git(repo, "log", "--format=%h%x00%B%x00", f"{base}..HEAD").decode("utf-8", "replace")
    fields = log.split("\0")
    problems = []
    for h, body in zip(fields[0::2], fields[1::2]):
        for n, line in mentions(body):
            problems.append(f"commit {h.strip()}, message line {n}: {line}")
    return problems, None


def run(repo, base):
    try:
        git(repo, "rev-parse", "--git-dir")
    except (subprocess.CalledProcessError, FileNotFoundError):
        print(f"no_worklog_words: {repo} is not a git checkout; nothing to check")
        return 77
    problems = check_files(repo)
    commit_problems, note = check_commits(repo, base)
    problems += commit_problems
    if note:
        print("no_worklog_words: " + note)
    for p in problems:
        print(p)
    if problems:
        print(f"no_worklog_words: {len(problems)} mention(s) of a work log; date a measurement by commit and "
              "machine, and say what the code does, not when it was written")
        return 1
    print(f"no_worklog_words: {len(tracked_files(repo))} tracked files and the commits after {base}: clean")
    return 0


def self_test():
    """A scratch repository: clean, then a planted file line, then a planted commit message."""
    word = WORD
    ok = True

    def expect(what, cond):
        nonlocal ok
        print(("ok   " if cond else "FAIL ") + what)
        ok = ok and cond

    with tempfile.TemporaryDirectory() as repo:
        def g(*args):
            subprocess.run(["git", "-C", repo, "-c", "user.name=check", "-c", "user.email=check@localhost", *args],
                           check=True, capture_output=True)

        def write(rel, text):
            os.makedirs(os.path.dirname(os.path.join(repo, rel)) or repo, exist_ok=True)
            with open(os.path.join(repo, rel), "w") as f:
                f.write(text)

        g("init", "-q")
        write("README.md", "The plate renders in 0.2 s (commit abc1234, 2-core AMD EPYC).\n")
        write("docs/FARM.md", f"A Slurm job outlives the login {word}; setsid makes the {word} leader.\n")
        g("add", "-A")
        g("commit", "-q", "-m", "baseline")
        base = subprocess.run(["git", "-C", repo, "rev-parse", "HEAD"], check=True, capture_output=True,
                              text=True).stdout.strip()
        expect("a clean tree passes, the technical senses allowed", run(repo, base) == 0)

        write("bench/README.md", f"Measured in the eleventh {word.capitalize()}.\n")
        write("src/a.h", f"// as the {word}'s start did\n")
        g("add", "-A")
        g("commit", "-q", "-m", "bench: figures")
        files = check_files(repo)
        expect("a planted line in a document is caught", any(p.startswith("bench/README.md:1:") for p in files))
        expect("a planted comment is caught", any(p.startswith("src/a.h:1:") for p in files))
        expect("the run fails on them", run(repo, base) == 1)

        g("rm", "-q", "bench/README.md", "src/a.h")
        g("commit", "-q", "-m", f"drop the notes of this {word}")
        commits, _ = check_commits(repo, base)
        expect("a planted commit message after the baseline is caught", len(commits) == 1)
        expect("the run fails on it", run(repo, base) == 1)
        head = subprocess.run(["git", "-C", repo, "rev-parse", "HEAD"], check=True, capture_output=True,
                              text=True).stdout.strip()
        expect("a message at or before the baseline is history, not checked", run(repo, head) == 0)
        expect("words that merely contain it pass", mentions(f"ob{word}al pos{word}s {word}s_x") == [])
    return 0 if ok else 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("repo", nargs="?", default=".")
    ap.add_argument("--base", default=BASELINE, help="commits after this one are checked (default %(default)s)")
    ap.add_argument("--self-test", action="store_true")
    a = ap.parse_args()
    sys.exit(self_test() if a.self_test else run(a.repo, a.base))


if __name__ == "__main__":
    main()
