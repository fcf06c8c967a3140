"""python -m gasviz: the same as the gasviz command."""

from .main import main

main()
