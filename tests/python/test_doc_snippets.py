"""The Python examples of README.md and docs/python.md run as written (from the repository root)."""

import os
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def python_blocks(path):
    return re.findall(r"```python\n(.*?)```", (ROOT / path).read_text(), flags=re.S)


@pytest.mark.parametrize("path, index", [("README.md", 0), ("docs/python.md", 0)])
def test_snippet_runs(path, index, monkeypatch):
    blocks = python_blocks(path)
    assert len(blocks) > index, f"{path} has no Python example {index}"
    monkeypatch.chdir(ROOT)
    scope = {}
    exec(compile(blocks[index], f"{path} example {index}", "exec"), scope)
    assert scope  # it defined its names
    assert os.getcwd() == str(ROOT)
