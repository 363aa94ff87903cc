"""Shared fixtures: default model context and paths of shipped files."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

from gsscli.configs.models import (
    FieldConfig,
    ModelParams,
    RefereeConfig,
    RobotConfig,
    default_kick_table,
)
from gsscli.model.scoring import ModelContext, make_context

# CI runs a fixed set of hypothesis examples (a landing must not depend on luck);
# locally each run draws new ones, and whatever they find becomes an @example.
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")

ROOT = Path(__file__).resolve().parents[1]
SITUATIONS = ROOT / "configs" / "situations"


def pytest_configure(config: pytest.Config) -> None:
    """Build the compiled kernels once, before any test (the first use after an install).

    So that no test's own subprocess is the one that builds them (and prints the note
    about it), whatever the order the tests run in.
    """
    from gsscli.model.native import kernels

    kernels()


@pytest.fixture
def ctx() -> ModelContext:
    return make_context(FieldConfig(), RobotConfig(), ModelParams(), default_kick_table(),
                        referee=RefereeConfig())
