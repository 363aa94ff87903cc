"""A game situation as the model sees it: arrays in the own frame and the team's model."""

from __future__ import annotations

from dataclasses import dataclass

from gsscli.configs.perception import Uncertainty
from gsscli.configs.situation import SituationSpec
from gsscli.model.geometry import FloatArray
from gsscli.model.team import TeamContext

__all__ = ["Situation"]


@dataclass(frozen=True)
class Situation:
    """A resolved situation: arrays in the own frame (m, rad) and the team's configs.

    ball : (2,); own : (n, 3); opponents : (m, 3); holder : index or None.
    ``warnings``: located lines about a doubtful placement (the CLI prints them).
    """

    ball: FloatArray
    own: FloatArray
    opponents: FloatArray
    holder: int | None
    held_s: float
    team: TeamContext
    name: str
    description: str | None = None
    path: str | None = None
    warnings: tuple[str, ...] = ()
    uncertainty: Uncertainty | None = None  # perception noise (gsscli.model.uncertainty)

    @classmethod
    def from_spec(cls, spec: SituationSpec) -> Situation:
        """Build the model's view of a validated situation file."""
        team = TeamContext(field=spec.field, referee=spec.referee, robot=spec.robot,
                           params=spec.params, kicks=spec.kicks, kicks_opp=spec.kicks_opp)
        return cls(ball=spec.ball, own=spec.own, opponents=spec.opponents,
                   holder=spec.holder, held_s=spec.held_s, team=team, name=spec.name,
                   description=spec.description, path=spec.path, warnings=spec.warnings,
                   uncertainty=spec.uncertainty)
