"""Camera datasets on disk: a writer for the collector and a memory-mapped torch Dataset.

A dataset folder holds
    frames_00000.npy, ...   uint8 shards (n, H, W, 3) in BGR order, memory-mappable
    labels.csv              one row per frame in shard order: shard, index, track, scenario, t_s
                            and every name in targets.LABEL_NAMES (metres / radians; NaN where
                            the collector could not compute a label)
    manifest.json           written LAST and atomically: its presence means "complete"
Shards are written atomically too and their label rows appended right after, so an interrupted
collection leaves whole shards that `DatasetWriter(root, ..., resume=True)` keeps.
"""

from __future__ import annotations

import csv
import json
import os
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import torch
from torch.utils.data import Dataset, Sampler

from cosim.atomic import atomic_write
from cosim.perception.targets import LABEL_NAMES, encode

DATASET_FORMAT = "cosim-frames"
DATASET_VERSION = 1
MANIFEST = "manifest.json"
LABELS = "labels.csv"
META_COLUMNS = ("shard", "index", "track", "scenario", "t_s")
COLUMNS = META_COLUMNS + LABEL_NAMES
_RESERVED = {
    "format",
    "version",
    "height",
    "width",
    "channels",
    "channel_order",
    "dtype",
    "count",
    "shard_size",
    "shards",
    "label_names",
    "columns",
    "tracks",
    "scenarios",
}


def shard_name(k: int) -> str:
    return f"frames_{k:05d}.npy"


def _read_rows(root: Path) -> list[list[str]]:
    path = root / LABELS
    if not path.is_file():
        return []
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or tuple(rows[0]) != COLUMNS:
        raise ValueError(f"{path}: header is not {','.join(COLUMNS)}")
    return rows[1:]


class DatasetWriter:
    """Append frames and labels; shards of `shard_size` frames; `close()` writes the manifest.

    camera and appearance (plain dicts, e.g. dataclasses.asdict of the render settings), seed and
    any other `settings` (plain JSON data) are copied into the manifest; tracks and scenarios are
    gathered from the rows. resume=True continues a folder without a manifest (an
    interrupted collection: whole shards are kept, later files dropped) or appends to a complete
    one (its manifest is removed until close). Use as a context manager: on an exception the
    buffered frames are flushed but no manifest is written, so the folder stays resumable.
    """

    def __init__(
        self,
        root: str | os.PathLike[str],
        *,
        height: int,
        width: int,
        shard_size: int = 1000,
        camera: Mapping[str, Any] | None = None,
        appearance: Mapping[str, Any] | None = None,
        seed: int | None = None,
        settings: Mapping[str, Any] | None = None,
        resume: bool = False,
    ) -> None:
        self.root = Path(root)
        self.height, self.width, self.shard_size = int(height), int(width), int(shard_size)
        self.settings = dict(settings or {})
        clash = (_RESERVED | {"camera", "appearance", "seed"}) & set(self.settings)
        if clash:
            raise ValueError(f"settings may not set manifest keys {sorted(clash)}")
        self.settings |= {"camera": dict(camera or {}), "appearance": dict(appearance or {}),
                          "seed": seed}
        json.dumps(self.settings)  # fail now, not at close(), on non-JSON settings
        self._frames: list[np.ndarray] = []
        self._rows: list[list[str]] = []
        self._shards: list[dict[str, Any]] = []
        self._tracks: set[str] = set()
        self._scenarios: set[str] = set()
        self.root.mkdir(parents=True, exist_ok=True)
        manifest = self.root / MANIFEST
        if not resume and (manifest.exists() or any(self.root.iterdir())):
            state = "a complete dataset" if manifest.exists() else "a partial dataset"
            raise ValueError(f"{self.root}: holds {state}; pass resume=True or use a new folder")
        if resume:
            self._recover()

    @property
    def count(self) -> int:
        """Frames stored so far, including those not yet flushed to a shard."""
        return sum(s["count"] for s in self._shards) + len(self._frames)

    def _recover(self) -> None:
        manifest = self.root / MANIFEST
        if manifest.exists():
            old = read_manifest(self.root)
            if (old["height"], old["width"]) != (self.height, self.width):
                raise ValueError(f"{self.root}: frames are {old['height']}x{old['width']}")
            manifest.unlink()  # appending: incomplete until close()
        rows = _read_rows(self.root)
        kept: list[list[str]] = []
        k = 0
        while (self.root / shard_name(k)).is_file():
            try:
                n = np.load(self.root / shard_name(k), mmap_mode="r").shape[0]
            except (ValueError, OSError):
                break
            shard_rows = [r for r in rows if r[0] == str(k)]
            if [r[1] for r in shard_rows] != [str(i) for i in range(n)]:
                break
            kept += shard_rows
            self._shards.append({"file": shard_name(k), "count": n})
            k += 1
        for stale in self.root.glob("frames_*.npy"):
            if stale.name not in {s["file"] for s in self._shards}:
                stale.unlink()
        for tmp in self.root.glob("*.tmp"):
            tmp.unlink()
        for r in kept:
            self._tracks.add(r[2])
            self._scenarios.add(r[3])
        atomic_write(self.root / LABELS, lambda f: csv.writer(f).writerows([COLUMNS, *kept]))

    def append(
        self,
        image_bgr: np.ndarray,
        labels: Mapping[str, float],
        *,
        track: str,
        scenario: str,
        t_s: float,
    ) -> None:
        """Buffer one frame (uint8 H×W×3 BGR) and its physical labels (all of LABEL_NAMES)."""
        if image_bgr.dtype != np.uint8 or image_bgr.shape != (self.height, self.width, 3):
            raise ValueError(
                f"frame must be uint8 {self.height}x{self.width}x3, "
                f"got {image_bgr.dtype} {image_bgr.shape}"
            )
        missing = [n for n in LABEL_NAMES if n not in labels]
        if missing:
            raise ValueError(f"labels lack {', '.join(missing)}")
        k, i = len(self._shards), len(self._frames)
        values = [repr(float(labels[n])) for n in LABEL_NAMES]
        self._rows.append([str(k), str(i), str(track), str(scenario), repr(float(t_s)), *values])
        self._frames.append(np.array(image_bgr, copy=True))
        self._tracks.add(str(track))
        self._scenarios.add(str(scenario))
        if len(self._frames) >= self.shard_size:
            self.flush()

    def flush(self) -> None:
        """Write the buffered frames as the next shard (atomically), then append their rows."""
        if not self._frames:
            return
        name = shard_name(len(self._shards))
        frames = np.stack(self._frames)
        atomic_write(self.root / name, lambda f: np.save(f, frames), mode="wb")
        labels = self.root / LABELS
        with open(labels, "a", newline="") as f:
            writer = csv.writer(f)
            if labels.stat().st_size == 0:
                writer.writerow(COLUMNS)
            writer.writerows(self._rows)
            f.flush()
            os.fsync(f.fileno())
        self._shards.append({"file": name, "count": len(self._frames)})
        self._frames, self._rows = [], []

    def close(self) -> Path:
        """Flush and write manifest.json (atomically, last). Returns the dataset folder."""
        self.flush()
        manifest = {
            "format": DATASET_FORMAT,
            "version": DATASET_VERSION,
            "height": self.height,
            "width": self.width,
            "channels": 3,
            "channel_order": "BGR",
            "dtype": "uint8",
            "count": self.count,
            "shard_size": self.shard_size,
            "shards": self._shards,
            "label_names": list(LABEL_NAMES),
            "columns": list(COLUMNS),
            "tracks": sorted(self._tracks),
            "scenarios": sorted(self._scenarios),
            **self.settings,
        }
        text = json.dumps(manifest, indent=2, sort_keys=False)
        atomic_write(self.root / MANIFEST, lambda f: f.write(text + "\n"))
        return self.root

    def __enter__(self) -> DatasetWriter:
        return self

    def __exit__(self, exc_type: object, exc: object, tb: object) -> None:
        if exc_type is None:
            self.close()
        else:
            self.flush()


def read_manifest(root: str | os.PathLike[str]) -> dict[str, Any]:
    """The manifest of a complete dataset; a one-line ValueError if missing or inconsistent."""
    path = Path(root) / MANIFEST
    if not path.is_file():
        raise ValueError(f"{path}: no manifest (not a dataset, or its collection did not finish)")
    try:
        manifest = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ValueError(f"{path}: unreadable manifest ({type(e).__name__}: {e})") from None
    need = ("format", "version", "height", "width", "channel_order", "count", "shards")
    if not isinstance(manifest, dict) or any(k not in manifest for k in need):
        raise ValueError(f"{path}: manifest lacks one of {', '.join(need)}")
    if manifest["format"] != DATASET_FORMAT or manifest["version"] != DATASET_VERSION:
        raise ValueError(
            f"{path}: format {manifest['format']!r} v{manifest['version']}, "
            f"expected {DATASET_FORMAT!r} v{DATASET_VERSION}"
        )
    try:
        total = sum(int(s["count"]) for s in manifest["shards"] if str(s["file"]))
    except (KeyError, TypeError, ValueError):
        raise ValueError(f"{path}: shards must be a list of {{file, count}}") from None
    if total != manifest["count"]:
        raise ValueError(f"{path}: shard counts do not add up to count {manifest['count']}")
    return manifest


def read_labels(root: str | os.PathLike[str]) -> dict[str, np.ndarray]:
    """labels.csv as columns: shard/index int64, track/scenario str, t_s and labels float64."""
    root = Path(root)
    count = read_manifest(root)["count"]
    rows = _read_rows(root)
    if len(rows) != count:
        raise ValueError(f"{root / LABELS}: {len(rows)} rows, manifest count is {count}")
    out: dict[str, np.ndarray] = {}
    try:
        cols = list(zip(*rows, strict=True)) if rows else [()] * len(COLUMNS)
        for name, col in zip(COLUMNS, cols, strict=True):
            kind = {"shard": np.int64, "index": np.int64, "track": str, "scenario": str}
            out[name] = np.array(col, dtype=kind.get(name, np.float64))
    except ValueError as e:  # a short row or a non-number
        raise ValueError(f"{root / LABELS}: malformed table ({e})") from None
    return out


class Normaliser:
    """uint8 H×W×3 image → float32 (x/255 − mean) / std at the model's input size (h, w).

    Channel order is kept as stored (BGR); mean and std are per channel on the 0..1 scale.
    Resizing uses INTER_AREA to shrink and INTER_LINEAR to enlarge.
    """

    def __init__(
        self, input_size: Sequence[int], mean: Sequence[float], std: Sequence[float]
    ) -> None:
        self.height, self.width = (int(v) for v in input_size)
        std_arr = np.asarray(std, dtype=np.float32)
        self.scale = (1.0 / (255.0 * std_arr)).astype(np.float32)
        self.shift = (-np.asarray(mean, dtype=np.float32) / std_arr).astype(np.float32)
        self._scale_chw, self._shift_chw = self.scale[:, None, None], self.shift[:, None, None]

    def resize(self, image: np.ndarray) -> np.ndarray:
        image = np.asarray(image)  # a plain view: cv2 copies np.memmap inputs first (5× slower)
        if image.shape[:2] == (self.height, self.width):
            return image
        shrink = image.shape[0] > self.height
        interp = cv2.INTER_AREA if shrink else cv2.INTER_LINEAR
        return cv2.resize(image, (self.width, self.height), interpolation=interp)

    def __call__(self, image: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """(h, w, 3) float32, written into `out` when given."""
        out = np.multiply(self.resize(image), self.scale, out=out, dtype=np.float32)
        out += self.shift
        return out

    def chw(self, image: np.ndarray) -> np.ndarray:
        """(3, h, w) float32, contiguous: numpy only, no torch op per sample (torch's
        multi-threaded copies cost milliseconds each on a busy 2-core machine)."""
        x = self.resize(image).transpose(2, 0, 1).astype(np.float32)
        x *= self._scale_chw
        x += self._shift_chw
        return x


def channel_stats(
    root: str | os.PathLike[str], max_frames: int = 2000, seed: int = 0
) -> tuple[list[float], list[float]]:
    """Per-channel (mean, std) of the pixels on the 0..1 scale over up to max_frames frames."""
    manifest = read_manifest(root)
    rng = np.random.default_rng(seed)
    total = np.zeros(3)
    total_sq = np.zeros(3)
    n = 0
    for s in manifest["shards"]:
        frames = np.load(Path(root) / s["file"], mmap_mode="r")
        take = max(1, round(max_frames * s["count"] / max(1, manifest["count"])))
        idx = np.sort(rng.choice(s["count"], size=min(take, s["count"]), replace=False))
        for chunk in np.array_split(idx, max(1, len(idx) // 64)):  # bounded memory
            x = np.asarray(frames[chunk], dtype=np.float32) / 255.0
            total += x.sum(axis=(0, 1, 2), dtype=np.float64)
            total_sq += (x * x).sum(axis=(0, 1, 2), dtype=np.float64)
            n += x.shape[0] * x.shape[1] * x.shape[2]
    mean = total / n
    std = np.sqrt(np.maximum(total_sq / n - mean * mean, 1e-12))
    return mean.tolist(), std.tolist()


def split_indices(
    n: int, val_fraction: float, seed: int = 0, block: int = 256
) -> tuple[np.ndarray, np.ndarray]:
    """(train, val) frame indices; whole blocks of consecutive frames go to validation, since
    neighbouring frames are near-duplicates and a per-frame split would leak."""
    if val_fraction <= 0.0:
        return np.arange(n), np.arange(0)
    block = max(1, min(block, n // 10))  # small datasets still get several blocks
    blocks = np.arange(0, n, block)
    rng = np.random.default_rng(seed)
    n_val = max(1, round(len(blocks) * val_fraction))
    val_blocks = set(rng.choice(len(blocks), size=min(n_val, len(blocks) - 1), replace=False))
    is_val = np.zeros(n, dtype=bool)
    for b in val_blocks:
        is_val[blocks[b] : blocks[b] + block] = True
    return np.flatnonzero(~is_val), np.flatnonzero(is_val)


class IterationBatches(Sampler[list[int]]):
    """Batches for iterations start..stop-1; epoch e is randperm(seed + e), so the batch of an
    iteration does not depend on where a run was interrupted."""

    def __init__(self, n: int, batch_size: int, seed: int, start: int, stop: int) -> None:
        self.n, self.batch_size, self.seed, self.start, self.stop = n, batch_size, seed, start, stop

    def __len__(self) -> int:
        return max(0, self.stop - self.start)

    def __iter__(self) -> Iterator[list[int]]:
        epoch, perm = -1, None
        for it in range(self.start, self.stop):
            batch = []
            for pos in range(it * self.batch_size, (it + 1) * self.batch_size):
                e, j = divmod(pos, self.n)
                if e != epoch:
                    g = torch.Generator().manual_seed(self.seed + e)
                    epoch, perm = e, torch.randperm(self.n, generator=g).tolist()
                batch.append(perm[j])
            yield batch


class FrameDataset(Dataset):
    """(image 3×h×w float32 normalised, target (14,) float32) pairs from a dataset folder.

    Shards are memory-mapped lazily in each process (DataLoader workers included). `indices`
    selects a subset; `labels` holds the physical labels of that subset.
    """

    def __init__(
        self,
        root: str | os.PathLike[str],
        indicator_set: str,
        *,
        input_size: Sequence[int] | None = None,
        mean: Sequence[float] = (0.0, 0.0, 0.0),
        std: Sequence[float] = (1.0, 1.0, 1.0),
        indices: Sequence[int] | np.ndarray | None = None,
    ) -> None:
        self.root = Path(root)
        self.manifest = read_manifest(self.root)
        want = (self.manifest["height"], self.manifest["width"], 3)
        for s in self.manifest["shards"]:
            path = self.root / s["file"]
            try:
                shard = np.load(path, mmap_mode="r")
            except (OSError, ValueError) as e:
                raise ValueError(f"{path}: shard unreadable ({type(e).__name__}: {e})") from None
            if shard.dtype != np.uint8 or shard.shape != (s["count"], *want):
                raise ValueError(f"{path}: {shard.dtype} {shard.shape}, manifest says "
                                 f"uint8 {(s['count'], *want)}")
        table = read_labels(self.root)
        self.indices = np.arange(self.manifest["count"]) if indices is None else np.asarray(indices)
        self.shard = table["shard"][self.indices]
        self.index = table["index"][self.indices]
        self.labels = {k: v[self.indices] for k, v in table.items()}
        self.targets = encode(self.labels, indicator_set)
        self.input_size = tuple(input_size or (self.manifest["height"], self.manifest["width"]))
        self.normaliser = Normaliser(self.input_size, mean, std)
        self._shards: list[np.ndarray] | None = None

    def __len__(self) -> int:
        return len(self.indices)

    def frame(self, i: int) -> np.ndarray:
        """The stored uint8 H×W×3 BGR frame of item i (a read-only memory-mapped view)."""
        if self._shards is None:
            self._shards = [
                np.load(self.root / s["file"], mmap_mode="r") for s in self.manifest["shards"]
            ]
        return self._shards[self.shard[i]][self.index[i]]

    def __getitem__(self, i: int) -> tuple[torch.Tensor, torch.Tensor]:
        image = self.normaliser.chw(self.frame(i))
        return torch.from_numpy(image), torch.from_numpy(self.targets[i])

    def __getstate__(self) -> dict[str, Any]:
        # Memory maps are reopened in the worker instead of being pickled (copied) into it.
        return {**self.__dict__, "_shards": None}
