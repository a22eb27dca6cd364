# Sourced by the shell scripts that run in a build tree and in an install (docs/install.md):
# where things are in each. ROOT is the repository, or an install's share/coco (which holds
# the marker .coco-installed, written by cmake/CocoInstall.cmake; its binaries are in
# ROOT/../../bin, and nothing is ever written under it).
coco_installed() { [ -f "$1/.coco-installed" ]; }
# The build dir: ROOT/build, or the install prefix.
coco_default_build() {
  if coco_installed "$1"; then (cd "$1/../.." && pwd); else echo "$1/build"; fi
}
# The model servers' Python environment (scripts/setup-llm.sh): ROOT/.venv, or outside the
# prefix, in the user's data dir, when installed.
coco_default_venv() {
  if coco_installed "$1"; then echo "${XDG_DATA_HOME:-$HOME/.local/share}/coco/venv"
  else echo "$1/.venv"; fi
}
