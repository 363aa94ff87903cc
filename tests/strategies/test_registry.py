"""The strategy registry: built-ins by name, the config's strategy block (a union on
``strategy``) and its error messages, plug-ins by ``module:Class``, ``file.py:Class``
and entry point, each failure a clear one-line error; ``gss strategies``."""

from __future__ import annotations

import pickle
import textwrap
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from pydantic import BaseModel
from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.configs.validation import validate_model
from gsscli.errors import ConfigError
from gsscli.sim import config as sim_config
from gsscli.sim.config import MatchConfig
from gsscli.sim.match import play_match
from gsscli.strategies import (
    BUILTIN,
    GreedyStrategy,
    GSSStrategy,
    MCPriorityParams,
    MCPriorityStrategy,
    RandomStrategy,
    Strategy,
    StrategyBlock,
    StrategyError,
    StrategySpec,
    TeamContext,
    available_strategies,
    get_strategy,
    parse_strategy_spec,
    plugins,
)

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
runner = CliRunner()

def match_config(data: dict[str, Any], base_dir: Path | None = None) -> MatchConfig:
    ctx = None if base_dir is None else {"base_dir": str(base_dir)}
    return MatchConfig.model_validate(data, context=ctx)


def test_the_simulator_uses_this_strategy_block() -> None:
    assert sim_config.StrategySpec is StrategySpec


@pytest.fixture(autouse=True)
def _fresh_registry(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(plugins, "_CACHE", {})


class _Teams(BaseModel):
    """A stand-in for a config with teams, to see the loader's messages."""

    teams: list[dict[str, StrategySpec]]


def errors(block: Any, base_dir: Path | None = None) -> list[str]:
    """The loader's error lines for ``teams[1].strategy = block``."""
    data = {"teams": [{"strategy": "gss"}, {"strategy": block}]}
    ctx = None if base_dir is None else {"base_dir": str(base_dir)}
    with pytest.raises(ConfigError) as info:
        validate_model(_Teams, data, path="m.yaml", index=None, context=ctx)
    return info.value.lines


# --------------------------------------------------------------------- built-ins

def test_the_four_builtins_are_registered_by_name() -> None:
    assert BUILTIN == {"gss": GSSStrategy, "mc-priority": MCPriorityStrategy,
                       "greedy": GreedyStrategy, "random": RandomStrategy}
    for name, cls in BUILTIN.items():
        assert get_strategy(name) is cls and cls.name == name and cls.description


def test_unknown_name_lists_what_is_known() -> None:
    with pytest.raises(StrategyError, match=r"unknown strategy 'gsss'.*gss, mc-priority, "
                                            "greedy, random"):
        get_strategy("gsss")
    assert isinstance(StrategyError("x"), ConfigError)  # the CLI's edge catches it


@pytest.mark.parametrize(("block", "cls", "params"), [
    ("gss", GSSStrategy, {}),
    ({"strategy": "mc-priority"}, MCPriorityStrategy, {}),
    ({"strategy": "mc-priority", "shoot_threshold": 0.7, "n_dir": 8}, MCPriorityStrategy,
     {"shoot_threshold": 0.7, "n_dir": 8}),
    ({"name": "mc-priority", "params": {"pass_margin_s": 1.0}}, MCPriorityStrategy,
     {"pass_margin_s": 1.0}),  # the older spelling
    ({"name": "random"}, RandomStrategy, {}),
    ("greedy", GreedyStrategy, {}),
])
def test_strategy_block_spellings(block: Any, cls: type[Strategy], params: dict[str, Any]
                                  ) -> None:
    spec = parse_strategy_spec(block)
    assert isinstance(spec, StrategyBlock)
    assert spec.name == cls.name and spec.strategy_class() is cls
    built = spec.build_params()
    assert type(built) is cls.Params
    assert built == cls.Params(**params)
    assert isinstance(spec.build(TeamContext()), cls)
    assert pickle.loads(pickle.dumps(spec)) == spec  # tournament workers get it pickled


def test_strategy_block_from_a_yaml_file(tmp_path: Path) -> None:
    (tmp_path / "mine.yaml").write_text("strategy: mc-priority\npass_threshold: 0.8\n")
    spec = parse_strategy_spec("mine.yaml", base_dir=tmp_path)
    assert spec.build_params() == MCPriorityParams(pass_threshold=0.8)
    shipped = parse_strategy_spec(str(ROOT / "configs" / "mc_priority.yaml"))
    assert shipped.name == "mc-priority"


@pytest.mark.parametrize(("block", "expected"), [
    ({"strategy": "mc-priority", "shoot_threshold": 2},
     "m.yaml: teams[1].strategy.shoot_threshold: Input should be less than or equal to 1"),
    ({"strategy": "mc-priority", "shoot_treshold": 0.3},
     "m.yaml: teams[1].strategy.shoot_treshold: unknown key, did you mean 'shoot_threshold'?"),
    ({"strategy": "mc-priority", "n_dir": 0},
     "m.yaml: teams[1].strategy.n_dir: Input should be greater than or equal to 1"),
    ({"strategy": "greedy", "kick": "forward"}, "m.yaml: teams[1].strategy.kick: unknown key"),
    ({"name": "mc-priority", "params": {"pass_threshold": -1}},
     "m.yaml: teams[1].strategy.params.pass_threshold: Input should be greater than or equal "
     "to 0"),
    ("gsss", "m.yaml: teams[1].strategy: unknown strategy 'gsss' (built-in: gss, "),
    ({"strategy": "gsss"}, "m.yaml: teams[1].strategy: unknown strategy 'gsss'"),
    (3, "m.yaml: teams[1].strategy: expected a strategy name or a mapping with a 'strategy' "
        "key"),
    ({"shoot_threshold": 0.5}, "m.yaml: teams[1].strategy.strategy: Field required"),
])
def test_errors_name_the_field_path(block: Any, expected: str) -> None:
    lines = errors(block)
    assert len(lines) == 1 and lines[0].startswith(expected), lines


def test_errors_in_a_strategy_file_name_its_line(tmp_path: Path) -> None:
    (tmp_path / "bad.yaml").write_text("strategy: mc-priority\nshoot_threshold: 3\n")
    (line,) = errors("bad.yaml", base_dir=tmp_path)
    assert line.startswith("m.yaml: teams[1].strategy: ")
    assert f"{tmp_path / 'bad.yaml'}:2:18: shoot_threshold: Input should be less than" in line


# --------------------------------------------------------------------- plug-ins

PLUGIN = '''
import math
from gsscli.strategies import Action, Strategy, StrategyParams


class Kicker(Strategy):
    """Kick the ball straight ahead with a chosen kick."""

    class Params(StrategyParams):
        kick: str = "forward"

    def decide(self, view, rng, *, record=False):
        return Action((0.0, 0.0), 0.0, self.params.kick)


def not_a_class():
    pass


class NotAStrategy:
    pass


class Abstract(Strategy):
    pass


class BadParams(Kicker):
    Params = dict


class BadDecide(Kicker):
    def decide(self, view):
        return None
'''


@pytest.fixture
def plugin_dir(tmp_path: Path) -> Path:
    (tmp_path / "kicker_mod_a.py").write_text(PLUGIN)
    (tmp_path / "broken_mod_a.py").write_text("import math\nraise RuntimeError('boom')\n")
    (tmp_path / "syntax_mod_a.py").write_text("def f(:\n")
    return tmp_path


@pytest.mark.parametrize("ref", ["kicker_mod_a.py:Kicker", "kicker_mod_a:Kicker"])
def test_plugin_by_reference_validates_and_builds(plugin_dir: Path, ref: str) -> None:
    spec = parse_strategy_spec({"strategy": ref, "kick": "soft-forward"}, base_dir=plugin_dir)
    assert spec.name == ref
    cls = spec.strategy_class()
    assert issubclass(cls, Strategy) and cls.__name__ == "Kicker"
    strategy = spec.build(TeamContext())
    action = strategy.decide(None, np.random.default_rng(0))  # type: ignore[arg-type]
    assert action.kick == "soft-forward"
    again = pickle.loads(pickle.dumps(spec))
    assert again.strategy_class() is cls and again.build_params() == spec.build_params()


def test_plugin_parameters_are_checked_against_its_params(plugin_dir: Path) -> None:
    (line,) = errors({"strategy": "kicker_mod_a.py:Kicker", "kik": "x"}, base_dir=plugin_dir)
    assert line.startswith("m.yaml: teams[1].strategy.kik: unknown key, did you mean 'kick'?")
    (line,) = errors({"strategy": "kicker_mod_a.py:Kicker", "kick": 3}, base_dir=plugin_dir)
    assert line.startswith("m.yaml: teams[1].strategy.kick: Input should be a valid string")


@pytest.mark.parametrize(("ref", "message"), [
    ("kicker_mod_a.py:not_a_class", "is a function (not_a_class), not a class"),
    ("kicker_mod_a.py:NotAStrategy", "class NotAStrategy does not subclass "
                                     "gsscli.strategies.Strategy"),
    ("kicker_mod_a.py:Abstract", "class Abstract does not implement decide()"),
    ("kicker_mod_a.py:BadParams", "BadParams.Params must be a pydantic model"),
    ("kicker_mod_a.py:BadDecide", "does not accept (view, rng, *, record=False)"),
    ("kicker_mod_a.py:Nope", "'kicker_mod_a.py' has no attribute 'Nope'"),
    ("nofile.py:X", "no such file"),
    ("broken_mod_a.py:X", "importing", ),
    ("broken_mod_a:X", "importing module 'broken_mod_a' failed: RuntimeError: boom"),
    ("syntax_mod_a.py:X", "SyntaxError"),
    ("no_such_module_zz:X", "no module named 'no_such_module_zz'"),
    ("os:path", "is a module (posixpath), not a class"),
    ("kicker_mod_a.py:", "expected 'module:Class' or 'file.py:Class'"),
])
def test_a_plugin_that_does_not_fit_gets_a_clear_error(plugin_dir: Path, ref: str,
                                                        message: str) -> None:
    with pytest.raises(StrategyError) as info:
        get_strategy(ref, base_dir=plugin_dir)
    (line,) = info.value.lines
    assert message in line and "Traceback" not in line
    (line,) = errors(ref, base_dir=plugin_dir)
    assert line.startswith("m.yaml: teams[1].strategy: ") and message in line


def _fake_distribution(where: Path, entry_points: str) -> None:
    """An installed distribution as importlib.metadata finds it on sys.path."""
    dist = where / "gsscli_fake_plugins-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: gsscli-fake-plugins\n"
                                   "Version: 1.0\n")
    (dist / "entry_points.txt").write_text(f"[gsscli.strategies]\n{entry_points}")


def test_plugin_from_an_entry_point(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "kicker_mod_ep.py").write_text(PLUGIN)
    (tmp_path / "broken_mod_ep.py").write_text("raise ImportError('needs torch')\n")
    _fake_distribution(tmp_path, "kicker = kicker_mod_ep:Kicker\n"
                                 "broken = broken_mod_ep:Kicker\n"
                                 "greedy = kicker_mod_ep:Kicker\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    spec = parse_strategy_spec({"strategy": "kicker", "kick": "back"})
    assert spec.strategy_class().__name__ == "Kicker"
    assert spec.build_params().kick == "back"  # type: ignore[attr-defined]
    with pytest.raises(StrategyError, match=r"strategy 'broken' \(entry point "
                                            r"broken_mod_ep:Kicker of gsscli-fake-plugins\) "
                                            r"failed to load: ImportError: needs torch"):
        get_strategy("broken")
    assert get_strategy("greedy") is GreedyStrategy  # a built-in is never shadowed
    # Listed by `gss strategies`, the broken one with its error.
    listed = {i.name: i for i in available_strategies()}
    assert listed["kicker"].params[0].name == "kick"
    assert "gsscli-fake-plugins" in listed["kicker"].source
    assert listed["broken"].error is not None and "needs torch" in listed["broken"].error
    assert [i.name for i in available_strategies()][:4] == list(BUILTIN)
    result = runner.invoke(app, ["strategies"], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    assert "kicker" in result.stdout and "needs torch" in result.stdout
    # An unknown name now also lists the installed ones.
    with pytest.raises(StrategyError, match="installed: broken, kicker"):
        get_strategy("nope")


# --------------------------------------------------------------------- the README example

def test_readme_plugin_example_is_ten_lines() -> None:
    code = [ln for ln in (EXAMPLES / "plugin_strategy.py").read_text().splitlines()
            if ln.strip()]
    assert len(code) <= 12, code  # ten lines of code, plus its docstring and one import


def test_readme_plugin_example_plays_a_match() -> None:
    cfg = match_config({
        "teams": [{"name": "Plug", "strategy": {"strategy": "plugin_strategy.py:PassForward",
                                                 "kick": "forward"}},
                  {"name": "Greedy", "strategy": "greedy"}],
        "half_length_s": 30, "log": {"frame_interval_s": 0},
    }, base_dir=EXAMPLES)
    result = play_match(cfg, 3)
    assert result.strategies[0] == "plugin_strategy.py:PassForward"
    assert result.stats["Plug"]["kicks"] > 0


def test_gss_match_plays_the_readme_plugin_config() -> None:
    result = runner.invoke(app, ["match", str(EXAMPLES / "plugin_match.yaml"), "--json"])
    assert result.exit_code == 0, result.output


@pytest.mark.parametrize("name", list(BUILTIN))
def test_gss_match_plays_every_builtin(tmp_path: Path, name: str) -> None:
    cfg = tmp_path / "m.yaml"
    cfg.write_text(textwrap.dedent(f"""\
        teams:
          - {{name: A, strategy: {name}}}
          - {{name: B, strategy: {{strategy: mc-priority, n_samples: 16}}}}
        half_length_s: 20
        """))
    result = runner.invoke(app, ["match", str(cfg), "--json"])
    assert result.exit_code == 0, result.output


def test_gss_match_with_a_broken_plugin_is_a_clean_error(tmp_path: Path) -> None:
    (tmp_path / "broken_mod_cli.py").write_text("import nonexistent_dependency_zz\n")
    cfg = tmp_path / "m.yaml"
    cfg.write_text("teams:\n  - {name: A, strategy: broken_mod_cli.py:X}\n"
                   "  - {name: B, strategy: greedy}\n")
    result = runner.invoke(app, ["match", str(cfg)])
    assert result.exit_code == 2, result.output
    assert "teams[0].strategy" in result.stderr and "nonexistent_dependency_zz" in result.stderr
    assert "Traceback" not in result.output


# --------------------------------------------------------------------- gss strategies

def test_gss_strategies_lists_every_builtin_with_its_parameters() -> None:
    result = runner.invoke(app, ["strategies"], env={"COLUMNS": "200"})
    assert result.exit_code == 0, result.output
    for name, cls in BUILTIN.items():
        assert name in result.stdout
        assert cls.description.split()[0] in result.stdout
    for field in MCPriorityParams.model_fields:
        assert field in result.stdout


def test_gss_strategies_json() -> None:
    import json

    result = runner.invoke(app, ["strategies", "--json"])
    assert result.exit_code == 0, result.output
    rows = {r["name"]: r for r in json.loads(result.stdout)}
    assert list(rows)[:4] == list(BUILTIN)
    mc = {p["name"]: p for p in rows["mc-priority"]["params"]}
    assert mc["shoot_threshold"]["default"] == 0.5
    assert mc["shoot_threshold"]["bounds"] == "≥ 0, ≤ 1"
    assert rows["greedy"]["params"] == []
