"""AlexNet+ (DeepDriving, Chen et al. 2015): AlexNet with pooling before LRN and four FC layers.

Architecture as DeepDriving's network definition gives it (docs/indicators.md has its outputs):
conv1 96@11×11 stride 4 → max-pool → LRN → conv2 256@5×5 groups 2 → max-pool → LRN → conv3
384@3×3 → conv4 384@3×3 groups 2 → conv5 256@3×3 groups 2 → max-pool, then FC 4096 → 4096 →
256 → 14 with dropout 0.5 on the first three and sigmoid outputs. Hyper-parameters it leaves
to Caffe (paddings, LRN constants, pooling 3×3 stride 2 rounded up) are Caffe's AlexNet ones,
which DeepDriving's prototxt inherits. Default input 210×280 (H×W, the TORCS 640×480 screen
resized).
"""

from __future__ import annotations

import torch
from torch import nn

ALEXNET_INPUT_SIZE = (210, 280)


def _lrn() -> nn.LocalResponseNorm:
    # Caffe's AlexNet LRN: local_size 5, alpha 1e-4, beta 0.75, k 1.
    return nn.LocalResponseNorm(5, alpha=1e-4, beta=0.75, k=1.0)


def _pool() -> nn.MaxPool2d:
    # Caffe rounds pooled sizes up.
    return nn.MaxPool2d(kernel_size=3, stride=2, ceil_mode=True)


class AlexNetPlus(nn.Module):
    """conv1 96@11×11/4 → pool → LRN → conv2 256@5×5 g2 → pool → LRN → conv3 384 → conv4 384 g2
    → conv5 256 g2 → pool → FC 4096 → 4096 → 256 → num_outputs, dropout after the first three FC,
    sigmoid outputs.

    The first FC layer's input size is computed by a dummy forward at build time for
    `input_size`, so the network is exactly DeepDriving's for 210×280 (256×6×8 features) and
    still builds for other sizes (the FC layer then changes size; no adaptive pooling).
    """

    def __init__(
        self,
        *,
        num_outputs: int = 14,
        dropout: float = 0.5,
        input_size: tuple[int, int] = ALEXNET_INPUT_SIZE,
    ) -> None:
        super().__init__()
        self.features = nn.Sequential(
            nn.Conv2d(3, 96, kernel_size=11, stride=4),
            nn.ReLU(inplace=True),
            _pool(),
            _lrn(),
            nn.Conv2d(96, 256, kernel_size=5, padding=2, groups=2),
            nn.ReLU(inplace=True),
            _pool(),
            _lrn(),
            nn.Conv2d(256, 384, kernel_size=3, padding=1),
            nn.ReLU(inplace=True),
            nn.Conv2d(384, 384, kernel_size=3, padding=1, groups=2),
            nn.ReLU(inplace=True),
            nn.Conv2d(384, 256, kernel_size=3, padding=1, groups=2),
            nn.ReLU(inplace=True),
            _pool(),
        )
        with torch.no_grad():
            flat = self.features(torch.zeros(1, 3, *input_size)).numel()
        self.classifier = nn.Sequential(
            nn.Flatten(),
            nn.Linear(flat, 4096),
            nn.ReLU(inplace=True),
            nn.Dropout(dropout),
            nn.Linear(4096, 4096),
            nn.ReLU(inplace=True),
            nn.Dropout(dropout),
            nn.Linear(4096, 256),
            nn.ReLU(inplace=True),
            nn.Dropout(dropout),
        )
        self.fc = nn.Linear(256, num_outputs)
        self._init_weights()

    def _init_weights(self) -> None:
        for m in self.modules():
            if isinstance(m, nn.Conv2d | nn.Linear):
                nn.init.kaiming_normal_(m.weight, nonlinearity="relu")
                nn.init.zeros_(m.bias)
        # The output layer feeds a sigmoid, not a ReLU.
        nn.init.xavier_normal_(self.fc.weight)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.sigmoid(self.fc(self.classifier(self.features(x))))

    def last_fc_layers(self) -> list[nn.Module]:
        """The layer re-initialised to zero and fine-tuned in the paper's second training step."""
        return [self.fc]


def alexnet_plus(
    *,
    num_outputs: int = 14,
    dropout: float = 0.5,
    input_size: tuple[int, int] = ALEXNET_INPUT_SIZE,
) -> AlexNetPlus:
    """DeepDriving's AlexNet+ (≈ 72 M parameters at 210×280). Default input 210×280 (H×W)."""
    return AlexNetPlus(num_outputs=num_outputs, dropout=dropout, input_size=tuple(input_size))
