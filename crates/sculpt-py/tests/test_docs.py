"""docs/python.md's example runs as written."""

from __future__ import annotations

import re

from conftest import ROOT


def test_the_first_session_example_runs():
    text = (ROOT / "docs" / "python.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "docs/python.md has a python example"
    exec(compile(blocks[0], "docs/python.md", "exec"), {})
