"""python -m gasviz: the same as the gasviz command."""

from .cli.main import main

main()
