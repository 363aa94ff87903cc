"""What a team knows about the game it plays.

The configs of its side, and the model context (eqs. 3–16) and kick arrays
(eqs. 18–20) derived from them once.
"""

from __future__ import annotations

from dataclasses import dataclass
from dataclasses import field as dc_field
from functools import cached_property

from gsscli.configs.models import (
    FieldConfig,
    KickTable,
    ModelParams,
    RefereeConfig,
    RobotConfig,
    default_kick_table,
)
from gsscli.model.dribble import KickArrays
from gsscli.model.scoring import ModelContext, make_context

__all__ = ["TeamContext"]


@dataclass(frozen=True)
class TeamContext:
    """What a team knows about the game it plays: configs of its own side.

    ``kicks`` is the team's own table, ``kicks_opp`` the opponents' (used by the
    GSS model for the rival's chances; defaults to ``kicks``).
    """

    field: FieldConfig = dc_field(default_factory=FieldConfig)
    referee: RefereeConfig = dc_field(default_factory=RefereeConfig)
    robot: RobotConfig = dc_field(default_factory=RobotConfig)
    params: ModelParams = dc_field(default_factory=ModelParams)
    kicks: KickTable = dc_field(default_factory=lambda: _default_kicks())
    kicks_opp: KickTable | None = None

    @cached_property
    def model(self) -> ModelContext:
        """The model context (eqs. 3–16) of this side, built once."""
        return make_context(
            self.field, self.robot, self.params, self.kicks, self.kicks_opp, self.referee
        )

    @cached_property
    def kick_arrays(self) -> KickArrays:
        """The own kick table as arrays (eqs. 18–20), built once."""
        return KickArrays.from_table(self.kicks)


def _default_kicks() -> KickTable:
    return default_kick_table()
