# The checks every commit passes (CONTRIBUTING.md): run `pre-commit install` once, or
# `pre-commit run --all-files` by hand. Local hooks: they use the ruff and Python of the
# environment gasviz is installed in, and need no download.
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff (lint)
        entry: ruff check
        language: system
        types: [python]
      - id: ruff-format
        name: ruff (format check)
        entry: ruff format --check
        language: system
        types: [python]
      - id: test-imports
        name: the fast tests import (pytest --collect-only)
        entry: python -m pytest -q --collect-only -m "not slow" -p no:cacheprovider
        language: system
        pass_filenames: false
        types: [python]
