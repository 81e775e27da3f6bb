"""Benchmarks of cosim (python -m benchmarks): see __main__.py."""

import cosim  # noqa: F401  (first: it sets OPENBLAS_NUM_THREADS before NumPy is imported)
