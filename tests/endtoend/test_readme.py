"""README's Python blocks run as written, one after the other in one session: what a newcomer copies first."""

from __future__ import annotations

import re

from helpers import ROOT

BLOCKS = re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(encoding="utf-8"), flags=re.DOTALL)


def test_the_readme_python_blocks_run_in_one_session(tmp_path, monkeypatch):
    assert len(BLOCKS) >= 2
    monkeypatch.chdir(tmp_path)  # a block that writes files writes them here
    namespace = {"__name__": "readme"}
    for index, block in enumerate(BLOCKS):
        exec(compile(block, f"README.md python block {index + 1}", "exec"), namespace)
    assert namespace["sb"].contact_force.shape == (1, 3, 7)  # the sleepers block: 3 wheels, n = -3..3
