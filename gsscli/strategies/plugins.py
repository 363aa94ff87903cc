"""Finding a strategy class by name.

The built-ins, installed plug-ins (entry points of the group ``gsscli.strategies``) and
references ``package.module:Class`` or ``path/to/file.py:Class``. Whatever a user can
get wrong raises :class:`StrategyError` (a :class:`~gsscli.configs.reader.ConfigError`):
one line, no traceback.
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import inspect
import sys
import types
from collections.abc import Iterator
from contextlib import contextmanager, redirect_stdout
from importlib import metadata
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from gsscli.errors import StrategyError
from gsscli.strategies.base import Strategy
from gsscli.strategies.greedy import GreedyStrategy
from gsscli.strategies.gss import GSSStrategy
from gsscli.strategies.mc_priority import MCPriorityStrategy
from gsscli.strategies.random import RandomStrategy

ENTRY_POINT_GROUP = "gsscli.strategies"

BUILTIN: dict[str, type[Strategy]] = {
    GSSStrategy.name: GSSStrategy,
    MCPriorityStrategy.name: MCPriorityStrategy,
    GreedyStrategy.name: GreedyStrategy,
    RandomStrategy.name: RandomStrategy,
}

_HOW = ("a plug-in is a subclass of gsscli.strategies.Strategy with a Params model and "
        "decide(view, rng, *, record=False) -> Action")


# --------------------------------------------------------------------- resolution

def _known() -> str:
    eps = sorted(n for n in installed_entry_points() if n not in BUILTIN)
    text = f"built-in: {', '.join(BUILTIN)}"
    if eps:
        text += f"; installed: {', '.join(eps)}"
    return text + "; or a plug-in as 'module:Class' or 'file.py:Class'"


def installed_entry_points() -> dict[str, metadata.EntryPoint]:
    """Installed plug-ins: entry points of the group ``gsscli.strategies`` by name."""
    return {ep.name: ep for ep in metadata.entry_points(group=ENTRY_POINT_GROUP)}


def describe_exception(exc: BaseException) -> str:
    """``Type: first line of the message``, to name a plug-in's exception in one line."""
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0]}" if text else type(exc).__name__


_describe_exc = describe_exception


@contextmanager
def _extra_path(dirs: list[Path]) -> Iterator[None]:
    """Put ``dirs`` in front of ``sys.path`` for one import (then take them out)."""
    added = [str(d) for d in dirs if str(d) not in sys.path]
    sys.path[:0] = added
    try:
        yield
    finally:
        for d in added:
            if d in sys.path:
                sys.path.remove(d)


def _import_file(path: Path, ref: str) -> types.ModuleType:
    """Import a plug-in file once per process, as a module named after its path."""
    tag = hashlib.sha1(str(path).encode()).hexdigest()[:10]
    mod_name = f"gsscli_plugin_{path.stem}_{tag}"
    if mod_name in sys.modules:
        return sys.modules[mod_name]
    if not path.is_file():
        raise StrategyError(f"strategy '{ref}': no such file {path}")
    spec = importlib.util.spec_from_file_location(mod_name, path)
    if spec is None or spec.loader is None:
        raise StrategyError(f"strategy '{ref}': cannot import {path} (not a Python file?)")
    module = importlib.util.module_from_spec(spec)
    sys.modules[mod_name] = module  # before exec: dataclasses and pickling look it up
    try:
        with _extra_path([path.parent]):
            spec.loader.exec_module(module)
    except Exception as exc:  # a plug-in's import error is the user's, not ours
        del sys.modules[mod_name]
        raise StrategyError(f"strategy '{ref}': importing {path} failed: "
                            f"{_describe_exc(exc)}") from exc
    return module


def _import_module(name: str, ref: str, base_dir: Path | None) -> types.ModuleType:
    dirs = [d for d in (base_dir, Path.cwd()) if d is not None]
    try:
        with _extra_path(dirs):
            return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        if exc.name is not None and (name == exc.name or name.startswith(exc.name + ".")):
            raise StrategyError(f"strategy '{ref}': no module named '{name}' (not installed, "
                                "and not in the config's folder or the working "
                                "directory)") from exc
        raise StrategyError(f"strategy '{ref}': importing module '{name}' failed: "
                            f"{_describe_exc(exc)}") from exc
    except Exception as exc:
        raise StrategyError(f"strategy '{ref}': importing module '{name}' failed: "
                            f"{_describe_exc(exc)}") from exc


def _load_ref(ref: str, base_dir: Path | None) -> Any:
    """Return the object named by ``module:attr`` or ``file.py:attr`` (attr may be dotted)."""
    where, _, attr = ref.rpartition(":")
    if not where or not attr:
        raise StrategyError(f"strategy '{ref}': expected 'module:Class' or 'file.py:Class'")
    if where.endswith(".py") or "/" in where or "\\" in where:
        path = Path(where).expanduser()
        if not path.is_absolute():
            path = (base_dir or Path.cwd()) / path
        with redirect_stdout(sys.stderr):  # a plug-in's print never reaches stdout
            module = _import_file(path.resolve(), ref)
    else:
        with redirect_stdout(sys.stderr):
            module = _import_module(where, ref, base_dir)
    obj: Any = module
    for part in attr.split("."):
        try:
            obj = getattr(obj, part)
        except AttributeError:
            raise StrategyError(f"strategy '{ref}': '{where}' has no attribute "
                                f"'{attr}'") from None
    return obj


def check_strategy_class(obj: Any, ref: str) -> type[Strategy]:
    """``obj`` if it is a usable strategy class, else StrategyError saying what is wrong."""
    if not isinstance(obj, type):
        raise StrategyError(f"strategy '{ref}' is {_kind(obj)}, not a class; {_HOW}")
    if not issubclass(obj, Strategy):
        raise StrategyError(f"strategy '{ref}': class {obj.__name__} does not subclass "
                            f"gsscli.strategies.Strategy; {_HOW}")
    if inspect.isabstract(obj):
        missing = ", ".join(sorted(getattr(obj, "__abstractmethods__", ()))) or "decide"
        raise StrategyError(f"strategy '{ref}': class {obj.__name__} does not implement "
                            f"{missing}(); {_HOW}")
    params = getattr(obj, "Params", None)
    if not (isinstance(params, type) and issubclass(params, BaseModel)):
        raise StrategyError(f"strategy '{ref}': {obj.__name__}.Params must be a pydantic "
                            f"model (subclass gsscli.strategies.StrategyParams), got "
                            f"{_kind(params)}")
    try:
        inspect.signature(obj.decide).bind(None, None, None, record=False)
    except TypeError:
        raise StrategyError(f"strategy '{ref}': {obj.__name__}.decide"
                            f"{inspect.signature(obj.decide)} does not accept "
                            "(view, rng, *, record=False)") from None
    return obj


def _kind(obj: Any) -> str:
    if obj is None:
        return "None"
    if inspect.ismodule(obj):
        return f"a module ({obj.__name__})"
    if callable(obj) and not isinstance(obj, type):
        return f"a function ({getattr(obj, '__name__', '?')})"
    if isinstance(obj, type):
        return f"class {obj.__name__}"
    return f"a {type(obj).__name__}"


_CACHE: dict[tuple[str, str | None], type[Strategy]] = {}


def get_strategy(name_or_ref: str, *, base_dir: str | Path | None = None) -> type[Strategy]:
    """Return the strategy class for a built-in name, an entry-point name or a reference.

    Parameters
    ----------
    name_or_ref : ``gss`` …, an entry point of ``gsscli.strategies``,
        ``module:Class`` or ``path/file.py:Class``.
    base_dir : directory a relative file reference is resolved against (and searched
        for modules); default the working directory.

    Raises
    ------
    StrategyError
        Unknown name, import failure, or an object that does not fit the interface.
    """
    if name_or_ref in BUILTIN:
        return BUILTIN[name_or_ref]
    base = None if base_dir is None else Path(base_dir).resolve()
    key = (name_or_ref, None if base is None else str(base))
    if key in _CACHE:
        return _CACHE[key]
    if ":" in name_or_ref:
        obj = _load_ref(name_or_ref, base)
    else:
        ep = installed_entry_points().get(name_or_ref)
        if ep is None:
            raise StrategyError(f"unknown strategy '{name_or_ref}' ({_known()})")
        try:
            obj = ep.load()
        except Exception as exc:
            dist = getattr(ep.dist, "name", "?")
            raise StrategyError(f"strategy '{name_or_ref}' (entry point {ep.value} of "
                                f"{dist}) failed to load: {_describe_exc(exc)}") from exc
    cls = check_strategy_class(obj, name_or_ref)
    _CACHE[key] = cls
    return cls


