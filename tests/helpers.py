"""Helpers shared by the test modules: the repository's paths (so a test finds them from any folder)."""

from __future__ import annotations

from pathlib import Path

#: The repository's root (the folder holding ``symbogie/``, ``tests/``, ``examples/``).
ROOT = Path(__file__).resolve().parent.parent
#: The example model and study files.
EXAMPLES = ROOT / "examples"
