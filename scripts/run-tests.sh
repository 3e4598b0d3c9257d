#!/usr/bin/env bash
# The README's second command: set up, build, and run the whole test suite through ctest; then
# build libirk, geometry and the fuzz targets with clang + ASan + UBSan and run their tests and a
# short run of every fuzz target (labels "core" and "fuzz"). IRK_SKIP_SANITIZED=1 skips the second part.
# Extra arguments go to the first ctest.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
irk_install_packages tests
irk_build
jobs=$(nproc 2>/dev/null || echo 2)
(cd "$IRK_BUILD_DIR" && ctest --output-on-failure --parallel "$jobs" "$@")
if [ "${IRK_SKIP_SANITIZED:-0}" = 1 ]; then
  echo "run-tests: IRK_SKIP_SANITIZED=1: the sanitizer build and the fuzz runs are skipped"
  exit 0
fi
irk_build_sanitized
cd "$IRK_SAN_BUILD_DIR"
exec ctest --output-on-failure --parallel "$jobs" -L "^(core|fuzz)$"
