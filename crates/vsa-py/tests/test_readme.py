"""The README's Python example runs as written (from the repository root) and prints sensible numbers."""

import contextlib
import io
import os
import re

import numpy as np

from conftest import ROOT


def python_examples():
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Python") :]
    section = section[: section.index("\n## ", 1)]
    return re.findall(r"```python\n(.*?)```", section, re.S)


def test_readme_python_example_runs():
    blocks = python_examples()
    assert len(blocks) == 1
    code = blocks[0]
    assert len(code.strip().splitlines()) == 5
    here = os.getcwd()
    out = io.StringIO()
    namespace = {}
    try:
        os.chdir(ROOT)
        with contextlib.redirect_stdout(out):
            exec(compile(code, "README.md", "exec"), namespace)
    finally:
        os.chdir(here)
    best = namespace["best"]
    assert best.k.shape == (7,) and np.all(best.k >= 10) and np.all(best.k <= 1e4)
    assert np.isfinite(best.objective) and best.objective > 0
    assert out.getvalue().strip()
