#!/usr/bin/env bash
# The Python venv of the monitoring tools: scripts/setup-venv.sh's venv (cantools) plus the
# packages of the given requirement files (default: tools/plots/requirements.txt).
# Quick when up to date; safe to run concurrently (ctest -j).
# Usage: tools/plots/setup-venv.sh VENV_DIR [REQUIREMENTS...]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
venv=${1:?usage: setup-venv.sh VENV_DIR [REQUIREMENTS...]}
shift
reqs=("$@")
[[ ${#reqs[@]} -gt 0 ]] || reqs=("$here/requirements.txt")
"$here/../../scripts/setup-venv.sh" "$venv"
up_to_date() {
  local stamp="$venv/.$(basename "$1").stamp"
  [[ -x "$venv/bin/python" && -f "$stamp" ]] && cmp -s "$1" "$stamp"
}
for req in "${reqs[@]}"; do
  up_to_date "$req" && continue
  exec 9>"$venv.lock"
  flock 9
  if ! up_to_date "$req"; then
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check -r "$req"
    cp "$req" "$venv/.$(basename "$req").stamp"
  fi
  flock -u 9
done
