#!/usr/bin/env bash
# format.sh: the tree's C++ style (.clang-format at the root, Google's at 100 columns).
#
#   scripts/format.sh            reformat every tracked C++ file in place
#   scripts/format.sh --check    list the files that differ from the style and exit 1 (CI)
#   scripts/format.sh FILE...    reformat only these (or --check FILE...)
#
# Needs clang-format (Debian package clang-format, installed by scripts/setup.sh). Exit codes:
# 0 clean (or reformatted), 1 files differ (--check), 2 clang-format missing or bad usage.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
check=0
if [[ "${1:-}" == "--check" ]]; then check=1; shift; fi
if [[ "${1:-}" == -* ]]; then echo "format.sh: unknown option '$1'" >&2; exit 2; fi
if ! command -v clang-format >/dev/null; then
  echo "format.sh: clang-format not found (apt-get install clang-format, or scripts/setup.sh)" >&2
  exit 2
fi
if [[ $# -gt 0 ]]; then files=("$@")
else mapfile -t files < <(git ls-files '*.cpp' '*.h' '*.hpp' | grep -v '^tests/fuzz/corpus/'); fi
if [[ $check -eq 0 ]]; then
  clang-format -i "${files[@]}"
  echo "format.sh: ${#files[@]} file(s) formatted" >&2
  exit 0
fi
bad=()
for f in "${files[@]}"; do
  clang-format --dry-run -Werror "$f" >/dev/null 2>&1 || bad+=("$f")
done
if [[ ${#bad[@]} -gt 0 ]]; then
  printf '%s\n' "${bad[@]}"
  echo "format.sh: ${#bad[@]} of ${#files[@]} file(s) differ from .clang-format; run scripts/format.sh FILE... (clang-format --dry-run FILE shows where)" >&2
  exit 1
fi
echo "format.sh: ${#files[@]} file(s) match .clang-format" >&2
