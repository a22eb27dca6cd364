#!/usr/bin/env bash
# A new Debian 12 machine in a folder, to measure and check the README's first command as a
# newcomer meets it: builds a minimal bookworm root with mmdebstrap (nothing of this project
# installed, empty apt, pip and compiler caches), clones this repository into it and runs
# `scripts/setup.sh && scripts/demo.sh` in a chroot; with --tests also `scripts/test.sh`.
# A step that only works here because this machine has something installed fails there.
#
#   scripts/fresh_machine.sh [--root DIR] [--rev REV] [--tests] [--keep] [--jobs N]
#   scripts/fresh_machine.sh --deb FILE [--root DIR] [--keep] [--jobs N]
#
#   --root DIR  where the new machine lives (default /var/tmp/coco-fresh; wiped first)
#   --rev REV   what to clone (default HEAD of this checkout; commit it first)
#   --tests     also run scripts/test.sh (-L unit only with --tests=unit)
#   --keep      keep DIR afterwards (a rerun of setup.sh inside then shows the idempotent path)
#   --deb FILE  the robot's computer instead of a newcomer's: no clone, no build; `apt-get
#               install ./FILE` (the package's own Depends and Recommends from the registry),
#               then as an unprivileged user `robot` the installed setup-llm.sh (the offline
#               model into ~/.local/share/coco/venv), the installed hsr_lcm.yaml --check and
#               the installed coco-launch sim.yaml --isolated, which must end
#               `episode: success=1` with nothing written under /opt/coco (issue 35).
#
# stdout: one line per step, `step<TAB>seconds<TAB>result`, then `total`; logs: DIR/logs/.
# Needs root (mmdebstrap, chroot, bind mounts) and Debian's mmdebstrap package. What a new
# machine of this kind has before any project step is copied in, not installed: the DNS
# resolver, the CA certificates and pip's registry settings. ../shared (the Housekeep
# annotations, never copied into the repository) is bind-mounted read-only beside the clone,
# so that the relative paths in config/coco.yaml resolve as on the development machines.
set -euo pipefail
SRC="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ROOTFS=/var/tmp/coco-fresh
REV=HEAD
TESTS=""
KEEP=0
JOBS=2
DEB=""
while [ $# -gt 0 ]; do
  case "$1" in
    --root) ROOTFS="$2"; shift 2 ;;
    --rev) REV="$2"; shift 2 ;;
    --tests) TESTS=all; shift ;;
    --tests=unit) TESTS=unit; shift ;;
    --keep) KEEP=1; shift ;;
    --jobs) JOBS="$2"; shift 2 ;;
    --deb) DEB="$(realpath "$2")"; shift 2 ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) echo "fresh_machine.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
log() { echo "fresh_machine: $*" >&2; }
die() { log "error: $*"; exit 2; }
[ "$(id -u)" = 0 ] || die "needs root (mmdebstrap, chroot and bind mounts)"
command -v mmdebstrap >/dev/null || die "mmdebstrap missing: apt-get install mmdebstrap"
[ -z "$DEB" ] || [ -f "$DEB" ] || die "--deb: no file '$DEB' (cd build && cpack -G DEB)"
[[ "$JOBS" =~ ^[1-9][0-9]*$ ]] || die "--jobs must be a positive integer, not '$JOBS'"
COMMIT="$(git -C "$SRC" rev-parse --verify "$REV^{commit}")" || die "--rev: no commit '$REV' in $SRC"
SHARED="$(cd "$SRC/.." && pwd)/shared"
[ -d "$SHARED" ] || die "no $SHARED (the read-only inputs beside the checkout)"
case "$ROOTFS" in /|/usr|/var|/tmp|/work|"") die "--root '$ROOTFS' is not a folder to wipe" ;; esac
NAME="$(basename "$SRC")"
REPO_IN="/work/$NAME"  # as on the development machines: /work/<checkout> beside /work/shared
LOGS="$ROOTFS.logs"

MOUNTS=()
in_root_pids() {  # the processes running inside the new machine
  local p
  for p in /proc/[0-9]*; do
    if [ "$(readlink "$p/root" 2>/dev/null)" = "$ROOTFS" ]; then echo "${p#/proc/}"; fi
  done
}
cleanup() {
  set +e  # unmount everything, whatever fails on the way
  local m pids
  pids="$(in_root_pids)"
  # shellcheck disable=SC2086
  [ -z "$pids" ] || { log "stopping what still runs inside: $(echo $pids | wc -w) processes"; kill -9 $pids 2>/dev/null || true; sleep 0.5; }
  for ((i = ${#MOUNTS[@]} - 1; i >= 0; i--)); do
    m="${MOUNTS[i]}"
    umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || log "could not unmount $m"
  done
  MOUNTS=()
  if [ "$KEEP" != 1 ] && [ -d "$ROOTFS" ]; then rm -rf --one-file-system "$ROOTFS"; fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM  # so that the EXIT trap unmounts on Ctrl-C and kill too
bind() {  # bind SRC DST [ro]
  mkdir -p "$2"
  mount --bind "$1" "$2"
  MOUNTS+=("$2")
  if [ "${3:-}" = ro ]; then mount -o remount,bind,ro "$2"; fi
}

T_ALL=$SECONDS
row() { printf '%s\t%s\t%s\n' "$1" "$2" "$3"; }
timed() {  # timed NAME LOGFILE command...: one stdout row; the command's output to LOGFILE
  local name="$1" logf="$2" t0=$SECONDS rc=0; shift 2
  log "$name (log: $logf)"
  # In the background: `wait` returns on Ctrl-C / kill, so the EXIT trap can clean up.
  "$@" >"$logf" 2>&1 &
  wait $! || rc=$?
  if [ $rc = 0 ]; then row "$name" $(( SECONDS - t0 )) ok; else row "$name" $(( SECONDS - t0 )) "failed (exit $rc)"; fi
  return $rc
}
fail_tail() { log "step failed; last lines of $1:"; tail -n 25 "$1" >&2; exit 1; }

rm -rf --one-file-system "$ROOTFS" "$LOGS"
mkdir -p "$LOGS"
# 1. The machine (not part of a newcomer's time): Debian 12 minbase, plus git (the newcomer
#    cloned the repository) and ca-certificates. apt's settings of this machine kind go in.
APT_OPTS=()
for f in /etc/apt/apt.conf.d/99artifact-registry; do
  [ -f "$f" ] && APT_OPTS+=(--aptopt="$f")
done
timed machine "$LOGS/mmdebstrap.log" mmdebstrap --variant=minbase --include=git,ca-certificates \
  "${APT_OPTS[@]}" bookworm "$ROOTFS" \
  "deb http://deb.debian.org/debian bookworm main" \
  "deb http://deb.debian.org/debian bookworm-updates main" \
  "deb http://deb.debian.org/debian-security bookworm-security main" || fail_tail "$LOGS/mmdebstrap.log"
cp /etc/resolv.conf "$ROOTFS/etc/resolv.conf"
if [ -d /usr/local/share/ca-certificates ]; then
  cp -r /usr/local/share/ca-certificates/. "$ROOTFS/usr/local/share/ca-certificates/"
  chroot "$ROOTFS" update-ca-certificates >"$LOGS/ca.log" 2>&1
fi
[ -f /etc/pip.conf ] && cp /etc/pip.conf "$ROOTFS/etc/pip.conf"
# No daemon may start inside the chroot (munge, slurm from apt-packages.txt): a machine's
# init would start them, a chroot has none.
printf '#!/bin/sh\nexit 101\n' >"$ROOTFS/usr/sbin/policy-rc.d"
chmod +x "$ROOTFS/usr/sbin/policy-rc.d"

bind /proc "$ROOTFS/proc"
bind /sys "$ROOTFS/sys"
bind /dev "$ROOTFS/dev"
bind /dev/pts "$ROOTFS/dev/pts"
bind /dev/shm "$ROOTFS/dev/shm"
if [ -z "$DEB" ]; then
  bind "$SHARED" "$ROOTFS/work/shared" ro
  bind "$SRC/.git" "$ROOTFS/mnt/source.git" ro
fi

IN=(chroot "$ROOTFS" /usr/bin/env -i HOME=/root LANG=C.UTF-8 TERM=dumb
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
    PIP_CERT=/etc/ssl/certs/ca-certificates.crt PIP_DEFAULT_TIMEOUT=180
    COCO_JOBS="$JOBS" LLAMA_CPP_BUILD_JOBS="$JOBS")
if [ -n "$DEB" ]; then
  # The robot's computer: the package, its dependencies, an unprivileged user, the installed
  # files alone (../shared is not mounted: the derived prior file must be in the package).
  cp "$DEB" "$ROOTFS/tmp/coco.deb"
  timed install-deb "$LOGS/install-deb.log" "${IN[@]}" bash -c \
    "apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y /tmp/coco.deb" ||
    fail_tail "$LOGS/install-deb.log"
  "${IN[@]}" useradd -m -s /bin/bash robot
  AS_ROBOT=(chroot "$ROOTFS" /usr/sbin/runuser -u robot -- /usr/bin/env -i HOME=/home/robot
    LANG=C.UTF-8 TERM=dumb PATH=/usr/local/bin:/usr/bin:/bin:/usr/sbin:/sbin
    PIP_CERT=/etc/ssl/certs/ca-certificates.crt PIP_DEFAULT_TIMEOUT=180 LLAMA_CPP_BUILD_JOBS="$JOBS")
  S=/opt/coco/share/coco
  timed setup-llm "$LOGS/setup-llm.log" "${AS_ROBOT[@]}" "$S/scripts/setup-llm.sh" ||
    fail_tail "$LOGS/setup-llm.log"
  timed hsr-check "$LOGS/hsr-check.log" "${AS_ROBOT[@]}" "$S/scripts/coco-launch" \
    "$S/config/launch/hsr_lcm.yaml" --check || fail_tail "$LOGS/hsr-check.log"
  grep -q "BUILD=/opt/coco STATE=/home/robot/.local/state/coco" "$LOGS/hsr-check.log" ||
    { log "hsr_lcm.yaml did not resolve to the install and the user's state dir"; fail_tail "$LOGS/hsr-check.log"; }
  touch "$ROOTFS/tmp/stamp"; sleep 1
  # The kernel refuses a user namespace inside a chroot, so the private network namespace is
  # made as root (as a robot's service unit would) and coco-launch --isolated, run as robot,
  # finds itself isolated already.
  timed run "$LOGS/run.log" chroot "$ROOTFS" unshare -n /bin/sh -c \
    'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec "$@"' sh \
    "${AS_ROBOT[@]:2}" "$S/scripts/coco-launch" "$S/config/launch/sim.yaml" --isolated ||
    fail_tail "$LOGS/run.log"
  line="$(grep -o 'episode: .*' "$LOGS/run.log" | tail -n 1 || true)"
  log "run: $line"
  case "$line" in "episode: success=1"*) ;; *) log "no episode: success=1"; fail_tail "$LOGS/run.log" ;; esac
  written="$(find "$ROOTFS/opt/coco" -newer "$ROOTFS/tmp/stamp" | head -n 5)"
  [ -z "$written" ] || die "written under /opt/coco: $written"
  if dpkg -c "$DEB" | grep -E 'housekeep_rankings|splits\.yaml'; then die "the package holds Housekeep annotations"; fi
  row "install+setup-llm+run" $(( SECONDS - T_ALL )) ok
  row total $(( SECONDS - T_ALL )) ok
  exit 0
fi
# 2. The newcomer's steps, timed from the clone on.
T_USER=$SECONDS
timed clone "$LOGS/clone.log" "${IN[@]}" bash -c \
  "git clone -q --no-hardlinks /mnt/source.git $REPO_IN && git -C $REPO_IN checkout -q $COMMIT" || fail_tail "$LOGS/clone.log"
timed setup "$LOGS/setup.log" "${IN[@]}" bash -c "cd $REPO_IN && scripts/setup.sh" || fail_tail "$LOGS/setup.log"
# setup.sh's own steps (it prints `==> [setup] done in N s: what`; setup-llm its sub-steps)
sed -n -E 's/^==> \[setup\] done in ([0-9]+) s: (.{0,60}).*$/  setup: \2\t\1\tok/p' "$LOGS/setup.log"
sed -n -E 's/^setup-llm: \[([a-z-]+)\] done in ([0-9]+) s$/  setup-llm: \1\t\2\tok/p' "$LOGS/setup.log"
timed demo "$LOGS/demo.log" "${IN[@]}" bash -c "cd $REPO_IN && scripts/demo.sh" || fail_tail "$LOGS/demo.log"
log "demo: $(tail -n 1 "$LOGS/demo.log")"
row "clone+setup+demo" $(( SECONDS - T_USER )) ok
if [ -n "$TESTS" ]; then
  args=(); [ "$TESTS" = unit ] && args=(-L unit)
  timed tests "$LOGS/test.log" "${IN[@]}" bash -c "cd $REPO_IN && scripts/test.sh ${args[*]}" ||
    fail_tail "$LOGS/test.log"
fi
row total $(( SECONDS - T_ALL )) ok
if [ "$KEEP" = 1 ]; then log "logs in $LOGS; the machine is kept in $ROOTFS"; else log "logs in $LOGS"; fi
