"""cosim: direct-perception driving on SUMO (README.md; the layout: docs/architecture.md)."""

from __future__ import annotations

import os

# NumPy's OpenBLAS starts a worker thread per core, and after each BLAS call (the renderer's
# small matmuls) the worker spins on the other core waiting for more. On this 2-core machine
# that slowed the CNN closed loop by 5-9 % (interleaved A/B, 11 of 14 pairs faster without
# it). cosim runs one process per core (sweeps run several), so one BLAS thread is right. It
# must be set before NumPy's first import, hence here; a value the user set is kept.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
