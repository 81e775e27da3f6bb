from __future__ import annotations

from pathlib import Path

import pytest
import torch

from cosim.perception.checkpoint import load_checkpoint, read_checkpoint, save_checkpoint
from cosim.perception.models import build_model

pytestmark = pytest.mark.usefixtures("one_torch_thread")


META = {
    "model": "compact",
    "model_kwargs": {"input_size": [30, 40], "widths": [8, 8, 8]},
    "indicator_set": "paper5",
    "input_size": [30, 40],
    "mean": [0.5, 0.5, 0.5],
    "std": [0.25, 0.25, 0.25],
    "manifest": {"count": 3},
}


def test_round_trip(tmp_path: Path) -> None:
    torch.manual_seed(0)
    model = build_model("compact", input_size=(30, 40), widths=(8, 8, 8))
    path = save_checkpoint(tmp_path / "m.pt", model, META, optimizer_state={"x": 1})
    loaded, meta = load_checkpoint(path)
    assert not loaded.training
    assert meta["channel_order"] == "BGR" and meta["torch_version"] == torch.__version__
    assert meta["manifest"] == {"count": 3}
    x = torch.randn(2, 3, 30, 40)
    with torch.inference_mode():
        torch.testing.assert_close(loaded(x), model.eval()(x))
    assert read_checkpoint(path)["optimizer_state"] == {"x": 1}
    assert not list(tmp_path.glob("*.tmp"))


def test_bad_files_give_one_line_value_errors(tmp_path: Path) -> None:
    cases = {}
    cases["missing"] = tmp_path / "nope.pt"
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"\x80\x04not a pickle at all" * 10)
    cases["garbage"] = garbage
    model = build_model("compact", input_size=(30, 40), widths=(8, 8, 8))
    good = save_checkpoint(tmp_path / "good.pt", model, META)
    truncated = tmp_path / "truncated.pt"
    truncated.write_bytes(good.read_bytes()[:2000])
    cases["truncated"] = truncated
    foreign = tmp_path / "foreign.pt"
    torch.save({"state_dict": model.state_dict()}, foreign)
    cases["foreign"] = foreign
    wrong = tmp_path / "wrong.pt"
    save_checkpoint(wrong, model, {**META, "model_kwargs": {"input_size": [30, 40]}})
    for name, path in cases.items():
        with pytest.raises(ValueError) as info:
            load_checkpoint(path)
        message = str(info.value)
        assert str(path) in message and "\n" not in message, name
    with pytest.raises(ValueError, match="weights do not fit"):
        load_checkpoint(wrong)
    with pytest.raises(ValueError, match="meta lacks"):
        save_checkpoint(tmp_path / "x.pt", model, {"model": "compact"})
