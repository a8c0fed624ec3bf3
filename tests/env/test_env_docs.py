"""Every Python example of docs/env.md runs as written from a folder outside the repository (issue #28 §2:
each tested library's example; issue #32 §3: packaged mission names, as a pip user has no missions/)."""

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parents[2] / "docs" / "env.md"
BLOCKS = re.findall(r"```python\n(.*?)```", DOC.read_text(encoding="utf-8"), flags=re.S)
OPTIONAL = ("supersuit", "stable_baselines3", "torchrl")  # the rl extra's


def test_the_page_has_its_examples():
    assert len(BLOCKS) >= 6
    text = "\n".join(BLOCKS)
    assert "missions/" not in text  # packaged names only
    for library in ("supersuit", "stable_baselines3", "torchrl", "VectorEnv", "pickle"):
        assert library in text


@pytest.mark.parametrize("block", BLOCKS, ids=[f"block{i}" for i in range(len(BLOCKS))])
def test_an_example_runs_as_written(block, tmp_path):
    for module in OPTIONAL:
        if re.search(rf"^(from|import) {module}\b", block, flags=re.M) and not importlib.util.find_spec(module):
            pytest.skip(f"needs the rl extra ({module})")
    out = subprocess.run([sys.executable, "-c", "import torch; torch.set_num_threads(1)\n" + block
                          if "torch" in block or any(m in block for m in OPTIONAL) else block],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-3000:]
