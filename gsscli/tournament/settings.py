"""How a tournament runs and what it keeps: the ``executor:`` and ``log:`` blocks.

Neither changes what is played: both are left out of the config hash.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from gsscli.configs.located import LocatedError
from gsscli.configs.models import Strict

__all__ = ["Executor", "TournamentLog"]


class Executor(Strict):
    """Where the matches run.

    ``local`` (this machine's processes, the default) or ``dask`` — a Dask scheduler
    at ``address`` (``tcp://host:8786``; docs/scale-out.md), or without one a
    ``distributed.LocalCluster`` of ``workers`` processes.
    """

    kind: Literal["local", "dask"] = "local"
    address: Annotated[str, Field(min_length=1, max_length=1024,
                                  pattern=r"^([a-z][a-z0-9+]*://)?[^\s/]+(:[0-9]+)?/?$")
                       ] | None = Field(None, description="the Dask scheduler (kind: dask)")

    @model_validator(mode="after")
    def _address_needs_dask(self) -> Executor:
        if self.address is not None and self.kind != "dask":
            raise LocatedError("`address` is a Dask scheduler's; it needs `kind: dask`",
                               ("address",))
        return self



class TournamentLog(Strict):
    """Which match logs a tournament keeps (``log:``); nothing by default.

    Logs go to ``<out>/logs/pairing<P>-match<M>.jsonl``, each written aside and renamed
    when its match ends, so a kept log is always a whole match. Logging changes no
    result.
    """

    events: bool = Field(False, description="keep each match's event log with frames "
                         "(JSON Lines, as `gss match --log` writes), for "
                         "`gss replay FOLDER --match N` and gsscli.api.load_log")
    decisions: bool = Field(False, description="keep each match's log with every kick's "
                            "decision data (as `gss match --decisions`): the data of "
                            "`gss calibrate` and `gss fit-model`; without `events` the "
                            "log has no frames")

    def wanted(self) -> bool:
        """Tell whether any log is kept."""
        return self.events or self.decisions
