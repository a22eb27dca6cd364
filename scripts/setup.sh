#!/usr/bin/env bash
# One-command set-up: Debian packages, the offline model servers in .venv/, and the build.
# Idempotent: every step checks what is already there and skips it.
#
#   scripts/setup.sh                 # everything
#   COCO_SKIP_APT=1 scripts/setup.sh # no apt (packages already installed by hand)
#   COCO_SKIP_LLM=1 scripts/setup.sh # no model servers (tests labelled llm then skip)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
JOBS="${COCO_JOBS:-2}"
cd "$ROOT"
# ccache keys relative to the checkout, so every clone of the repository shares one cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$ROOT}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-true}"

step() { printf '\n==> [setup] %s\n' "$*"; }
fail() { printf '\n!!! [setup] step failed: %s\n' "$*" >&2; exit 1; }
run_step() {  # run_step "description" command...: runs it, prints how long it took
  local what="$1" t0=$SECONDS; shift
  step "$what"
  "$@" || fail "$what"
  printf '==> [setup] done in %d s: %s\n' $(( SECONDS - t0 )) "$what"
}

# 1. Debian packages -----------------------------------------------------------------------
apt_missing() {
  local pkgs=() p
  while read -r p; do
    p="${p%%#*}"; p="$(echo "$p" | tr -d '[:space:]')"
    [ -n "$p" ] && pkgs+=("$p")
  done < "$ROOT/scripts/apt-packages.txt"
  for p in "${pkgs[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || echo "$p"
  done
}
if [ "${COCO_SKIP_APT:-0}" != 1 ]; then
  step "checking Debian packages (scripts/apt-packages.txt)"
  missing="$(apt_missing | tr '\n' ' ')"
  if [ -n "${missing// /}" ]; then
    SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
    run_step "apt-get update" $SUDO apt-get update
    # shellcheck disable=SC2086
    run_step "apt-get install $missing" env DEBIAN_FRONTEND=noninteractive \
      $SUDO apt-get install -y --no-install-recommends $missing
  else
    echo "all Debian packages present"
  fi
fi

# 2. Offline model servers (.venv) ---------------------------------------------------------
if [ "${COCO_SKIP_LLM:-0}" != 1 ] && [ -x "$ROOT/scripts/setup-llm.sh" ]; then
  run_step "offline model servers (scripts/setup-llm.sh)" "$ROOT/scripts/setup-llm.sh"
elif [ ! -d "$ROOT/.venv" ]; then
  run_step "python virtual environment .venv" /usr/bin/python3 -m venv "$ROOT/.venv"
fi

# 2b. Plotting (matplotlib in .venv, from PyPI): the figures of docs/ (scripts/plots/) ------
MPL_VERSION=3.11.2
if ! "$ROOT/.venv/bin/python" -c "import matplotlib, sys; sys.exit(matplotlib.__version__ != '$MPL_VERSION')" 2>/dev/null; then
  run_step "matplotlib $MPL_VERSION into .venv" "$ROOT/.venv/bin/python" -m pip \
    --disable-pip-version-check install "matplotlib==$MPL_VERSION"
fi

# 2c. The planner's anchor (bench/planner_anchor/): Fast Downward (its binary ships inside the
# PyPI package up-fast-downward) and unified-planning's plan validator, into .venv --------
UP_FD_VERSION=1.0.0 UP_VERSION=1.3.0
if ! "$ROOT/.venv/bin/python" -c "
import sys, importlib.metadata as m
sys.exit(m.version('up_fast_downward') != '$UP_FD_VERSION' or m.version('unified_planning') != '$UP_VERSION')" 2>/dev/null; then
  run_step "Fast Downward (up-fast-downward $UP_FD_VERSION) and unified-planning $UP_VERSION into .venv" \
    "$ROOT/.venv/bin/python" -m pip --disable-pip-version-check install \
    "up-fast-downward==$UP_FD_VERSION" "unified-planning==$UP_VERSION"
fi

# 3. Build ---------------------------------------------------------------------------------
if [ ! -f "$BUILD/build.ninja" ]; then
  run_step "cmake configure into $BUILD" cmake -S "$ROOT" -B "$BUILD" -G Ninja \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
# The runtime only (every node and tool, target coco_runtime): the test command
# (scripts/test.sh) builds the test executables, so a newcomer's first demo waits for
# about 60 % of the compile units, not all of them (docs/benchmarks.md, issue 27).
# COCO_BUILD_ALL=1 builds everything here.
if [ "${COCO_BUILD_ALL:-0}" = 1 ]; then
  run_step "build everything (ninja -j$JOBS) into $BUILD" cmake --build "$BUILD" -- -j"$JOBS"
else
  run_step "build the runtime (ninja -j$JOBS coco_runtime) into $BUILD/bin" \
    cmake --build "$BUILD" --target coco_runtime -- -j"$JOBS"
fi
step "all done in $SECONDS s; binaries in $BUILD/bin"
