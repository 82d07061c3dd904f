"""The documentation's relative links and pictures point at files that git tracks (so they are
there on a fresh clone)."""

import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
# Inline links and images (<destination> or plain, with or without a title), reference
# definitions, and src="…" / src='…'.
LINK = re.compile(
    r"\]\(\s*<([^>]+)>[^)]*\)"
    r"|\]\(\s*([^)\s<]+)(?:\s+[\"'(][^)]*)?\)"
    r"|^\s*\[[^\]]+\]:\s*(\S+)"
    r"|src=[\"']([^\"']+)[\"']",
    re.MULTILINE,
)


def git_files(*patterns):
    out = subprocess.run(
        ["git", "ls-files", *patterns], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout
    return out.split()


TRACKED = set(git_files())
TRACKED_DIRS = {parent.as_posix() for p in TRACKED for parent in Path(p).parents}


def tracked_markdown():
    return sorted(ROOT / p for p in git_files("*.md"))


def relative_targets(text):
    for m in LINK.finditer(text):
        target = next(g for g in m.groups() if g is not None).split("#")[0]
        if target and not re.match(r"[a-z]+:", target):
            yield target


def is_tracked(doc, target):
    path = (doc.parent / target).resolve()
    try:
        rel = path.relative_to(ROOT).as_posix()
    except ValueError:
        return False
    return rel in TRACKED or rel in TRACKED_DIRS


def test_the_link_pattern_finds_every_form():
    text = (
        '[a](a.md) ![b](b.png "title") [c]( <c d.md> )\n'
        "[ref]: e.md\n"
        "<img src=\"f.png\"> <img src='g.png'> [web](https://x.org/h.md) [top](#i)\n"
    )
    assert list(relative_targets(text)) == ["a.md", "b.png", "c d.md", "e.md", "f.png", "g.png"]


def test_the_readme_and_docs_are_found():
    names = {p.relative_to(ROOT).as_posix() for p in tracked_markdown()}
    assert {"README.md", "docs/walking.md", "docs/controller.md"} <= names


@pytest.mark.parametrize("doc", tracked_markdown(), ids=lambda p: p.relative_to(ROOT).as_posix())
def test_relative_links_resolve_to_tracked_files(doc):
    missing = [t for t in relative_targets(doc.read_text()) if not is_tracked(doc, t)]
    assert not missing, f"{doc.relative_to(ROOT)} links to files git does not track: {missing}"
