#!/usr/bin/env bash
# The installed runtime runs the robot without the repository (issue 35, docs/install.md):
# install into a temporary prefix, then, as an unprivileged user whose HOME is empty, start
# the installed supervisor on the installed sim launch file (every process from the prefix:
# model servers, gateway, simulator, estimator, planner, executor, the task) and require
#   - the task's last line `episode: success=1`, the narration of scripts/demo.sh;
#   - nothing written under the prefix (find -newer), the state under $XDG_STATE_HOME/coco;
#   - the installed HSR launch (hsr_lcm.yaml) resolving from the install (--check).
# The model servers' venv is the build tree's (.venv, read only): installing it is
# share/coco/scripts/setup-llm.sh's job, a 12-minute llama.cpp build not repeated here.
set -euo pipefail
SRC="${COCO_SOURCE_DIR:?}"
BUILD="${COCO_BUILD_DIR:?}"
VENV="${COCO_VENV:-$SRC/.venv}"
USER_="${COCO_TEST_USER:-nobody}"
fail() { echo "FAIL: $*"; exit 1; }
[ -x "$VENV/bin/python" ] || fail "no model servers' venv at $VENV (scripts/setup-llm.sh)"
TMP="$(mktemp -d /tmp/coco_installed.XXXXXX)"
trap '[ -n "${KEEP:-}" ] || rm -rf "$TMP"' EXIT
chmod 755 "$TMP"
P="$TMP/prefix"
cmake --install "$BUILD" --prefix "$P" --strip >"$TMP/install.log"
[ -f "$P/share/coco/.coco-installed" ] || fail "no install marker share/coco/.coco-installed"
for f in share/coco/modules/llm/model_servers/run_model_servers.sh share/coco/scripts/setup-llm.sh \
         share/coco/scripts/lib/coco_paths.sh share/coco/config/launch/hsr_lcm.yaml; do
  [ -e "$P/$f" ] || fail "$f not installed"
done
if find "$P" -name 'housekeep_rankings.csv' -o -name 'splits.yaml' | grep -q .; then
  fail "a Housekeep annotation file is installed"
fi

HOME_="$TMP/home"
mkdir -p "$HOME_" && chown "$USER_" "$HOME_"
as_user() {
  runuser -u "$USER_" -- env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME="$HOME_" \
    COCO_VENV="$VENV" "$@"
}
# The HSR launch resolves from the install (binaries in the prefix, state in the user's dir).
as_user "$P/share/coco/scripts/coco-launch" "$P/share/coco/config/launch/hsr_lcm.yaml" --check \
  >"$TMP/hsr_check.log" 2>&1 || { cat "$TMP/hsr_check.log"; fail "installed hsr_lcm.yaml --check"; }
grep -q "BUILD=$P STATE=$HOME_/.local/state/coco" "$TMP/hsr_check.log" ||
  { head -3 "$TMP/hsr_check.log"; fail "hsr_lcm.yaml: BUILD is not the prefix or STATE not ~/.local/state/coco"; }
grep -q -- "--snapshot $HOME_/.local/state/coco/state/hsr/estimator.snapshot" "$TMP/hsr_check.log" ||
  fail "hsr_lcm.yaml: the estimator's snapshot is not in the state dir"

touch "$TMP/stamp"
sleep 1
set +e
as_user "$P/share/coco/scripts/coco-launch" "$P/share/coco/config/launch/sim.yaml" --isolated \
  >"$TMP/launch.log" 2>&1
code=$?
set -e
line="$(grep -o 'episode: .*' "$TMP/launch.log" | tail -n 1 || true)"
echo "installed run: exit $code, $line"
grep -E '^ *task +[|]' "$TMP/launch.log" | sed -E 's/^ *task +[|] //' | head -n 12
case "$line" in
  "episode: success=1"*) ;;
  *) tail -n 40 "$TMP/launch.log"; fail "the installed stack did not end with episode: success=1" ;;
esac
[ "$code" = 0 ] || { tail -n 20 "$TMP/launch.log"; fail "coco-launch exited $code"; }
grep -q 'detect' "$TMP/launch.log" || fail "no detect in the narration"
written="$(find "$P" -newer "$TMP/stamp" | head -n 5)"
[ -z "$written" ] || fail "written under the install prefix: $written"
S="$HOME_/.local/state/coco"
for f in state/sim/estimator.snapshot state/sim/executor.json llm_cache.sqlite run/sim.status.json; do
  [ -e "$S/$f" ] || fail "$S/$f not written (the state dir)"
done
echo "installed_run_test: ok"
