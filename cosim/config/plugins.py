"""Classes of the user's own, named by import path in a config: `"package.module:Name"`.

`controller.kind` and `perception.kind` take either a built-in name or such a path
(docs/plugins.md). `load_class` imports the module, finds the class and checks that it has the
methods of the protocol it must implement; `check_keywords` checks that the keyword parameters
from the config (`controller.params`) fit its constructor. Both raise ValueError with one line
that says what is wrong; the config classes prefix it with the key path, so the CLI reports it
as `controller.kind: ...` with exit code 2, before anything runs.
"""

from __future__ import annotations

import importlib
import inspect
import re
from collections.abc import Callable, Iterable, Mapping
from typing import Any, TypeVar

Entry = TypeVar("Entry")

_PATH = re.compile(r"^[A-Za-z_]\w*(\.[A-Za-z_]\w*)*:[A-Za-z_]\w*(\.[A-Za-z_]\w*)*$")


def is_import_path(kind: str) -> bool:
    """`package.module:Name` (the class may be nested: `module:Outer.Inner`)."""
    return ":" in kind


def entry_of(kind: str, builtins: Mapping[str, Entry], plugin: Callable[[str], Entry]) -> Entry:
    """The registry entry of a built-in name, or `plugin(kind)` for a `package.module:Name`;
    ValueError (one line) for anything else."""
    entry = builtins.get(kind)
    if entry is not None:
        return entry
    if not is_import_path(kind):
        names = ", ".join(repr(k) for k in builtins)
        raise ValueError(f"expected one of {names} or package.module:ClassName, got {kind!r}")
    return plugin(kind)


def summary_of(cls: type, path: str) -> str:
    """A plugin's one-line description: its docstring's first line, else its path."""
    doc = (cls.__doc__ or "").strip().splitlines()
    return doc[0] if doc else path


def load_class(path: str, protocol: str, methods: Iterable[str]) -> type:
    """The class at `path`, which must define every one of `methods` (the `protocol`'s).

    ValueError (one line) for a malformed path, a module that cannot be imported (missing, or
    failing at import), a missing attribute, something that is not a class, or a class that
    lacks one of the methods."""
    if not _PATH.match(path):
        raise ValueError(f"{path!r}: expected package.module:ClassName")
    module_name, _, qualname = path.partition(":")
    try:
        module = importlib.import_module(module_name)
    except ModuleNotFoundError as error:
        if error.name and module_name.startswith(error.name):
            raise ValueError(
                f"{path}: no module named {error.name!r} (is its folder on PYTHONPATH?)"
            ) from None
        raise ValueError(f"{path}: importing {module_name} failed: {_one_line(error)}") from None
    except Exception as error:  # noqa: BLE001 - the user's module failed: say how, in one line
        raise ValueError(f"{path}: importing {module_name} failed: {_one_line(error)}") from None
    obj: Any = module
    for part in qualname.split("."):
        if not hasattr(obj, part):
            raise ValueError(f"{path}: {obj.__name__} has no attribute {part!r}")
        obj = getattr(obj, part)
    if not inspect.isclass(obj):
        raise ValueError(f"{path}: is a {type(obj).__name__}, not a class")
    missing = [m for m in methods if not _defines(obj, m)]
    if missing:
        names = ", ".join(f"{m}()" for m in missing)
        raise ValueError(f"{path}: does not implement the {protocol} protocol (no {names})")
    return obj


def _defines(cls: type, method: str) -> bool:
    """The class (or a base of it, but not `object` or the metaclass) defines `method`."""
    return any(callable(vars(k).get(method)) for k in cls.__mro__ if k is not object)


def check_keywords(
    cls: type, params: Mapping[str, Any], supplied: Iterable[str] = ()
) -> dict[str, bool]:
    """Check that `cls(**params, ...)` can be called; return which of the `supplied` keywords
    (those cosim passes itself: seed, road) its constructor accepts.

    ValueError (one line) for a keyword it does not take, a required one that is missing, or a
    parameter that `supplied` reserves."""
    try:
        signature = inspect.signature(cls)
    except (TypeError, ValueError):  # a builtin's constructor: no signature to check
        return {name: False for name in supplied}
    names = signature.parameters
    accepts = {name: name in names for name in supplied}
    taken = sorted(set(params) & set(supplied))
    if taken:
        raise ValueError(f"{taken[0]}: set by cosim itself (the run's), not a parameter")
    try:
        signature.bind(**dict.fromkeys(params), **{n: None for n, ok in accepts.items() if ok})
    except TypeError as error:
        wanted = [
            n
            for n, p in names.items()
            if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY) and n not in supplied
        ]
        takes = f" (it takes: {', '.join(wanted)})" if wanted else " (it takes none)"
        raise ValueError(f"{cls.__name__}: {error}{takes}") from None
    return accepts


def instantiate(cls: type, params: Mapping[str, Any], supplied: Mapping[str, Any]) -> Any:
    """`cls(**params)`, plus those of the `supplied` keywords (cosim's own: seed, road) that its
    constructor takes; ValueError (one line) as `check_keywords`."""
    accepts = check_keywords(cls, params, supplied)
    return cls(**params, **{name: value for name, value in supplied.items() if accepts[name]})


def _one_line(error: BaseException) -> str:
    lines = str(error).strip().splitlines()
    text = lines[0] if lines else ""
    return f"{type(error).__name__}: {text}" if text else type(error).__name__
