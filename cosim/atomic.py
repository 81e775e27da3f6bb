"""Writing files and folders so that a reader never sees half of one (crash- and kill-safe).

A file is written to a temporary sibling, flushed to disk and renamed over the target; a folder
is filled as a hidden sibling and renamed into place when complete.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import shutil
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any


def atomic_write(
    path: str | os.PathLike[str],
    write: Callable[[IO], Any],
    mode: str = "w",
    *,
    uncache: bool = False,
) -> None:
    """Call write(f) on a temporary file beside `path`, then rename it to `path`.

    uncache: once the file is on disk, drop its pages from the OS page cache (for large files
    written once and read much later, like dataset shards: the next shard's writes then reuse
    those pages; on this project's VM, writing 44 MB into fresh pages took 0.17-0.32 s, into
    reused ones 0.04-0.06 s)."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, mode, **({} if "b" in mode else {"newline": ""})) as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
            if uncache and hasattr(os, "posix_fadvise"):  # (not on macOS or Windows)
                os.posix_fadvise(f.fileno(), 0, 0, os.POSIX_FADV_DONTNEED)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_text(path: str | os.PathLike[str], text: str) -> None:
    atomic_write(path, lambda f: f.write(text))


def write_json(path: str | os.PathLike[str], data: Any) -> None:
    """Strict JSON (RFC 8259): a NaN or an infinity, which JSON has no token for, is null."""
    write_text(path, json.dumps(finite_or_none(data), indent=2, allow_nan=False) + "\n")


def finite_or_none(data: Any) -> Any:
    """A copy of plain data with every non-finite float replaced by None."""
    if isinstance(data, float):
        return data if math.isfinite(data) else None
    if isinstance(data, dict):
        return {k: finite_or_none(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [finite_or_none(v) for v in data]
    return data


@contextlib.contextmanager
def atomic_output(out_dir: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary folder that replaces out_dir when the block completes."""
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    tmp = out_dir.parent / f".{out_dir.name}.partial-{os.getpid()}"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir()
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if out_dir.exists():
        old = out_dir.parent / f".{out_dir.name}.old-{os.getpid()}"
        out_dir.rename(old)
        tmp.rename(out_dir)
        shutil.rmtree(old, ignore_errors=True)
    else:
        tmp.rename(out_dir)
