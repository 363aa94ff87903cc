"""`check_strategy`: every kind of broken plug-in is named, good ones pass."""

from __future__ import annotations

import math
import random
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from pydantic import Field
from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.configs.models import Kick, KickTable
from gsscli.errors import StrategyError
from gsscli.strategies import (
    BUILTIN,
    Action,
    Strategy,
    StrategyParams,
    TeamContext,
    WorldView,
    check_strategy,
)
from gsscli.strategies.check import sample_views

ROOT = Path(__file__).resolve().parents[2]


class Good(Strategy):
    """Kick forward, straight on."""

    def decide(self, view: WorldView, rng: np.random.Generator, *,
               record: bool = False) -> Action:
        turn = float(rng.uniform(-0.1, 0.1))
        return Action((0.0, 0.0), turn, "forward", info={"turn": turn} if record else None)


def _returning(make: Any) -> type[Strategy]:
    """A strategy whose decide returns ``make(view)``."""

    class Returns(Strategy):
        def decide(self, view: WorldView, rng: np.random.Generator, *,
                   record: bool = False) -> Action:
            return make(view)  # type: ignore[no-any-return]

    return Returns


def _fails(cls: Any, *words: str, **kwargs: Any) -> str:
    with pytest.raises(StrategyError) as info:
        check_strategy(cls, **kwargs)
    msg = str(info.value)
    for w in words:
        assert w in msg, msg
    return msg


@pytest.mark.parametrize("name", sorted(BUILTIN))
def test_every_builtin_passes(name: str) -> None:
    assert check_strategy(BUILTIN[name]) is BUILTIN[name]


def test_a_good_plugin_and_the_shipped_example_pass() -> None:
    assert check_strategy(Good) is Good
    from gsscli.strategies.plugins import get_strategy

    example = get_strategy(str(ROOT / "examples" / "plugin_strategy.py") + ":PassForward")
    assert check_strategy(example) is example


def test_holding_the_ball_is_a_valid_action() -> None:
    for kick in (None, ""):
        check_strategy(_returning(lambda v, k=kick: Action((0.0, 0.0), 0.0, k)))


# ---- the class -------------------------------------------------------------------------

def test_not_a_class() -> None:
    def decide(view: Any, rng: Any) -> None: ...

    _fails(decide, "not a class")


def test_not_a_strategy_subclass() -> None:
    class Loose:
        Params = StrategyParams

        def decide(self, view: Any, rng: Any, *, record: bool = False) -> Action: ...

    _fails(Loose, "does not subclass gsscli.strategies.Strategy")


def test_decide_not_implemented() -> None:
    class Empty(Strategy):
        pass

    _fails(Empty, "does not implement decide()")


def test_params_not_a_pydantic_model() -> None:
    class Plain(Good):
        class Params:  # type: ignore[misc]
            kick = "forward"

    _fails(Plain, "Params must be a pydantic model")


def test_decide_with_the_wrong_signature() -> None:
    class OneArg(Strategy):
        def decide(self, view):  # type: ignore[no-untyped-def, override]
            return Action((0.0, 0.0), 0.0, "forward")

    _fails(OneArg, "does not accept (view, rng, *, record=False)")


def test_params_without_defaults_or_with_bad_values() -> None:
    class Needs(Good):
        class Params(StrategyParams):
            power: float = Field(ge=0.0, le=1.0)

    _fails(Needs, "no default for power", "params=")
    assert check_strategy(Needs, params={"power": 0.5}) is Needs
    _fails(Needs, "power", "less than or equal to 1", params={"power": 3.0})


def test_constructor_that_raises() -> None:
    class Fussy(Good):
        def __init__(self, team: TeamContext, params: StrategyParams | None = None) -> None:
            raise RuntimeError("needs a GPU")

    _fails(Fussy, "Fussy(team, params) raised RuntimeError: needs a GPU")


# ---- decide ----------------------------------------------------------------------------

def test_decide_that_raises_on_a_view_names_the_view() -> None:
    # A strategy that assumes every robot is on the field breaks when some are sent off
    # (they keep their rows, marked inactive: issue 15).
    def pass_to_three(v: WorldView) -> Action:
        if not v.all_active:
            raise LookupError("robot 3 is not on the field")
        mate = v.own[3]
        return Action((0.0, 0.0), math.atan2(mate[1], mate[0]), "forward")

    _fails(_returning(pass_to_three), "LookupError", "robots sent off")


def test_decide_that_exits_the_process() -> None:
    def leave(v: WorldView) -> Action:
        raise SystemExit(0)

    _fails(_returning(leave), "decide()", "SystemExit")


@pytest.mark.parametrize(("make", "words"), [
    (lambda v: ((0.0, 0.0), 0.0, "forward"), ["returned tuple", "not a gsscli.strategies.Action"]),
    (lambda v: Action((0.0, 0.0), math.nan, "forward"), ["rotation must be a finite number"]),
    (lambda v: Action((0.0, 0.0), True, "forward"), ["rotation must be a finite number"]),
    (lambda v: Action((0.0, math.inf), 0.0, "forward"), ["displacement must be two finite"]),
    (lambda v: Action((0.0,), 0.0, "forward"), ["displacement must be two finite"]),  # type: ignore[arg-type]
    (lambda v: Action("ab", 0.0, "forward"), ["displacement must be two finite"]),  # type: ignore[arg-type]
    (lambda v: Action((0.0, 0.0), 0.0, "laser"), ["'laser' is not a kick of the team's table",
                                                  "forward"]),
    (lambda v: Action((0.0, 0.0), 0.0, 3), ["Action.kick 3"]),  # type: ignore[arg-type]
    (lambda v: Action((0.0, 0.0), 0.0, "forward", target=(1.0, math.nan)), ["target must be"]),
    (lambda v: Action((0.0, 0.0), 0.0, "forward", info=[1]), ["info must be None or a dict"]),  # type: ignore[arg-type]
])
def test_invalid_actions(make: Any, words: list[str]) -> None:
    _fails(_returning(make), *words)


def test_a_record_that_is_not_plain_json() -> None:
    class Arrays(Good):
        def decide(self, view: WorldView, rng: np.random.Generator, *,
                   record: bool = False) -> Action:
            info = {"own": view.own} if record else None  # an ndarray: not JSON
            return Action((0.0, 0.0), 0.0, "forward", info=info)

    _fails(Arrays, "(record=True)", "plain JSON")

    class NanRecord(Good):
        def decide(self, view: WorldView, rng: np.random.Generator, *,
                   record: bool = False) -> Action:
            return Action((0.0, 0.0), 0.0, "forward", info={"p": math.nan} if record else None)

    _fails(NanRecord, "plain JSON")


def test_decide_that_changes_the_view() -> None:
    def tidy(v: WorldView) -> Action:
        v.opponents[:, 2] = 0.0  # "normalise" headings in place
        return Action((0.0, 0.0), 0.0, "forward")

    _fails(_returning(tidy), "changed the view", "read-only")


@pytest.mark.parametrize("source", ["random", "np.random"])
def test_randomness_not_from_the_rng_is_found(source: str) -> None:
    draw = random.random if source == "random" else np.random.random

    class Noisy(Strategy):
        def decide(self, view: WorldView, rng: np.random.Generator, *,
                   record: bool = False) -> Action:
            return Action((0.0, 0.0), float(draw()), "forward")

    _fails(Noisy, "not deterministic", "rng")


def test_state_that_leaks_between_instances_is_found() -> None:
    calls = [0]

    class Shared(Strategy):
        def decide(self, view: WorldView, rng: np.random.Generator, *,
                   record: bool = False) -> Action:
            calls[0] += 1
            return Action((0.0, 0.0), 0.001 * calls[0], "forward")

    _fails(Shared, "not deterministic")


def test_the_same_seed_gives_the_same_check_and_rng_use_is_fine() -> None:
    # Good draws from rng: two fresh instances with the same seed agree.
    assert check_strategy(Good, seed=7) is Good


def test_kick_names_are_checked_against_the_given_team() -> None:
    from gsscli.strategies.plugins import get_strategy

    example = get_strategy(str(ROOT / "examples" / "plugin_strategy.py") + ":PassForward")
    only_soft = TeamContext(kicks=KickTable(name="soft", kicks=[Kick(
        name="soft", mu_r=0.5, mu_theta_deg=0.0, sigma_r=0.1, sigma_theta_deg=5.0)]))
    _fails(example, "'forward' is not a kick of the team's table (soft", team=only_soft)
    assert check_strategy(example, team=only_soft, params={"kick": "soft"}) is example


def test_sample_views_cover_edges_and_missing_robots() -> None:
    team = TeamContext()
    views = sample_views(team)
    assert len(views) >= 6
    # Every robot keeps its row; sent-off ones are marked inactive (issue 15).
    assert {(len(s.view.own), len(s.view.opponents)) for s in views} == {(4, 4)}
    on = [(4 if s.view.own_active is None else int(s.view.own_active.sum()),
           4 if s.view.opponents_active is None else int(s.view.opponents_active.sum()))
          for s in views]
    assert (4, 4) in on and any(n < 4 for n, _ in on) and any(m < 4 for _, m in on)
    assert any(m == 1 for _, m in on)  # only the opposing goalkeeper left
    hl, hw = team.field.half_length, team.field.half_width
    assert any(abs(s.view.ball[1]) > hw - 0.1 for s in views)      # on a side line
    assert any(s.view.ball[0] > hl - 0.5 for s in views)           # at the attacked end
    assert any(s.view.holder == 0 for s in views)                  # the goalkeeper holds
    assert any(s.view.holder == len(s.view.own) - 1 for s in views)
    for s in views:
        holder = s.view.own[s.view.holder]
        gap = math.dist(holder[:2], s.view.ball)
        assert gap == pytest.approx(team.robot.radius_m + team.field.ball_radius_m)


# ---- gss strategies --check --------------------------------------------------------------

BROKEN = '''
from gsscli.strategies import Action, Strategy


class Laser(Strategy):
    def decide(self, view, rng, *, record=False):
        return Action((0.0, 0.0), 0.0, "laser")
'''


def test_cli_check(tmp_path: Path) -> None:
    runner = CliRunner()
    example = str(ROOT / "examples" / "plugin_strategy.py") + ":PassForward"
    ok = runner.invoke(app, ["strategies", "--check", example, "--check", "gss"])
    assert ok.exit_code == 0, ok.output
    assert ok.output.count("OK  ") == 2 and example in ok.output
    plug = tmp_path / "laser.py"
    plug.write_text(BROKEN)
    bad = runner.invoke(app, ["strategies", "--check", f"{plug}:Laser"])
    assert bad.exit_code == 2, bad.output
    assert "error: " in bad.output and "'laser' is not a kick" in bad.output
    assert "Traceback" not in bad.output
    missing = runner.invoke(app, ["strategies", "--check", f"{plug}:Nope"])
    assert missing.exit_code == 2 and "has no attribute 'Nope'" in missing.output
