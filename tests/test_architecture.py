"""The package layers of docs/architecture.md, checked against every import in cosim/ (ast)."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGE = ROOT / "cosim"


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


MODULES = {_module_name(p): p for p in sorted(PACKAGE.rglob("*.py"))}


def _resolve(name: str) -> str | None:
    """The cosim module an imported name stands for (a package's __init__ for a package)."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _imports(module: str) -> dict[str, set[str]]:
    """Every name a module imports -> the cosim modules it imports ({} for none), counting
    imports inside functions; `from pkg import mod` counts as pkg.mod."""
    tree = ast.parse(MODULES[module].read_text())
    found: dict[str, set[str]] = {}
    package = module if MODULES[module].name == "__init__.py" else module.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                found.setdefault(alias.name, set())
                if alias.name.startswith("cosim") and (target := _resolve(alias.name)):
                    found[alias.name].add(target)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative import
                base = ".".join(package.split(".")[: len(package.split(".")) - node.level + 1])
                base = f"{base}.{node.module}" if node.module else base
            found.setdefault(base, set())
            if base.startswith("cosim"):
                for alias in node.names:
                    target = _resolve(f"{base}.{alias.name}") or _resolve(base)
                    if target:
                        found[base].add(target)
    return found


def _layers() -> tuple[dict[str, str], dict[str, set[str]]]:
    """(module prefix -> layer, layer -> the layers it may import) from docs/architecture.md."""
    text = (ROOT / "docs" / "architecture.md").read_text()
    prefix_layer: dict[str, str] = {}
    allowed: dict[str, set[str]] = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 4 or not cells[1].startswith("`cosim"):
            continue
        layer, modules, _, may = cells
        for prefix in re.findall(r"`(cosim[\w.]*)`", modules):
            prefix_layer[prefix] = layer
        allowed[layer] = {"*"} if may == "everything" else set(re.findall(r"\w+", may)) - {"—"}
    return prefix_layer, allowed


PREFIX_LAYER, ALLOWED = _layers()


def _covers(prefix: str, module: str) -> bool:
    """The table's `cosim` is the package's __init__ alone; any other entry is a prefix."""
    return module == prefix or (prefix != "cosim" and module.startswith(prefix + "."))


def _layer(module: str) -> str:
    return PREFIX_LAYER[max((p for p in PREFIX_LAYER if _covers(p, module)), key=len)]


def test_the_table_names_every_layer_and_every_module_has_one() -> None:
    assert set(ALLOWED) >= {"base", "road", "sim", "experiment", "cli"}
    for layer, targets in ALLOWED.items():
        assert targets <= set(ALLOWED) | {"*"}, f"{layer}: unknown layers {targets - set(ALLOWED)}"
    for module in MODULES:
        assert any(_covers(p, module) for p in PREFIX_LAYER), f"{module}: in no layer"


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_follow_the_layers(module: str) -> None:
    layer = _layer(module)
    for name, targets in _imports(module).items():
        for target in targets:
            other = _layer(target)
            ok = other == layer or other in ALLOWED[layer] or "*" in ALLOWED[layer]
            assert ok, f"{module} ({layer}) imports {target} ({other}), not in {ALLOWED[layer]}"
        if name.split(".")[0] in ("libsumo", "traci"):
            assert module == "cosim.bridge", f"{module} imports {name}: only the bridge may"
        if name.split(".")[0] == "torch":
            assert _layer(module) in ("perception", "training"), f"{module} imports torch"


def test_no_import_cycle() -> None:
    graph = {m: set().union(*_imports(m).values()) - {m} for m in MODULES}
    # Importing cosim.a.b imports the package cosim.a first: that is not a dependency cycle.
    graph = {m: {t for t in deps if not m.startswith(t + ".")} for m, deps in graph.items()}
    state: dict[str, int] = {}  # 1: on the current path, 2: done

    def visit(module: str, path: list[str]) -> None:
        state[module] = 1
        for target in sorted(graph[module]):
            if state.get(target) == 1:
                cycle = path[path.index(target) :] + [target]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if target not in state:
                visit(target, [*path, target])
        state[module] = 2

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])


def _printed_by(code: str) -> str:
    """What a fresh interpreter prints running `code` (a clean sys.modules)."""
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=ROOT
    )
    return out.stdout.strip()


def test_at_most_ten_modules_at_the_top_level() -> None:
    top = sorted(p.name for p in PACKAGE.glob("*.py"))
    assert len(top) <= 10, top


def test_a_run_without_a_cnn_does_not_load_torch_or_the_builders() -> None:
    code = (
        "import sys, cosim.cli, cosim.experiment.loop, cosim.experiment.scene;"
        "print(sorted(m for m in sys.modules if m == 'torch' or m.startswith('cosim.nets')"
        " or m.startswith('cosim.perception.training')))"
    )
    assert _printed_by(code) == "[]"


def test_a_run_loads_no_torch_onnx_matplotlib_or_ray_until_it_needs_them() -> None:
    """The CNN on OpenCV needs neither torch nor onnx; a plot loads matplotlib, --backend ray
    ray (start-up: `import torch` alone took 2-3 s of a 0.5 s run's 6.8)."""
    code = (
        "import sys, cosim.cli, cosim.experiment.loop, cosim.experiment.recording,"
        " cosim.perception.cnn, cosim.perception.runtime, cosim.perception.targets,"
        " cosim.sweeps.runner, cosim.sweeps.backends;"
        "print(sorted({m.split('.')[0] for m in sys.modules} & "
        "{'torch', 'onnx', 'matplotlib', 'ray'}))"
    )
    assert _printed_by(code) == "[]"


def test_import_cosim_is_light_and_registers_the_environment() -> None:
    code = (
        "import sys, cosim, gymnasium;"
        "print(cosim.ENV_ID in gymnasium.registry, sorted(m for m in sys.modules"
        " if m.split('.')[0] in ('torch', 'libsumo', 'traci', 'matplotlib', 'cv2')"
        " or (m.startswith('cosim.') and m != 'cosim')))"
    )
    assert _printed_by(code) == "True []"


def test_the_public_api() -> None:
    import cosim

    assert {"HostCommand", "Observation", "Driver", "run", "load_config", "sweep"} <= set(
        cosim.__all__
    )
    for name in cosim.__all__:
        assert getattr(cosim, name) is not None, name
