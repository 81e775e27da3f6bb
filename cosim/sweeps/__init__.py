"""Grids of runs: the sweep file, the runner and its local and Ray backends."""
