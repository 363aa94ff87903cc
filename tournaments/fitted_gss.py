"""The GSS strategy with its own model constants (a plug-in for fitted-vs-paper.yaml).

A match shares one ``model:`` between both teams, so a team that plays with other
constants sets them here: ``nu1_hz``, ``nu2_hz`` and ``tau_s`` replace the match's
values for this team only (the values of ``configs/fitted_model.yaml``).
"""

from __future__ import annotations

import dataclasses
from typing import Annotated

from pydantic import Field

from gsscli.model.team import TeamContext
from gsscli.strategies.base import StrategyParams
from gsscli.strategies.gss import GSSParams, GSSStrategy


class FittedParams(GSSParams):
    nu1_hz: Annotated[float, Field(gt=0, le=100)] | None = None
    nu2_hz: Annotated[float, Field(ge=0, le=100)] | None = None
    tau_s: Annotated[float, Field(gt=0, le=3600)] | None = None


class FittedGSS(GSSStrategy):
    name = "fitted-gss"
    description = "The GSS decision map with the team's own ν1, ν2, τ"
    Params = FittedParams

    def __init__(self, team: TeamContext, params: StrategyParams | None = None) -> None:
        p = params if isinstance(params, FittedParams) else FittedParams()
        own = {k: v for k, v in (("nu1_hz", p.nu1_hz), ("nu2_hz", p.nu2_hz),
                                 ("tau_s", p.tau_s)) if v is not None}
        team = dataclasses.replace(team, params=team.params.model_copy(update=own))
        super().__init__(team, p)
