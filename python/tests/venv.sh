#!/usr/bin/env bash
# The Python suite's virtual environment: target/python-venv (made if missing) with maturin,
# pytest, numpy and python-control from the registry (PyPI). Idempotent; `.ci/run` calls it
# before the tests, and python/tests/run.sh calls it again (a no-op when all is installed).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
venv="$root/target/python-venv"
python="${PYTHON:-python3}"
if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import maturin, pytest, numpy, control" 2>/dev/null; then
    "$venv/bin/pip" install --quiet "maturin>=1.9,<2" pytest numpy control
fi
