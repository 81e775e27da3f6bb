"""Where the repository's shipped files live: cosim runs from a checkout of the project."""

from __future__ import annotations

from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent  # the checkout: cosim/ lies in it
NETS_DIR = REPO_ROOT / "sumo_nets"  # shipped networks: a name `test` is NETS_DIR/test.net.xml
DOCS_DIR = REPO_ROOT / "docs"
