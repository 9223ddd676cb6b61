#!/usr/bin/env bash
# Installs the Debian packages HAMMER needs when they are missing.
# Usage: source scripts/deps.sh; hammer_ensure_packages pkg...
set -euo pipefail

hammer_ensure_packages() {
  local missing=()
  local pkg
  for pkg in "$@"; do
    dpkg -s "$pkg" >/dev/null 2>&1 || missing+=("$pkg")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "Installing missing packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  $sudo apt-get update
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "${missing[@]}"
}

# What building the library, the examples and the tests needs (locales: the
# definitions from which the tests compile a decimal-comma locale).
HAMMER_BUILD_PACKAGES=(g++ cmake ninja-build ccache pkgconf libboost-dev libboost-thread-dev libcli11-dev libgtest-dev libgmock-dev
  nlohmann-json3-dev librsvg2-bin zlib1g-dev locales
  libbenchmark-dev pybind11-dev python3-dev python3-numpy python3-pytest libxgboost-dev
  python3-setuptools python3-wheel python3-venv python3-pip)
# What the live view's tests need (tests/watch): node and npm, for the
# Foxglove client written with @foxglove/ws-protocol (installed from the npm
# registry by the tests), and Chromium, the browser the page is loaded in.
# npm is asked for only where no npm is found: a Node.js of its own
# (NodeSource's) brings npm and conflicts with Debian's npm package.
HAMMER_WATCH_PACKAGES=(nodejs chromium)
hammer_watch_packages() {
  local packages=("${HAMMER_WATCH_PACKAGES[@]}")
  command -v npm >/dev/null 2>&1 || packages+=(npm)
  echo "${packages[@]}"
}
# What the ROS 2 bridge needs: Cyclone DDS (the bridge, idlc), yaml-cpp (ROS 2
# parameter files), Fast DDS (the independent peer of its tests, fastddsgen),
# ament_cmake and catkin_pkg (the checks of the ROS 2 packages as colcon reads them).
HAMMER_ROS2_PACKAGES=(cyclonedds-dev cyclonedds-tools libyaml-cpp-dev libfastrtps-dev libfastcdr-dev fastddsgen
  ament-cmake python3-catkin-pkg)
# What the sanitizer and fuzzing stages need in addition.
HAMMER_CHECK_PACKAGES=(clang libclang-rt-14-dev)
# What the lint stage needs (scripts/lint.sh).
HAMMER_LINT_PACKAGES=(clang-format clang-tidy git)
