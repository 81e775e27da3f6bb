"""CompactNet: our CPU default, a small strided-conv regressor for the closed loop.

Budget: the closed loop allows about 1 ms per frame for the CNN on one core, so the network is
five stride-2 conv + BN + ReLU stages (24, 32, 64, 96, 96 channels; no pooling layers; a 5×5
stem, then 3×3) on a 105×140 input (H×W: the 210×280 camera image halved with INTER_AREA, which
keeps the 4:3 view, a 0.15 m lane marking about 1 px wide at 20 m and a 1.8 m car 3 px wide at
75 m), then flatten → FC 256 → FC 14 → sigmoid. The last conv map (96×4×5) keeps a coarse layout
of the view — which lane a car is in and how far up the image it sits — so the FC layers can read
distances from it; a global average pool would throw exactly that away.

Measured on this 2-core Xeon (AVX-512), batch 1, torch.set_num_threads(1), inference_mode:
0.73 ms fused + channels_last (1.09 ms as built); 661 k parameters, 2.65 MB of float32. The
full-resolution alternative (stem="patch4": a 4×4/4 conv on 210×280, same cost) trained worse
on our rendered scenes (D2 5.46 m against 4.76 m after 7k iterations), so it is not the default.

At inference, `fuse_for_inference` folds every BatchNorm into its convolution (fewer kernels
per frame) and returns a copy in eval mode.
"""

from __future__ import annotations

import copy

import torch
from torch import nn
from torch.nn.utils.fusion import fuse_conv_bn_eval

COMPACT_INPUT_SIZE = (105, 140)
COMPACT_WIDTHS = (24, 32, 64, 96, 96)
COMPACT_STEM = "conv5"


def _stage(cin: int, cout: int, kernel: int, stride: int, padding: int) -> list[nn.Module]:
    return [
        nn.Conv2d(cin, cout, kernel, stride=stride, padding=padding, bias=False),
        nn.BatchNorm2d(cout),
        nn.ReLU(inplace=True),
    ]


# Stems: "patch4" = 4×4 stride-4 conv (non-overlapping patches: sees every full-resolution pixel
# at the cost of a 5×5/2 conv on a quarter of them); "conv5" = 5×5 stride-2 conv.
STEMS = {"patch4": (4, 4, 0), "conv5": (5, 2, 2)}


class CompactNet(nn.Module):
    """Stride-2 conv stages (`widths` channels) → flatten → FC `hidden` → FC → sigmoid."""

    def __init__(
        self,
        *,
        num_outputs: int = 14,
        widths: tuple[int, ...] = COMPACT_WIDTHS,
        hidden: int = 256,
        dropout: float = 0.0,
        stem: str = COMPACT_STEM,
        input_size: tuple[int, int] = COMPACT_INPUT_SIZE,
    ) -> None:
        super().__init__()
        if stem not in STEMS:
            raise ValueError(f"unknown stem {stem!r} (known: {', '.join(STEMS)})")
        layers = _stage(3, widths[0], *STEMS[stem])
        for cin, cout in zip(widths[:-1], widths[1:], strict=True):
            layers += _stage(cin, cout, 3, 2, 1)
        self.features = nn.Sequential(*layers)
        with torch.no_grad():
            flat = self.features(torch.zeros(1, 3, *input_size)).numel()
        self.head = nn.Sequential(
            nn.Flatten(), nn.Linear(flat, hidden), nn.ReLU(inplace=True), nn.Dropout(dropout)
        )
        self.fc = nn.Linear(hidden, num_outputs)
        self._init_weights()

    def _init_weights(self) -> None:
        for m in self.modules():
            if isinstance(m, nn.Conv2d | nn.Linear):
                nn.init.kaiming_normal_(m.weight, nonlinearity="relu")
                if m.bias is not None:
                    nn.init.zeros_(m.bias)
        nn.init.xavier_normal_(self.fc.weight)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.sigmoid(self.fc(self.head(self.features(x))))

    def last_fc_layers(self) -> list[nn.Module]:
        """The layer re-initialised to zero and fine-tuned in the paper's second training step."""
        return [self.fc]


def fuse_for_inference(model: nn.Module) -> nn.Module:
    """An eval-mode copy with each Conv2d → BatchNorm2d pair in a Sequential folded into one conv.

    Works for any model (pairs are found inside every nn.Sequential); models without such pairs
    come back as a plain eval-mode copy.
    """
    model = copy.deepcopy(model).eval()
    for seq in [m for m in model.modules() if isinstance(m, nn.Sequential)]:
        children = list(seq)
        fused: list[nn.Module] = []
        i = 0
        while i < len(children):
            a = children[i]
            b = children[i + 1] if i + 1 < len(children) else None
            if isinstance(a, nn.Conv2d) and isinstance(b, nn.BatchNorm2d):
                fused.append(fuse_conv_bn_eval(a, b))
                i += 2
            else:
                fused.append(a)
                i += 1
        if len(fused) != len(children):
            for name in list(seq._modules):
                del seq._modules[name]
            for j, m in enumerate(fused):
                seq.add_module(str(j), m)
    return model


def compact(
    *,
    num_outputs: int = 14,
    widths: tuple[int, ...] = COMPACT_WIDTHS,
    hidden: int = 256,
    dropout: float = 0.0,
    stem: str = COMPACT_STEM,
    input_size: tuple[int, int] = COMPACT_INPUT_SIZE,
) -> CompactNet:
    """Our CPU net (661 k parameters, 2.65 MB). Default input 105×140 (H×W)."""
    return CompactNet(
        num_outputs=num_outputs,
        widths=tuple(widths),
        hidden=hidden,
        dropout=dropout,
        stem=stem,
        input_size=tuple(input_size),
    )
