"""python -m gasviz: the same as the gasviz command."""

from .cli import main

main()
