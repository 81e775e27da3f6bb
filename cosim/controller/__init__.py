"""The Host's drivers: A1-A8, the DeepDriving baseline and the ground-truth autopilot."""
