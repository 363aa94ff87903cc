"""Standard JSON on stdout: no ``NaN`` or ``Infinity``, ever.

Python's ``json`` writes non-finite floats as the non-standard tokens ``NaN`` and
``Infinity``, which strict parsers (``jq``, JavaScript, most languages) reject.
Every ``--json`` output goes through :func:`dumps`: a non-finite number — an
undefined quantity, such as the dribble axis of a point no kick reaches — is written
as ``null``, and ``allow_nan=False`` makes any that slipped through an error rather
than bad output.
"""

from __future__ import annotations

import json
from typing import Any

from gsscli.configs.jsonfile import finite

__all__ = ["dumps", "finite"]


def dumps(obj: Any, **kwargs: Any) -> str:
    """``json.dumps`` of ``obj`` as strict, standard JSON (non-finite floats → null)."""
    return json.dumps(finite(obj), allow_nan=False, **kwargs)
