"""Strip outputs and execution counts from notebooks (run before committing them).

Usage: ``python tools/strip_notebooks.py [notebooks/*.ipynb]`` (default: every
notebook under ``notebooks/`` and ``notebooks/solutions/``). Exit status 1 with
``--check`` if any notebook would change.
"""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat


def strip(nb) -> bool:
    """Clear outputs and execution counts in place; return True if anything changed."""
    changed = False
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        if cell.get("outputs") or cell.get("execution_count") is not None:
            changed = True
        cell.outputs = []
        cell.execution_count = None
        for key in ("execution", "collapsed", "scrolled"):
            if key in cell.metadata:
                del cell.metadata[key]
                changed = True
    if "widgets" in nb.metadata:
        del nb.metadata["widgets"]
        changed = True
    return changed


def main(argv=None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    check = "--check" in args
    args = [a for a in args if a != "--check"]
    root = Path(__file__).resolve().parent.parent
    paths = [Path(a) for a in args] or sorted((root / "notebooks").glob("*.ipynb")) + sorted(
        (root / "notebooks" / "solutions").glob("*.ipynb")
    )
    dirty = []
    for path in paths:
        nb = nbformat.read(path, as_version=4)
        if strip(nb):
            dirty.append(path)
            if not check:
                nbformat.write(nb, path)
    for path in dirty:
        print(f"{'would strip' if check else 'stripped'}: {path}")
    return 1 if check and dirty else 0


if __name__ == "__main__":
    raise SystemExit(main())
