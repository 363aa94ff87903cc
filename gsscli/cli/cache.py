"""`gss cache show` and `gss cache clean`: the compiled code gsscli keeps on disk."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated, Any

import typer

from gsscli.cli import jsonout
from gsscli.cli.edge import command, echo, guarded

if TYPE_CHECKING:
    from gsscli.api.caches import CacheEntry

_SHOW_EXAMPLE = "Examples:\n\n  gss cache show\n\n  gss cache show --json"
_CLEAN_EXAMPLE = (
    "Examples:\n\n  gss cache clean --dry-run\n\n  gss cache clean\n\n"
    "  gss cache clean --all      # this version's builds too (rebuilt on next use)"
)


def _mb(size: int) -> str:
    return f"{size / 1e6:.1f} MB"


def _entry_dict(e: CacheEntry) -> dict[str, Any]:
    return {"cache": e.cache, "name": e.name, "paths": [str(p) for p in e.paths],
            "bytes": e.size, "current": e.current, "note": e.note}


def _table(title: str, rows: list[CacheEntry]) -> None:
    from rich.console import Console
    from rich.table import Table
    from rich.text import Text

    t = Table(title=Text(title, style="bold"), title_justify="left")
    for col in ("build", "size", "kept", "what"):
        t.add_column(col, justify="right" if col == "size" else "left", no_wrap=col == "build")
    for e in rows:
        t.add_row(Text(e.name), _mb(e.size), "yes" if e.current else "no", Text(e.note))
    Console().print(t)


@command("show", epilog=_SHOW_EXAMPLE)
@guarded
def show(
    json_out: Annotated[bool, typer.Option("--json", help="Print JSON instead of a table.")]
        = False,
) -> None:
    """List the compiled builds on disk: this version's, and those `gss cache clean` removes."""
    from gsscli.api.caches import cache_roots, entries

    found = entries()
    roots = cache_roots()
    stale = [e for e in found if not e.current]
    if json_out:
        echo(jsonout.dumps({
            "folders": {k: str(v) for k, v in roots.items()},
            "entries": [_entry_dict(e) for e in found],
            "bytes": sum(e.size for e in found),
            "removable_bytes": sum(e.size for e in stale)}, indent=2))
        return
    if not found:
        for cache, root in roots.items():
            echo(f"{cache}: {root}")
        echo("no compiled builds yet (they are made on first use)")
        return
    for cache, root in roots.items():
        _table(f"{cache}: {root}", [e for e in found if e.cache == cache])
    echo(f"{len(found)} builds, {_mb(sum(e.size for e in found))}; "
         f"`gss cache clean` would remove {len(stale)} ({_mb(sum(e.size for e in stale))})")


@command("clean", epilog=_CLEAN_EXAMPLE)
@guarded
def clean(
    everything: Annotated[bool, typer.Option(
        "--all", help="Remove this version's builds too; they are made again on next use "
                      "(the kernels in 10–40 s, the simulator in about 15 s).")]
        = False,
    dry_run: Annotated[bool, typer.Option(
        "--dry-run", "-n", help="List what would be removed, and remove nothing.")] = False,
    json_out: Annotated[bool, typer.Option("--json", help="Print JSON instead of text.")]
        = False,
) -> None:
    """Remove the compiled builds of other versions (kept: this version's, unless --all)."""
    from gsscli.api.caches import clean as remove

    gone = remove(everything=everything, dry_run=dry_run)
    freed = sum(e.size for e in gone)
    if json_out:
        echo(jsonout.dumps({"dry_run": dry_run, "removed": [_entry_dict(e) for e in gone],
                            "bytes": freed}, indent=2))
        return
    verb = "would remove" if dry_run else "removed"
    for e in gone:
        echo(f"{verb} {e.cache} {e.name} ({_mb(e.size)}, {e.note})")
    echo(f"{verb} {len(gone)} builds, {_mb(freed)}" if gone else "nothing to remove")
