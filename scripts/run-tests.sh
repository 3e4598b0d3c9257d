#!/usr/bin/env bash
# The README's second command: set up, build, and run the whole test suite through ctest.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
irk_install_packages
irk_build
cd "$IRK_BUILD_DIR"
exec ctest --output-on-failure --parallel "$(nproc 2>/dev/null || echo 2)" "$@"
