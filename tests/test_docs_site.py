"""The README and the docs site as a new reader meets them: the Quick start is two commands and
the second is CI's, the home page lists every guide of the navigation, extras are spelled one way,
and no path names one machine's layout."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
PAGES = sorted((ROOT / "docs").glob("*.md"))
PROSE = [ROOT / "README.md", *PAGES, *sorted((ROOT / "benchmarks").glob("*.md"))]


def test_quick_start_is_two_commands_and_the_second_is_what_ci_runs():
    block = re.search(r"## Quick start\n\n```\n(.*?)```", README, re.S)
    assert block, "README has no Quick start block"
    lines = [line for line in block.group(1).splitlines() if line.strip()]
    assert len(lines) == 2, lines
    assert lines[0] == "python3 -m pip install . && adaptfuzz run paper"
    ci = (ROOT / ".ci" / "run").read_text().splitlines()
    assert lines[1] in ci, "the README's test line is not a line of .ci/run"


def test_the_readme_names_what_ci_installs_beside_the_test_line():
    for word in ("arm-none-eabi", "QEMU", "Chromium"):
        assert word.lower() in README.lower(), word


def _nav_pages() -> list[str]:
    text = (ROOT / "mkdocs.yml").read_text()
    return [p for p in re.findall(r":\s*([\w-]+\.md)\s*$", text, re.M) if p != "index.md"]


def test_the_home_page_lists_every_guide_of_the_navigation():
    home = (ROOT / "docs" / "index.md").read_text()
    guides = home[home.index("## Guides"):]
    missing = [p for p in _nav_pages() if f"]({p})" not in guides]
    assert not missing, f"docs/index.md's guides omit {missing}"


@pytest.mark.parametrize("path", PROSE, ids=lambda p: p.name)
def test_extras_are_spelled_one_way(path):
    text = path.read_text()
    assert not re.search(r"adaptfuzz\[\w+\]", text), "spell an extra as python3 -m pip install \".[extra]\""
    assert not re.search(r"pip install '\.\[", text), "spell an extra as python3 -m pip install \".[extra]\""


@pytest.mark.parametrize("path", [*PROSE, *sorted((ROOT / "benchmarks").glob("*.py"))], ids=lambda p: p.name)
def test_no_path_of_one_machines_layout(path):
    assert "/work/" not in path.read_text(), "name folders relative to the checkout (../shared/conformance)"
