"""Strategies by name: the built-ins, plug-ins, and the validated strategy block of a config.

A team's strategy is named in a config as one of

- a built-in: ``gss``, ``mc-priority``, ``greedy``, ``random``;
- an installed plug-in: the name of an entry point in the group ``gsscli.strategies``;
- a plug-in by reference: ``package.module:Class`` (an importable module; the
  config file's directory and the working directory are searched too) or
  ``path/to/file.py:Class`` (a file, relative to the config file).

and written either as the bare name (``strategy: gss``) or as a block holding the
name under ``strategy`` beside that strategy's own parameters::

    strategy: {strategy: mc-priority, shoot_threshold: 0.6}

That block is :data:`StrategySpec`, a discriminated union on ``strategy``: one
variant per built-in (its parameters are its fields, so an error names the field,
``teams[1].strategy.shoot_threshold: Input should be less than or equal to 1``) and
one for plug-ins, whose parameters are checked against the plug-in class's
``Params`` when the config is validated. Two more spellings are accepted: a path to
a YAML file holding the block (``strategy: mc_priority.yaml``) and the older
``{name: ..., params: {...}}``.

Whatever a user can get wrong — an unknown name, a module that does not import, an
object that is not a :class:`~gsscli.strategies.base.Strategy` — raises
:class:`StrategyError` (a :class:`~gsscli.loading.ConfigError`), one line, no
traceback.
"""

from __future__ import annotations

import difflib
import hashlib
import importlib
import importlib.util
import inspect
import sys
import types
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, TypeAlias

from pydantic import (
    BaseModel,
    ConfigDict,
    Discriminator,
    PrivateAttr,
    Tag,
    TypeAdapter,
    ValidationError,
    ValidationInfo,
    ValidatorFunctionWrapHandler,
    WrapValidator,
    model_validator,
)
from pydantic_core import InitErrorDetails, PydanticCustomError

from gsscli.loading import ConfigError, NodeIndex, Position, load_yaml, validate_model
from gsscli.strategies.base import Strategy, StrategyParams, TeamContext
from gsscli.strategies.greedy import GreedyParams, GreedyStrategy
from gsscli.strategies.gss import GSSParams, GSSStrategy
from gsscli.strategies.mc_priority import MCPriorityParams, MCPriorityStrategy
from gsscli.strategies.random import RandomParams, RandomStrategy

__all__ = [
    "BUILTIN",
    "ENTRY_POINT_GROUP",
    "ParamInfo",
    "PluginSpec",
    "StrategyBlock",
    "StrategyError",
    "StrategyInfo",
    "StrategySpec",
    "available_strategies",
    "check_strategy_class",
    "describe_params",
    "get_strategy",
    "load_strategy_file",
    "parse_strategy_spec",
]

ENTRY_POINT_GROUP = "gsscli.strategies"

BUILTIN: dict[str, type[Strategy]] = {
    GSSStrategy.name: GSSStrategy,
    MCPriorityStrategy.name: MCPriorityStrategy,
    GreedyStrategy.name: GreedyStrategy,
    RandomStrategy.name: RandomStrategy,
}

_HOW = ("a plug-in is a subclass of gsscli.strategies.Strategy with a Params model and "
        "decide(view, rng, *, record=False) -> Action")


class StrategyError(ConfigError):
    """A strategy name or plug-in reference that cannot be used (user error)."""


# --------------------------------------------------------------------- resolution

def _known() -> str:
    eps = sorted(n for n in _entry_points() if n not in BUILTIN)
    text = f"built-in: {', '.join(BUILTIN)}"
    if eps:
        text += f"; installed: {', '.join(eps)}"
    return text + "; or a plug-in as 'module:Class' or 'file.py:Class'"


def _entry_points() -> dict[str, metadata.EntryPoint]:
    """Installed plug-ins: entry points of the group ``gsscli.strategies`` by name."""
    return {ep.name: ep for ep in metadata.entry_points(group=ENTRY_POINT_GROUP)}


def _describe_exc(exc: BaseException) -> str:
    text = str(exc).strip().splitlines()
    return f"{type(exc).__name__}: {text[0]}" if text else type(exc).__name__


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
    """The object named by ``module:attr`` or ``file.py:attr`` (attr may be dotted)."""
    where, _, attr = ref.rpartition(":")
    if not where or not attr:
        raise StrategyError(f"strategy '{ref}': expected 'module:Class' or 'file.py:Class'")
    if where.endswith(".py") or "/" in where or "\\" in where:
        path = Path(where).expanduser()
        if not path.is_absolute():
            path = (base_dir or Path.cwd()) / path
        module = _import_file(path.resolve(), ref)
    else:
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
    """The strategy class for a built-in name, an entry-point name or a reference.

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
        ep = _entry_points().get(name_or_ref)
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


# --------------------------------------------------------------------- the config block

class StrategyBlock(BaseModel):
    """What every variant of :data:`StrategySpec` offers."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)

    strategy: str

    @property
    def name(self) -> str:
        """The strategy's name or plug-in reference, as written in the config."""
        return self.strategy

    def strategy_class(self) -> type[Strategy]:
        return BUILTIN[self.strategy]

    def params_dict(self) -> dict[str, Any]:
        """The strategy's parameters as given (without ``strategy``)."""
        return {k: getattr(self, k) for k in type(self).model_fields if k != "strategy"}

    def build_params(self) -> StrategyParams:
        """The validated parameter model to construct the strategy with."""
        return self.strategy_class().Params.model_validate(self.params_dict())

    def build(self, team: TeamContext) -> Strategy:
        """The strategy instance for a :class:`~gsscli.strategies.base.TeamContext`."""
        return self.strategy_class()(team, self.build_params())


class GSSSpec(StrategyBlock, GSSParams):
    """``strategy: gss`` and the GSS strategy's parameters."""

    strategy: Literal["gss"]


class MCPrioritySpec(StrategyBlock, MCPriorityParams):
    """``strategy: mc-priority`` and its thresholds and counts."""

    strategy: Literal["mc-priority"]


class GreedySpec(StrategyBlock, GreedyParams):
    """``strategy: greedy`` (no parameters)."""

    strategy: Literal["greedy"]


class RandomSpec(StrategyBlock, RandomParams):
    """``strategy: random`` (no parameters)."""

    strategy: Literal["random"]


_BUILTIN_SPECS: dict[str, type[StrategyBlock]] = {
    "gss": GSSSpec, "mc-priority": MCPrioritySpec, "greedy": GreedySpec, "random": RandomSpec,
}
assert set(_BUILTIN_SPECS) == set(BUILTIN), "every built-in needs its spec variant"


def _nested_errors(exc: ValidationError, fields: list[str]) -> ValidationError:
    """A plug-in's parameter errors as a ValidationError that pydantic nests under the
    strategy block's location (a ValueError would lose the parameter's name).

    ``fields``: the parameter names the plug-in accepts, to word its unknown keys (the
    config loader only knows the fields of the spec models).
    """
    details: list[InitErrorDetails] = []
    for err in exc.errors(include_url=False):
        kind, msg = err["type"], err["msg"]
        if kind == "extra_forbidden":
            close = difflib.get_close_matches(str(err["loc"][-1]), fields, n=1)
            kind = "unknown_parameter"
            msg = (f"unknown key, did you mean '{close[0]}'?" if close else
                   "unknown key" + (f"; allowed: {', '.join(fields)}" if fields else
                                    " (this strategy takes no parameters)"))
        details.append(InitErrorDetails(
            type=PydanticCustomError(kind, "{msg}", {"msg": msg}),
            loc=tuple(err["loc"]), input=err.get("input")))
    return ValidationError.from_exception_data(exc.title, details)


class PluginSpec(StrategyBlock):
    """A plug-in strategy and its parameters (checked against the class's ``Params``).

    Holds only plain data (the reference, the parameters as given, the directory it
    was resolved from), so that it pickles into tournament workers; the class is
    looked up again there.
    """

    model_config = ConfigDict(extra="allow", allow_inf_nan=False, frozen=True)

    _base_dir: str | None = PrivateAttr(None)

    @model_validator(mode="wrap")
    @classmethod
    def _check(cls, data: Any, handler: ValidatorFunctionWrapHandler,
               info: ValidationInfo) -> Any:
        if not isinstance(data, dict) or not isinstance(data.get("strategy"), str):
            return handler(data)
        base = _context_dir(info)
        try:
            scls = get_strategy(data["strategy"], base_dir=base)
        except StrategyError as err:
            raise PydanticCustomError("unknown_strategy", "{msg}", {"msg": str(err)}) from None
        params = {k: v for k, v in data.items() if k != "strategy"}
        try:
            scls.Params.model_validate(params)
        except ValidationError as exc:
            raise _nested_errors(exc, fields=list(scls.Params.model_fields)) from None
        spec = handler(data)
        spec._base_dir = None if base is None else str(base.resolve())
        return spec

    def strategy_class(self) -> type[Strategy]:
        return get_strategy(self.strategy, base_dir=self._base_dir)

    def params_dict(self) -> dict[str, Any]:
        return dict(self.__pydantic_extra__ or {})


def _context_dir(info: ValidationInfo) -> Path | None:
    base = (info.context or {}).get("base_dir")
    return None if base is None else Path(base)


def _tag(value: Any) -> str:
    """Discriminator: the variant class name for a block (a plain union's tag, so the
    config loader can tell which model's keys to suggest)."""
    name = value.get("strategy") if isinstance(value, dict) else getattr(value, "strategy", None)
    spec = _BUILTIN_SPECS.get(name) if isinstance(name, str) else None
    return (spec or PluginSpec).__name__


def _spelling(value: Any, handler: ValidatorFunctionWrapHandler, info: ValidationInfo) -> Any:
    """Accept a bare name, a YAML file of a block and the ``{name, params}`` form."""
    if isinstance(value, str) and value.endswith((".yaml", ".yml")) and ":" not in value:
        return _from_file(value, info)
    if isinstance(value, str):
        if value not in BUILTIN:  # report a bad name as the user wrote it
            try:
                get_strategy(value, base_dir=_context_dir(info))
            except StrategyError as err:
                raise PydanticCustomError("unknown_strategy", "{msg}",
                                          {"msg": str(err)}) from None
        return handler({"strategy": value})
    if not isinstance(value, dict | StrategyBlock):
        raise PydanticCustomError(
            "strategy_type", "expected a strategy name or a mapping with a 'strategy' key")
    if isinstance(value, dict) and "strategy" not in value and "name" in value \
            and set(value) <= {"name", "params"}:
        params = value.get("params") or {}
        if not isinstance(params, dict):
            raise PydanticCustomError("dict_type", "params must be a mapping of values")
        try:
            return handler({"strategy": value["name"], **params})
        except ValidationError as exc:  # point into `params`, where the values are
            raise _legacy_errors(exc) from None
    return handler(value)


def _legacy_errors(exc: ValidationError) -> ValidationError:
    details: list[InitErrorDetails] = []
    for err in exc.errors(include_url=False):
        loc = tuple(err["loc"])
        if len(loc) >= 2 and loc[1] != "strategy":
            loc = (loc[0], "params", *loc[1:])
        details.append(InitErrorDetails(
            type=PydanticCustomError(err["type"], "{msg}", {"msg": err["msg"]}),
            loc=loc, input=err.get("input")))
    return ValidationError.from_exception_data(exc.title, details)


def load_strategy_file(path: str | Path) -> StrategyBlock:
    """Load a YAML file holding one strategy block (``configs/mc_priority.yaml``).

    Relative plug-in references in it are resolved against the file's directory.

    Raises
    ------
    ConfigError
        ``file:line:col: field: message`` lines, as for every config.
    """
    path = Path(path)
    data, index = load_yaml(path)
    try:
        return validate_model(_FileBlock, {"spec": data}, path=path, index=_Shifted(index),
                              context={"base_dir": str(path.parent)}).spec
    except ConfigError as err:
        # The wrapper's level is not in the file: "f:3:1: spec.x: ..." → "f:3:1: x: ...".
        lines = [ln.replace(": spec.", ": ", 1).replace(": spec: ", ": ", 1)
                 for ln in err.lines]
        raise ConfigError(lines, path=path) from None


def _from_file(value: str, info: ValidationInfo) -> StrategyBlock:
    base = _context_dir(info)
    path = Path(value).expanduser()
    if not path.is_absolute() and base is not None:
        path = base / path
    try:
        return load_strategy_file(path)
    except ConfigError as err:
        raise PydanticCustomError("strategy_file", "{msg}",
                                  {"msg": "; ".join(err.lines)}) from None


if TYPE_CHECKING:
    StrategySpec: TypeAlias = StrategyBlock
else:
    StrategySpec = Annotated[
        Annotated[GSSSpec, Tag("GSSSpec")]
        | Annotated[MCPrioritySpec, Tag("MCPrioritySpec")]
        | Annotated[GreedySpec, Tag("GreedySpec")]
        | Annotated[RandomSpec, Tag("RandomSpec")]
        | Annotated[PluginSpec, Tag("PluginSpec")],
        Discriminator(_tag),
        WrapValidator(_spelling),
    ]
"""A team's strategy block: one of :class:`GSSSpec`, :class:`MCPrioritySpec`,
:class:`GreedySpec`, :class:`RandomSpec` or :class:`PluginSpec` (all
:class:`StrategyBlock`), chosen by the key ``strategy`` (a discriminated union; to a
type checker, :class:`StrategyBlock`). Use it as a field's type;
:func:`parse_strategy_spec` validates one on its own."""


class _FileBlock(BaseModel):
    """Wrapper to validate a strategy block read from its own file: a model field of
    type :data:`StrategySpec`, so that the loader's messages know the variants' keys."""

    model_config = ConfigDict(extra="forbid")

    spec: StrategySpec


class _Shifted(NodeIndex):
    """A file's NodeIndex seen through :class:`_FileBlock`'s extra ``spec`` level."""

    __slots__ = ("_inner",)

    def __init__(self, inner: NodeIndex) -> None:
        super().__init__()
        self._inner = inner

    @staticmethod
    def _strip(path: Sequence[str | int]) -> tuple[str | int, ...]:
        p = tuple(path)
        return p[1:] if p[:1] == ("spec",) else p

    def locate(self, path: Sequence[str | int]) -> Position | None:
        return self._inner.locate(self._strip(path))

    def locate_key(self, path: Sequence[str | int]) -> Position | None:
        return self._inner.locate_key(self._strip(path))

    def nearest(self, path: Sequence[str | int]) -> Position | None:
        return self._inner.nearest(self._strip(path))


_ADAPTER: TypeAdapter[StrategyBlock] = TypeAdapter(StrategySpec)


def parse_strategy_spec(value: Any, *, base_dir: str | Path | None = None) -> StrategyBlock:
    """Validate one strategy block (``"gss"``, ``{"strategy": ..., ...}``, ...).

    Raises pydantic's ValidationError, as any model does.
    """
    ctx = None if base_dir is None else {"base_dir": str(base_dir)}
    return _ADAPTER.validate_python(value, context=ctx)


# --------------------------------------------------------------------- listing

@dataclass(frozen=True)
class ParamInfo:
    """One parameter of a strategy, for listings: name, type, default, bounds, help."""

    name: str
    type: str
    required: bool
    default: Any
    bounds: str
    description: str


@dataclass(frozen=True)
class StrategyInfo:
    """A strategy that can be named in a config, for ``gss strategies``."""

    name: str
    description: str
    source: str
    params: tuple[ParamInfo, ...]
    error: str | None = None


def _type_name(annotation: Any) -> str:
    if isinstance(annotation, type):
        return annotation.__name__
    return str(annotation).replace("typing.", "")


def describe_params(params: type[BaseModel]) -> tuple[ParamInfo, ...]:
    """The fields of a strategy's ``Params`` model as :class:`ParamInfo` rows."""
    ops: list[tuple[str, Callable[[Any], Any]]] = [
        ("ge", lambda v: f"≥ {v}"), ("gt", lambda v: f"> {v}"),
        ("le", lambda v: f"≤ {v}"), ("lt", lambda v: f"< {v}")]
    rows = []
    for name, f in params.model_fields.items():
        bounds = [fmt(getattr(m, op)) for m in f.metadata for op, fmt in ops
                  if getattr(m, op, None) is not None]
        default = None if f.is_required() else f.get_default(call_default_factory=True)
        rows.append(ParamInfo(name=f.alias or name, type=_type_name(f.annotation),
                              required=f.is_required(), default=default, bounds=", ".join(bounds),
                              description=f.description or ""))
    return tuple(rows)


def _summary(cls: type[Strategy]) -> str:
    text = cls.description or (inspect.getdoc(cls) or "").strip()
    return text.splitlines()[0] if text else ""


def available_strategies() -> list[StrategyInfo]:
    """Built-ins, then installed entry-point plug-ins (a plug-in that fails to load is
    listed with its error instead of its parameters)."""
    out = [StrategyInfo(name, _summary(cls), "built-in", describe_params(cls.Params))
           for name, cls in BUILTIN.items()]
    for name, ep in sorted(_entry_points().items()):
        dist = getattr(ep.dist, "name", None) or "?"
        source = f"plug-in {ep.value} ({dist})"
        if name in BUILTIN:
            out.append(StrategyInfo(name, "", source, (), error="shadowed by the built-in "
                                    "of the same name"))
            continue
        try:
            cls = get_strategy(name)
        except StrategyError as err:
            out.append(StrategyInfo(name, "", source, (), error=str(err)))
            continue
        out.append(StrategyInfo(name, _summary(cls), source, describe_params(cls.Params)))
    return out
