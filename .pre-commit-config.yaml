# pre-commit (https://pre-commit.com): `pip install pre-commit && pre-commit install`, then
# every commit runs the lint the suite runs (tests/test_lint.py), with the ruff of the
# environment (a local hook: no download).
repos:
  - repo: local
    hooks:
      - id: ruff
        name: ruff (pyflakes rules, as pyproject.toml's [tool.ruff.lint])
        entry: python -m ruff check
        language: system
        types: [python]
