"""The README's Python example runs as printed: one safe case, one stopping case."""

import contextlib
import io
import os
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_readme_python_example():
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks, "no Python example in the README"
    out = io.StringIO()
    cwd = os.getcwd()
    try:
        os.chdir(ROOT)  # its paths are relative to the repository
        with contextlib.redirect_stdout(out):
            exec(compile(blocks[0], "README.md", "exec"), {})
    finally:
        os.chdir(cwd)
    assert out.getvalue().split() == ["safe", "stop"]
