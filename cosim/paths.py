"""Where the repository's shipped files live (cosim runs from a checkout of the project), the
checkout's version, and the input files a sweep shipped to this process.

A Ray worker of a sweep may not see the driver's files: the sweep ships each file a point
reads (its network, a CNN's checkpoint) and the worker names the local copies here, by the
name the point's configuration gives (`staged_inputs`); `resolve_network` and
`resolve_checkpoint` read a staged copy before anything else, so the configuration, and with
it config.yaml and metrics.json, keeps the sweep's own names.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator, Mapping
from pathlib import Path

VERSION = "0.1.0"  # cosim.__version__; pyproject.toml's version (a test checks they agree)
REPO_ROOT = Path(__file__).resolve().parent.parent  # the checkout: cosim/ lies in it
NETS_DIR = REPO_ROOT / "sumo_nets"  # shipped networks: a name `test` is NETS_DIR/test.net.xml
DOCS_DIR = REPO_ROOT / "docs"

_STAGED: dict[tuple[str, str], Path] = {}  # (kind, name as configured) -> local copy


@contextlib.contextmanager
def staged_inputs(files: Mapping[tuple[str, str], Path]) -> Iterator[None]:
    """Within the block, the input of `kind` ("network", "checkpoint") a configuration names
    `name` is read from files[(kind, name)]."""
    before = dict(_STAGED)
    _STAGED.update(files)
    try:
        yield
    finally:
        _STAGED.clear()
        _STAGED.update(before)


def staged(kind: str, name: str) -> Path | None:
    """The staged copy of an input (staged_inputs), or None."""
    return _STAGED.get((kind, name))
