"""Command line of coco-launch: flags, --isolated re-execution, exit codes."""

import argparse
import os
import shutil
import sys

from . import config as cfg
from .supervisor import EXIT_BAD_LAUNCH, Supervisor, in_isolated_netns

# Brings up loopback with a multicast route inside the new namespace, then becomes the
# supervisor again (same pid as the unshare, so signals sent to it reach the supervisor).
NETNS_SETUP = 'ip link set lo up && ip route add 224.0.0.0/4 dev lo && exec "$@"'
ISOLATED_MARK = "COCO_LAUNCH_ISOLATED"


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="coco-launch",
        description="Start, watch and stop a set of processes described by a launch file"
                    " (docs/supervisor.md).")
    p.add_argument("launch_file", help="e.g. config/launch/demo_ping.yaml")
    p.add_argument("--isolated", action="store_true",
                   help="run the whole set in a private network namespace with loopback"
                        " multicast (the only place udpm LCM may run here)")
    p.add_argument("--status-period", type=float, default=0.0, metavar="S",
                   help="print the status table every S seconds (0 = only on SIGUSR1)")
    p.add_argument("--build-dir", metavar="DIR",
                   help="substituted for ${BUILD} (default: $COCO_BUILD_DIR, else ROOT/build)")
    p.add_argument("--state-dir", metavar="DIR",
                   help="substituted for ${STATE}, where the processes write (state, logs,"
                        " caches, artifacts): default $COCO_STATE_DIR, else ROOT/build in a"
                        " build tree, $XDG_STATE_HOME/coco (~/.local/state/coco) installed")
    p.add_argument("--status-file", metavar="FILE",
                   help="JSON status of the set (default: STATE/run/<launch name>.status.json)")
    p.add_argument("--check", action="store_true",
                   help="validate the launch file, print the resolved processes and exit")
    return p


# CMake installs this marker into share/coco (cmake/CocoInstall.cmake): ROOT is then an
# installed tree, read-only for the robot's user, whose binaries are in ROOT/../../bin.
INSTALLED_MARK = ".coco-installed"


def resolve_dirs(root: str, build_dir=None, state_dir=None):
    """(BUILD, STATE). A build tree: BUILD = ROOT/build, STATE = BUILD. Installed: BUILD = the
    prefix (ROOT/../..), STATE = $XDG_STATE_HOME/coco, never inside the prefix."""
    installed = os.path.isfile(os.path.join(root, INSTALLED_MARK))
    default_build = (os.path.dirname(os.path.dirname(root)) if installed
                     else os.path.join(root, "build"))
    build = os.path.abspath(build_dir or os.environ.get("COCO_BUILD_DIR") or default_build)
    if state_dir or os.environ.get("COCO_STATE_DIR"):
        state = os.path.abspath(state_dir or os.environ["COCO_STATE_DIR"])
    elif installed:
        xdg = os.environ.get("XDG_STATE_HOME") or os.path.join(os.path.expanduser("~"),
                                                               ".local", "state")
        state = os.path.join(os.path.abspath(xdg), "coco")
    else:
        state = build
    return build, state


def _reexec_isolated(argv) -> None:
    for tool in ("unshare", "ip"):
        if not shutil.which(tool):
            sys.exit(f"coco-launch: --isolated needs `{tool}` (util-linux / iproute2)")
    rest = [a for a in argv if a != "--isolated"]
    unshare = ["unshare", "-n"] if os.geteuid() == 0 else ["unshare", "-r", "-n"]
    cmd = unshare + ["--", "/bin/sh", "-c", NETNS_SETUP, "sh", sys.executable, "-u",
                     os.path.abspath(sys.argv[0])] + rest
    os.environ[ISOLATED_MARK] = "1"
    sys.stdout.flush()
    try:
        os.execvp(cmd[0], cmd)
    except OSError as e:
        sys.exit(f"coco-launch: cannot exec {cmd[0]}: {e.strerror}")


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    args = _parser().parse_args(argv)
    root = os.path.dirname(os.path.dirname(os.path.realpath(sys.argv[0])))
    build, state = resolve_dirs(root, args.build_dir, args.state_dir)
    launch_path = os.path.abspath(args.launch_file)
    if args.status_period < 0:
        print("coco-launch: --status-period must be >= 0", file=sys.stderr)
        return EXIT_BAD_LAUNCH
    try:
        spec = cfg.load(launch_path, root=root, build=build, state=state)
    except cfg.LaunchError as e:
        print(f"coco-launch: {e}", file=sys.stderr)
        return EXIT_BAD_LAUNCH
    if args.check:
        print(f"launch {spec.name}: ROOT={root} BUILD={build} STATE={state} grace_s={spec.grace_s:g}")
        for p in spec.processes:
            flags = [f"restart={p.restart}", f"max_restarts={p.max_restarts}",
                     f"ready={p.ready.describe()}"] + [k for k in ("required", "oneshot")
                                                       if getattr(p, k)]
            print(f"  {p.name}: {' '.join(p.argv)}  [{', '.join(flags)}] cwd={p.cwd}")
            for k, v in sorted(p.env.items()):
                print(f"      {k}={'(unset)' if v is None else v}")
        return 0

    isolated_now = in_isolated_netns()
    if args.isolated and not isolated_now:
        if os.environ.get(ISOLATED_MARK):
            print("coco-launch: re-executed for --isolated but the namespace has more than lo;"
                  " giving up", file=sys.stderr)
            return EXIT_BAD_LAUNCH
        _reexec_isolated(argv)  # does not return
    os.environ.pop(ISOLATED_MARK, None)
    status_file = os.path.abspath(args.status_file or
                                  os.path.join(state, "run", f"{spec.name}.status.json"))
    sup = Supervisor(spec, status_file=status_file, status_period=args.status_period,
                     isolated=isolated_now)
    return sup.run()
