#!/usr/bin/env bash
# Runs the test suite (after scripts/setup.sh): lint, then pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
.venv/bin/ruff check python tests scripts bench
.venv/bin/python -m pytest -q tests "$@"
