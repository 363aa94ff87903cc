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
:class:`StrategyError` (a :class:`~gsscli.configs.reader.ConfigError`), one line, no
traceback.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence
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

from gsscli.configs.reader import NodeIndex, Position, load_yaml
from gsscli.configs.validation import validate_model
from gsscli.errors import ConfigError
from gsscli.strategies.base import Strategy, StrategyParams, TeamContext
from gsscli.strategies.catalog import (
    ParamInfo,
    StrategyInfo,
    available_strategies,
    describe_params,
)
from gsscli.strategies.greedy import GreedyParams
from gsscli.strategies.gss import GSSParams
from gsscli.strategies.mc_priority import MCPriorityParams
from gsscli.strategies.plugins import (
    BUILTIN,
    ENTRY_POINT_GROUP,
    StrategyError,
    check_strategy_class,
    get_strategy,
)
from gsscli.strategies.random import RandomParams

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


class StrategyBlock(BaseModel):
    """What every variant of :data:`StrategySpec` offers."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)

    strategy: str

    @property
    def name(self) -> str:
        """The strategy's name or plug-in reference, as written in the config."""
        return self.strategy

    def strategy_class(self) -> type[Strategy]:
        """Return the strategy class the block names."""
        return BUILTIN[self.strategy]

    def params_dict(self) -> dict[str, Any]:
        """Return the strategy's parameters as given (without ``strategy``)."""
        return {k: getattr(self, k) for k in type(self).model_fields if k != "strategy"}

    def build_params(self) -> StrategyParams:
        """Build the validated parameter model to construct the strategy with."""
        return self.strategy_class().Params.model_validate(self.params_dict())

    def build(self, team: TeamContext) -> Strategy:
        """Build the strategy instance for a :class:`~gsscli.strategies.base.TeamContext`."""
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
    """Wrap a plug-in's parameter errors in a ValidationError.

    Pydantic nests it under the strategy block's location (a ValueError would lose
    the parameter's name).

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
        """Load the plug-in's class (a path is relative to the config's folder)."""
        return get_strategy(self.strategy, base_dir=self._base_dir)

    def params_dict(self) -> dict[str, Any]:
        """Return the plug-in's parameters as given (the block's other keys)."""
        return dict(self.__pydantic_extra__ or {})


def _context_dir(info: ValidationInfo) -> Path | None:
    base = (info.context or {}).get("base_dir")
    return None if base is None else Path(base)


def _tag(value: Any) -> str:
    """Return the variant class name for a block: the discriminator.

    A plain union's tag, so the config loader can tell which model's keys to suggest.
    """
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
    """Wrapper to validate a strategy block read from its own file.

    A model field of type :data:`StrategySpec`, so that the loader's messages know the
    variants' keys.
    """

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


