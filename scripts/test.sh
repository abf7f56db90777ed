#!/usr/bin/env bash
# Run ialp's test suite (installs what is missing first; fast when everything is there).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/install.sh --quiet
VENV="${IALP_VENV:-.venv}"
"$VENV/bin/ruff" check src tests
"$VENV/bin/ruff" format --check src tests
set +e
"$VENV/bin/python" -m pytest "$@"
rc=$?
set -e
if [[ $rc -eq 5 ]]; then
  echo "no tests were collected" >&2
  exit 1
fi
exit $rc
