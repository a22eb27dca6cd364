#!/usr/bin/env bash
# coco_record.sh: the stack's recorder. lcm-logger with a bound on the files it leaves behind,
# whatever its restarts (docs/reliability.md, "Chaos").
#
#   coco_record.sh [--keep N] [--split-mb MB] FILE [lcm-logger options...]
#
# lcm-logger alone does not bound a recording that is restarted: it counts --split-mb per
# process and, with --rotate, reopens FILE.0 and appends to it, so a logger killed every
# minute never splits and FILE.0 grows without end (measured: 132 MB past a 4 x 32 MB bound,
# which filled the robot's state disk). This wrapper starts every run in a file of its own:
#
#   without --split-mb: the recording is FILE (what lcm-logplayer and coco_replay_check read);
#     the previous runs are moved to FILE.1 (the last one), FILE.2, ... FILE.N; older ones
#     are deleted. At most N + 1 files.
#   with --split-mb MB: lcm-logger --rotate N --split-mb MB FILE (it writes FILE.0 and moves
#     it to FILE.1 ... when it passes MB); at each start FILE.0 .. FILE.N-2 are moved up one
#     first, so a restarted logger starts a new FILE.0 too. At most N files of about MB each.
#
# N defaults to 4. Renames need no free space, so a full disk does not stop the shift;
# lcm-logger itself then exits (code 1) until there is room, and the supervisor restarts it.
# Exit codes: lcm-logger's; 2 for bad usage.
set -euo pipefail

usage() {
  echo "usage: coco_record.sh [--keep N] [--split-mb MB] FILE [lcm-logger options...]" >&2
  exit 2
}
keep=4
split=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --keep) [[ $# -ge 2 ]] || usage; keep="$2"; shift 2 ;;
    --split-mb) [[ $# -ge 2 ]] || usage; split="$2"; shift 2 ;;
    -h|--help) sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "coco_record.sh: unknown option '$1' before FILE" >&2; usage ;;
    *) break ;;
  esac
done
[[ $# -ge 1 ]] || usage
file="$1"; shift
if ! [[ "$keep" =~ ^[0-9]+$ ]] || [[ "$keep" -lt 1 ]]; then
  echo "coco_record.sh: --keep: '$keep' is not a whole number >= 1" >&2; exit 2
fi
if [[ -n "$split" ]] && ! [[ "$split" =~ ^[0-9]+([.][0-9]+)?$ ]]; then
  echo "coco_record.sh: --split-mb: '$split' is not a positive number of MB" >&2; exit 2
fi
mkdir -p "$(dirname "$file")"

# shift_up FIRST LAST: FILE.LAST is deleted, FILE.i moves to FILE.i+1 for i = LAST-1 .. FIRST.
shift_up() {
  local first="$1" last="$2" i
  rm -f "$file.$last"
  for ((i = last - 1; i >= first; i--)); do
    if [[ -e "$file.$i" ]]; then mv -f "$file.$i" "$file.$((i + 1))"; fi
  done
}

if [[ -z "$split" ]]; then
  shift_up 1 "$keep"
  if [[ -e "$file" ]]; then mv -f "$file" "$file.1"; fi
  exec lcm-logger "$@" "$file"
fi
if [[ "$keep" -ge 2 ]]; then shift_up 0 "$((keep - 1))"; else rm -f "$file.0"; fi
exec lcm-logger --rotate "$keep" --split-mb "$split" "$@" "$file"
