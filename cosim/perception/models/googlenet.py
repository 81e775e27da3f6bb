"""GoogLeNet (Inception v1, Szegedy et al. 2015) and the paper's GoogLeNet+, as regressors.

The original BVLC network (no batch norm; LRN after the stem's first pooling and after conv2;
pooling 3×3 stride 2 rounded up, as Caffe does), with 14 sigmoid outputs on the main head and on
the two auxiliary heads after inception 4a and 4d. Size-agnostic: the main head averages the
whole final map and the auxiliary heads pool adaptively to 4×4 (torchvision's choice; Caffe's
5×5/3 average pool gives 4×4 at 224×224 and 4×5 at 210×280). Default input 210×280 (H×W).

GoogLeNet+ (paper, III-B) adds "one FC layer (having 128 units) in between the sigmoid and FC
layers". Read literally the last layer would then have 128 outputs, so we put the 128-unit layer
(with a ReLU) *before* the 14-unit output layer: FC → ReLU → FC 128 → ReLU → FC 14 → sigmoid on
the auxiliary heads and dropout → FC 128 → ReLU → FC 14 → sigmoid on the main head. We apply it
to all three heads, because the paper's sentence is about the three sigmoid layers that lead to
the three loss layers.
"""

from __future__ import annotations

import torch
from torch import nn

GOOGLENET_INPUT_SIZE = (210, 280)


def _conv(cin: int, cout: int, kernel: int, stride: int = 1, padding: int = 0) -> nn.Sequential:
    return nn.Sequential(nn.Conv2d(cin, cout, kernel, stride, padding), nn.ReLU(inplace=True))


def _pool() -> nn.MaxPool2d:
    return nn.MaxPool2d(3, stride=2, ceil_mode=True)


def _lrn() -> nn.LocalResponseNorm:
    return nn.LocalResponseNorm(5, alpha=1e-4, beta=0.75, k=1.0)


class Inception(nn.Module):
    """Four parallel branches concatenated on channels: 1×1; 1×1→3×3; 1×1→5×5; pool→1×1."""

    def __init__(self, cin: int, c1: int, c3r: int, c3: int, c5r: int, c5: int, cp: int) -> None:
        super().__init__()
        self.b1 = _conv(cin, c1, 1)
        self.b3 = nn.Sequential(_conv(cin, c3r, 1), _conv(c3r, c3, 3, padding=1))
        self.b5 = nn.Sequential(_conv(cin, c5r, 1), _conv(c5r, c5, 5, padding=2))
        self.bp = nn.Sequential(nn.MaxPool2d(3, stride=1, padding=1), _conv(cin, cp, 1))
        self.out_channels = c1 + c3 + c5 + cp

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.cat([self.b1(x), self.b3(x), self.b5(x), self.bp(x)], dim=1)


def _output_layers(cin: int, num_outputs: int, hidden: int | None) -> tuple[nn.Module, nn.Linear]:
    """(layers before the output FC, the output FC): GoogLeNet+ puts a 128-unit FC in between."""
    if hidden is None:
        return nn.Identity(), nn.Linear(cin, num_outputs)
    return nn.Sequential(nn.Linear(cin, hidden), nn.ReLU(inplace=True)), nn.Linear(
        hidden, num_outputs
    )


class AuxHead(nn.Module):
    """Auxiliary regressor: avg-pool to 4×4 → 1×1 conv 128 → FC 1024 → dropout 0.7 → FC."""

    def __init__(self, cin: int, num_outputs: int, hidden: int | None) -> None:
        super().__init__()
        self.pool = nn.AdaptiveAvgPool2d((4, 4))
        self.conv = _conv(cin, 128, 1)
        self.fc1 = nn.Sequential(nn.Flatten(), nn.Linear(128 * 16, 1024), nn.ReLU(inplace=True))
        self.dropout = nn.Dropout(0.7)
        self.hidden, self.fc = _output_layers(1024, num_outputs, hidden)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = self.dropout(self.fc1(self.conv(self.pool(x))))
        return torch.sigmoid(self.fc(self.hidden(x)))


class GoogLeNet(nn.Module):
    """Inception v1 with sigmoid regression heads; `hidden=128` makes it GoogLeNet+.

    forward returns (main, aux1, aux2) in training mode when aux_logits, else main only.
    """

    def __init__(
        self,
        *,
        num_outputs: int = 14,
        aux_logits: bool = True,
        dropout: float = 0.4,
        hidden: int | None = None,
    ) -> None:
        super().__init__()
        self.aux_logits = aux_logits
        self.stem = nn.Sequential(
            _conv(3, 64, 7, stride=2, padding=3),
            _pool(),
            _lrn(),
            _conv(64, 64, 1),
            _conv(64, 192, 3, padding=1),
            _lrn(),
            _pool(),
        )
        self.inception3a = Inception(192, 64, 96, 128, 16, 32, 32)
        self.inception3b = Inception(256, 128, 128, 192, 32, 96, 64)
        self.pool3 = _pool()
        self.inception4a = Inception(480, 192, 96, 208, 16, 48, 64)
        self.inception4b = Inception(512, 160, 112, 224, 24, 64, 64)
        self.inception4c = Inception(512, 128, 128, 256, 24, 64, 64)
        self.inception4d = Inception(512, 112, 144, 288, 32, 64, 64)
        self.inception4e = Inception(528, 256, 160, 320, 32, 128, 128)
        self.pool4 = _pool()
        self.inception5a = Inception(832, 256, 160, 320, 32, 128, 128)
        self.inception5b = Inception(832, 384, 192, 384, 48, 128, 128)
        self.aux1 = AuxHead(512, num_outputs, hidden) if aux_logits else None
        self.aux2 = AuxHead(528, num_outputs, hidden) if aux_logits else None
        self.avgpool = nn.AdaptiveAvgPool2d(1)
        self.dropout = nn.Dropout(dropout)
        self.hidden, self.fc = _output_layers(1024, num_outputs, hidden)
        self._init_weights()

    def _init_weights(self) -> None:
        for m in self.modules():
            if isinstance(m, nn.Conv2d | nn.Linear):
                nn.init.kaiming_normal_(m.weight, nonlinearity="relu")
                nn.init.zeros_(m.bias)
        for fc in self.last_fc_layers():
            nn.init.xavier_normal_(fc.weight)

    def forward(self, x: torch.Tensor) -> torch.Tensor | tuple[torch.Tensor, ...]:
        x = self.inception3b(self.inception3a(self.stem(x)))
        x = self.inception4a(self.pool3(x))
        aux1 = self.aux1(x) if self.aux1 is not None and self.training else None
        x = self.inception4d(self.inception4c(self.inception4b(x)))
        aux2 = self.aux2(x) if self.aux2 is not None and self.training else None
        x = self.pool4(self.inception4e(x))
        x = self.inception5b(self.inception5a(x))
        x = self.dropout(torch.flatten(self.avgpool(x), 1))
        main = torch.sigmoid(self.fc(self.hidden(x)))
        if aux1 is not None and aux2 is not None:
            return main, aux1, aux2
        return main

    def last_fc_layers(self) -> list[nn.Module]:
        """Each head's output FC: zeroed and fine-tuned in the paper's second training step.

        Only the final layer of each head, never the 128-unit layer as well: with two stacked
        zero layers every weight gradient is zero and only the output bias would learn.
        """
        layers: list[nn.Module] = [self.fc]
        layers += [h.fc for h in (self.aux1, self.aux2) if h is not None]
        return layers


def googlenet(*, num_outputs: int = 14, aux_logits: bool = True, dropout: float = 0.4) -> GoogLeNet:
    """Inception v1 regressor (≈ 6–10 M parameters). Default input 210×280 (H×W); any size ≥ 32."""
    return GoogLeNet(num_outputs=num_outputs, aux_logits=aux_logits, dropout=dropout)


def googlenet_plus(
    *, num_outputs: int = 14, aux_logits: bool = True, dropout: float = 0.4, hidden: int = 128
) -> GoogLeNet:
    """The paper's GoogLeNet+: a 128-unit FC before each head's output FC. Default input 210×280."""
    return GoogLeNet(num_outputs=num_outputs, aux_logits=aux_logits, dropout=dropout, hidden=hidden)
