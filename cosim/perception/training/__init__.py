"""Offline perception: dataset files, training, static evaluation (sMAE)."""
