#!/usr/bin/env bash
# spy.sh: lcm-spy with the project's types jar, in the network namespace of the processes it
# watches, optionally headless with a screenshot. See docs/supervisor.md ("lcm-spy").
#
#   scripts/spy.sh --netns-of PID                      # GUI on $DISPLAY, in PID's netns
#   scripts/spy.sh --launch build/run/demo_ping.status.json --screenshot shot.png
#   scripts/spy.sh --netns-of PID --duration 10 --table build/run/spy.tsv
#
# Options:
#   --netns-of PID | --isolated-with PID   enter PID's network namespace (nsenter -t PID -n);
#                                          PID is e.g. a coco-launch --isolated supervisor
#   --launch STATUS_JSON                   the same, with the supervisor pid of a status file
#   --screenshot FILE                      start Xvfb on a free display, wait for lcm-spy (and
#                                          --wait-channel), save `import -window root FILE`, exit
#   --wait-channel NAME                    with --screenshot: wait until lcm-spy lists NAME
#   --duration S                           exit after S seconds (default: run until closed;
#                                          with --screenshot: the most to wait, default 30)
#   --table FILE                           keep lcm-spy's channel table as TSV in FILE
#   --url URL                              LCM URL (default: $LCM_DEFAULT_URL, else LCM's
#                                          udpm://239.255.76.67:7667?ttl=0)
#   --build-dir DIR                        where coco_lcmtypes.jar is (default: $COCO_BUILD_DIR,
#                                          else ROOT/build)
# Prints "lcm-spy: channel CH type TYPE class PKG.TYPE fingerprint 0x.." for each channel
# lcm-spy lists (read from lcm-spy's own table and channel records by
# scripts/lib/SpyTableDump.java, which runs lcm-spy in its JVM).
# Exit code 0, or 1 with a message naming what is missing.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${COCO_BUILD_DIR:-$ROOT/build}
NETNS_PID="" SHOT="" DURATION="" TABLE="" URL=${LCM_DEFAULT_URL:-} WAIT_CHANNEL=""
PASS=()  # arguments to hand on after entering the namespace

die() { echo "spy.sh: $*" >&2; exit 1; }
need_arg() { [[ $# -ge 2 && -n "$2" ]] || die "$1 needs a value"; }

while [[ $# -gt 0 ]]; do
  case "$1" in
    --netns-of|--isolated-with) need_arg "$@"; NETNS_PID=$2; shift 2 ;;
    --launch)
      need_arg "$@"
      [[ -r "$2" ]] || die "--launch: cannot read status file $2"
      NETNS_PID=$(jq -r '.supervisor_pid // empty' "$2") || die "--launch: $2 is not JSON"
      [[ "$(jq -r .state "$2")" != stopped ]] || die "--launch: launch in $2 has stopped"
      shift 2 ;;
    --screenshot) need_arg "$@"; SHOT=$(realpath -m "$2"); PASS+=("$1" "$SHOT"); shift 2 ;;
    --table) need_arg "$@"; TABLE=$(realpath -m "$2"); PASS+=("$1" "$TABLE"); shift 2 ;;
    --duration) need_arg "$@"; DURATION=$2; PASS+=("$1" "$2"); shift 2 ;;
    --wait-channel) need_arg "$@"; WAIT_CHANNEL=$2; PASS+=("$1" "$2"); shift 2 ;;
    --url) need_arg "$@"; URL=$2; PASS+=("$1" "$2"); shift 2 ;;
    --build-dir) need_arg "$@"; BUILD=$(realpath -m "$2"); PASS+=("$1" "$BUILD"); shift 2 ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown option $1 (see --help)" ;;
  esac
done
if [[ -n "$DURATION" ]] && ! [[ "$DURATION" =~ ^[0-9]+([.][0-9]+)?$ ]]; then
  die "--duration: expected seconds, got $DURATION"
fi

# Enter the watched namespace first, then run everything (Xvfb too) in there.
if [[ -n "$NETNS_PID" ]]; then
  [[ "$NETNS_PID" =~ ^[0-9]+$ ]] || die "--netns-of: expected a pid, got $NETNS_PID"
  [[ -e /proc/$NETNS_PID/ns/net ]] || die "--netns-of: no process $NETNS_PID"
  if [[ "$(readlink /proc/$NETNS_PID/ns/net)" != "$(readlink /proc/self/ns/net)" ]]; then
    command -v nsenter >/dev/null || die "nsenter (util-linux) is needed for --netns-of"
    exec nsenter -t "$NETNS_PID" -n -- "$ROOT/scripts/spy.sh" "${PASS[@]}"
  fi
fi

# udpm may only run in a namespace whose only interface is lo (/proc/net is per namespace).
ifaces=$(awk -F: 'NR > 2 { gsub(/ /, "", $1); print $1 }' /proc/net/dev | tr '\n' ' ')
if [[ "$ifaces" != "lo " && ( -z "$URL" || "$URL" == udpm* ) ]]; then
  die "refusing to run lcm-spy with udpm on the host network (interfaces: $ifaces); use" \
      "--netns-of PID of a process started by scripts/coco-launch --isolated"
fi

LCM_JAR=/usr/share/java/lcm.jar
CHART_JAR=/usr/share/java/jchart2d.jar
JAR=$BUILD/lcmtypes/coco_lcmtypes.jar
for f in "$LCM_JAR" "$CHART_JAR"; do
  [[ -r "$f" ]] || die "$f missing (apt-get install liblcm-java libjchart2d-java)"
done
[[ -r "$JAR" ]] || die "$JAR missing: ninja -C $BUILD coco_lcmtypes_jar"
command -v java >/dev/null || die "java missing (apt-get install default-jdk)"

# The table reader is compiled once into the build dir (javac ships with default-jdk).
SRC=$ROOT/scripts/lib/SpyTableDump.java
CLASSES=$BUILD/spy/classes
MAIN=lcm.spy.Spy
if command -v javac >/dev/null; then
  if [[ ! -f $CLASSES/SpyTableDump.class || $SRC -nt $CLASSES/SpyTableDump.class ]]; then
    mkdir -p "$CLASSES"
    javac -nowarn -cp "$LCM_JAR" -d "$CLASSES" "$SRC" || die "javac $SRC failed"
  fi
  MAIN=SpyTableDump
else
  echo "spy.sh: javac missing: running plain lcm-spy (no channel lines, no --table)" >&2
fi

TMP=$(mktemp -d "${TMPDIR:-/tmp}/coco-spy.XXXXXX")
[[ -n "$TABLE" ]] || TABLE=$TMP/table.tsv
rm -f "$TABLE"
mkdir -p "$(dirname "$TABLE")"
XVFB_PID="" SPY_PID=""
cleanup() {
  set +e  # stop everything even if one of these fails
  local pid
  for pid in $SPY_PID $XVFB_PID; do
    kill "$pid" 2>/dev/null
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  rm -rf "$TMP"
}
trap 'rc=$?; cleanup; exit $rc' EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

if [[ -n "$SHOT" || -z "${DISPLAY:-}" ]]; then
  command -v Xvfb >/dev/null || die "Xvfb missing (apt-get install xvfb)"
  # -displayfd: Xvfb picks a free display and writes its number once it accepts clients.
  Xvfb -displayfd 3 -screen 0 800x600x24 -nolisten tcp 3>"$TMP/display" 2>"$TMP/xvfb.log" &
  XVFB_PID=$!
  for _ in $(seq 1 200); do
    [[ -s "$TMP/display" ]] && break
    kill -0 "$XVFB_PID" 2>/dev/null || die "Xvfb failed: $(cat "$TMP/xvfb.log")"
    sleep 0.1
  done
  [[ -s "$TMP/display" ]] || die "Xvfb did not report a display in 20 s"
  export DISPLAY=":$(head -n1 "$TMP/display")"
  echo "spy.sh: Xvfb on $DISPLAY pid $XVFB_PID"
fi

SPY_ARGS=()
[[ -n "$URL" ]] && SPY_ARGS+=("--lcm-url=$URL")
java -Djava.net.preferIPv4Stack=true -Dcoco.spy.table="$TABLE" \
  -cp "$LCM_JAR:$CHART_JAR:$JAR:$CLASSES" "$MAIN" "${SPY_ARGS[@]}" &
SPY_PID=$!
echo "spy.sh: lcm-spy pid $SPY_PID, types from $JAR, netns $(readlink /proc/self/ns/net)"

alive() { kill -0 "$SPY_PID" 2>/dev/null; }
now_ms() { date +%s%3N; }
to_ms() { awk -v d="$1" 'BEGIN { printf "%d", d * 1000 }'; }  # mawk's %d stops at 2^31
if [[ -n "$SHOT" ]]; then
  command -v import >/dev/null || die "import missing (apt-get install imagemagick)"
  limit=${DURATION:-30}
  end=$(( $(now_ms) + $(to_ms "$limit") ))
  # Wait for lcm-spy's window (the table file appears once its frame exists) and the channel.
  while alive && (( $(now_ms) < end )); do
    if [[ -s "$TABLE" ]]; then
      [[ -z "$WAIT_CHANNEL" ]] && break
      cut -f1 "$TABLE" | grep -qxF "$WAIT_CHANNEL" && break
    fi
    sleep 0.2
  done
  alive || die "lcm-spy exited early"
  [[ -s "$TABLE" ]] || die "lcm-spy showed no window within $limit s"
  if [[ -n "$WAIT_CHANNEL" ]] && ! cut -f1 "$TABLE" | grep -qxF "$WAIT_CHANNEL"; then
    die "lcm-spy did not list channel $WAIT_CHANNEL within $limit s"
  fi
  sleep 2.5  # lcm-spy refreshes Hz once a second; let it fill in and repaint first
  mkdir -p "$(dirname "$SHOT")"
  import -window root "$SHOT" || die "import failed"
  echo "spy.sh: screenshot $SHOT"
  echo "spy.sh: table:"
  sed 's/^/  /' "$TABLE"
elif [[ -n "$DURATION" ]]; then
  end=$(( $(now_ms) + $(to_ms "$DURATION") ))
  while alive && (( $(now_ms) < end )); do sleep 0.2; done
else
  wait "$SPY_PID" || true
  SPY_PID=""
fi
exit 0
