#!/usr/bin/env bash
# Installs the Debian packages irk needs that are missing, then configures and builds irk in Release.
# Sourced by scripts/run-default.sh and scripts/run-tests.sh; safe to run again (it only does what is missing).
set -euo pipefail

IRK_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
IRK_BUILD_DIR="${IRK_BUILD_DIR:-$IRK_ROOT/build}"
IRK_SAN_BUILD_DIR="${IRK_SAN_BUILD_DIR:-$IRK_ROOT/build-san}"

# One package a line; README.md's dependency table says what each does for us.
IRK_PACKAGES=(
  cmake g++ make pkg-config
  libeigen3-dev
  liburdfdom-dev
  libyaml-cpp-dev
  libcli11-dev
  nlohmann-json3-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  liborocos-kdl-dev
  libfcl-dev libccd-dev
  liboctomap-dev
  libassimp-dev
  liblzf-dev
  libqhull-dev
  libtinyxml2-dev
  libcairo2-dev fonts-dejavu-core
  libceres-dev
  libmujoco-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
  python3-distributed
  clang libclang-rt-14-dev llvm
)
# Packages wanted for their command, whichever package brings it (Node.js from elsewhere brings its own
# npm, which conflicts with Debian's): command:package.
IRK_COMMAND_PACKAGES=(node:nodejs npm:npm)
# Only the tests need these: the browser the viewer's tests drive.
IRK_TEST_PACKAGES=(chromium)

# Prints the missing packages; with "tests", also those the tests need.
irk_missing_packages() {
  local pkg entry packages=("${IRK_PACKAGES[@]}")
  [ "${1:-}" = tests ] && packages+=("${IRK_TEST_PACKAGES[@]}")
  for pkg in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      echo "$pkg"
    fi
  done
  for entry in "${IRK_COMMAND_PACKAGES[@]}"; do
    command -v "${entry%%:*}" >/dev/null || echo "${entry#*:}"
  done
}

# Installs what is missing: the Debian packages (with "tests", also the tests' ones), then the
# viewer's npm packages exactly as viewer/package-lock.json pins them.
irk_install_packages() {
  irk_install_debian_packages "$@"
  irk_install_npm_packages
}

irk_install_npm_packages() {
  local stamp="$IRK_ROOT/viewer/node_modules/.irk-lock" want
  want=$(sha256sum "$IRK_ROOT/viewer/package-lock.json" | cut -d' ' -f1)
  [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ] && return 0
  echo "setup: installing the viewer's npm packages (npm ci, from viewer/package-lock.json)"
  (cd "$IRK_ROOT/viewer" && npm ci --no-audit --no-fund --loglevel=error)
  echo "$want" >"$stamp"
}

irk_install_debian_packages() {
  local missing
  missing=$(irk_missing_packages "$@")
  [ -z "$missing" ] && return 0
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: need root or sudo to install: $missing" >&2; exit 1; }
    sudo="sudo"
  fi
  echo "setup: installing missing Debian packages:" $missing
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  # shellcheck disable=SC2086
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $missing
}

irk_build() {
  local jobs
  jobs=$(nproc 2>/dev/null || echo 2)
  cmake -S "$IRK_ROOT" -B "$IRK_BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  cmake --build "$IRK_BUILD_DIR" --parallel "$jobs"
}

# The sanitizer build: clang with AddressSanitizer + UndefinedBehaviorSanitizer and the libFuzzer
# targets; only what the "sanitized" tests need (libirk's and geometry's tests, the fuzz targets).
irk_build_sanitized() {
  local jobs targets
  jobs=$(nproc 2>/dev/null || echo 2)
  cmake -S "$IRK_ROOT" -B "$IRK_SAN_BUILD_DIR" -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DIRK_FUZZ=ON -DIRK_BUILD_BENCHMARKS=OFF -DIRK_INSTALL=OFF "$@" >/dev/null
  targets="rotation_test model_test kinematics_test qp_test otmm_test vpcm_test task_test limits_test
           controller_test sim_test paper_examples_test point_cloud_test proximity_test
           closest_points_test voxel_index_test fcl_bridge_test proximity_witness_test link_mesh_test
           fuzz_urdf fuzz_point_cloud fuzz_mesh fuzz_scenario fuzz_qp fuzz_controller"
  # shellcheck disable=SC2086
  cmake --build "$IRK_SAN_BUILD_DIR" --parallel "$jobs" --target $targets
}
