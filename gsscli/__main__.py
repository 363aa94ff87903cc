"""``python -m gsscli`` runs the ``gss`` command line."""

from gsscli.cli import main

main()
