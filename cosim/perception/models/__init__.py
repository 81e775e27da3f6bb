"""Model registry: architecture only (no training or data code), torchvision style.

Every model maps N×3×H×W float images (normalised as the checkpoint says) to N×14 sigmoid
outputs; GoogLeNets in training mode return (main, aux1, aux2).
"""

from __future__ import annotations

import inspect
from collections.abc import Callable

from torch import nn

from cosim.perception.models.alexnet import ALEXNET_INPUT_SIZE, AlexNetPlus, alexnet_plus
from cosim.perception.models.compact import (
    COMPACT_INPUT_SIZE,
    CompactNet,
    compact,
)
from cosim.perception.models.googlenet import (
    GOOGLENET_INPUT_SIZE,
    GoogLeNet,
    googlenet,
    googlenet_plus,
)

MODELS: dict[str, Callable[..., nn.Module]] = {
    "alexnet_plus": alexnet_plus,
    "googlenet": googlenet,
    "googlenet_plus": googlenet_plus,
    "compact": compact,
}
# Default input size (H, W) of each model: what it is trained and run at unless told otherwise.
INPUT_SIZES: dict[str, tuple[int, int]] = {
    "alexnet_plus": ALEXNET_INPUT_SIZE,
    "googlenet": GOOGLENET_INPUT_SIZE,
    "googlenet_plus": GOOGLENET_INPUT_SIZE,
    "compact": COMPACT_INPUT_SIZE,
}


def _builder(name: str) -> Callable[..., nn.Module]:
    try:
        return MODELS[name]
    except KeyError:
        raise ValueError(f"unknown model {name!r} (known: {', '.join(sorted(MODELS))})") from None


def takes_input_size(name: str) -> bool:
    """Whether the builder sizes layers from `input_size` (AlexNet+ and compact do)."""
    return "input_size" in inspect.signature(_builder(name)).parameters


def builder_kwargs(name: str, **kwargs: object) -> dict[str, object]:
    """Every keyword of the model's builder: its defaults updated with `kwargs`. Checkpoints
    store this, so a later change of a default cannot change a saved model's architecture."""
    params = inspect.signature(_builder(name)).parameters
    full = {k: p.default for k, p in params.items() if p.default is not inspect.Parameter.empty}
    full.update(kwargs)
    return {k: list(v) if isinstance(v, tuple) else v for k, v in full.items()}


def build_model(name: str, **kwargs: object) -> nn.Module:
    """Build a registered model. `input_size` is dropped for size-agnostic models (GoogLeNets)."""
    builder = _builder(name)
    if "input_size" in kwargs and not takes_input_size(name):
        kwargs = {k: v for k, v in kwargs.items() if k != "input_size"}
    return builder(**kwargs)


def last_fc_layers(model: nn.Module) -> list[nn.Module]:
    """The "last fully connected layers" the paper's second training step zeroes and fine-tunes."""
    method = getattr(model, "last_fc_layers", None)
    if method is None:
        raise ValueError(f"{type(model).__name__} does not name its last FC layers")
    return list(method())


__all__ = [
    "INPUT_SIZES",
    "MODELS",
    "AlexNetPlus",
    "CompactNet",
    "GoogLeNet",
    "alexnet_plus",
    "build_model",
    "builder_kwargs",
    "compact",
    "googlenet",
    "googlenet_plus",
    "last_fc_layers",
    "takes_input_size",
]
