#!/usr/bin/env bash
# Create (once) a Python venv with scripts/requirements.txt; quick when it is up to date.
# Usage: scripts/setup-venv.sh VENV_DIR   (e.g. build/venv)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
venv=${1:?usage: setup-venv.sh VENV_DIR}
req="$here/requirements.txt"
stamp="$venv/.requirements.stamp"
if [[ -x "$venv/bin/python" && -f "$stamp" ]] && cmp -s "$req" "$stamp"; then
  exit 0
fi
# Serialise concurrent callers (ctest -j) on one lock file.
mkdir -p "$(dirname "$venv")"
exec 9>"$venv.lock"
flock 9
if [[ -x "$venv/bin/python" && -f "$stamp" ]] && cmp -s "$req" "$stamp"; then
  exit 0
fi
python3 -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$req"
cp "$req" "$stamp"
