"""The scripts of `docs/python.md` run as written: each Python block, from a folder that has the
repository's `data/` (as the repository root has), in a fresh interpreter."""

from __future__ import annotations

import re
import subprocess
import sys
import textwrap

import pytest

from conftest import REPO

PAGE = REPO / "docs" / "python.md"


def scripts():
    """The page's Python blocks, in order (those inside a list item dedented)."""
    found = re.findall(r"^( *)```python\n(.*?)^\1```", PAGE.read_text(), flags=re.S | re.M)
    return [textwrap.dedent(code) for _, code in found]


def test_the_page_has_its_scripts():
    names = [s.splitlines()[0] for s in scripts()]
    assert len(names) == 8, names


@pytest.mark.parametrize("index", range(len(scripts())))
def test_a_script_of_the_page_runs_as_written(index, tmp_path):
    (tmp_path / "data").symlink_to(REPO / "data")
    run = subprocess.run([sys.executable, "-c", scripts()[index]], cwd=tmp_path,
                         capture_output=True, text=True, timeout=900)
    assert run.returncode == 0, f"script {index} of {PAGE.name}:\n{scripts()[index]}\n{run.stderr}"
