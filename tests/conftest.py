"""Shared fixtures: default model context and paths of shipped files."""

from __future__ import annotations

from pathlib import Path

import pytest

from gsscli.configs.models import (
    FieldConfig,
    ModelParams,
    RefereeConfig,
    RobotConfig,
    default_kick_table,
)
from gsscli.model.scoring import ModelContext, make_context

ROOT = Path(__file__).resolve().parents[1]
SITUATIONS = ROOT / "configs" / "situations"


@pytest.fixture
def ctx() -> ModelContext:
    return make_context(FieldConfig(), RobotConfig(), ModelParams(), default_kick_table(),
                        referee=RefereeConfig())
