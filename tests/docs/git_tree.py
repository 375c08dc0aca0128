"""The files git tracks in a checkout: what a code host shows, and so what the document
checks (check_links.py, no_worklog_words.py) read."""
import subprocess


def git(repo, *args):
    """stdout of `git -C repo args...` as bytes; CalledProcessError on a failure, and
    FileNotFoundError where git is not installed."""
    return subprocess.run(["git", "-C", repo, *args], check=True, capture_output=True).stdout


def tracked_files(repo):
    """The paths git tracks in repo, relative to its root ('/'-separated; -z, so that a name
    with a space or a quote comes back as it is). Raises as git() does where repo is no
    git checkout."""
    return [f for f in git(repo, "ls-files", "-z").decode("utf-8", "replace").split("\0") if f]
