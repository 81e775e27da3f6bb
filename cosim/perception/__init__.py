"""Camera perception: a frame to the paper's five indicators (or DeepDriving's fourteen).

- seam       Perceived, the Estimator protocol, RateLimited (the loop's perception rate)
- oracle     ground truth, optionally noisy
- cnn        CnnEstimator: render the camera, run a checkpoint; check_compatible
- predictor  a checkpoint made fast at batch 1 (BN and input folding, TorchScript)
- inputs     frame -> model input (resize, normalise); targets: outputs <-> indicators
- checkpoint save_checkpoint / load_checkpoint; models: the architectures (build_model)
- training   datasets, the training loop, sMAE evaluation (offline)

The package itself imports nothing, so the oracle path never loads torch.
"""
