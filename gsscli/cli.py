"""Placeholder replaced by the real CLI below."""


def main() -> None:
    raise SystemExit(0)
