#!/usr/bin/env bash
# Extra CI checks (called by .ci/run): the libFuzzer harnesses of tests/fuzz/, built with clang
# and ASan + UBSan, each run for FUZZ_SECONDS (default 60) on its committed seed corpus; fails
# on any crash, leak or sanitizer report (docs/reliability.md).
set -euo pipefail
cd "$(dirname "$0")/.."
tests/fuzz/run.sh "${FUZZ_SECONDS:-60}" "${FUZZ_BUILD:-build-fuzz}"
