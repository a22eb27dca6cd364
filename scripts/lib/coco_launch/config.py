"""Launch file loading and validation (the format is documented in docs/supervisor.md).

Everything a user can get wrong is rejected here, before any process starts, with a message
of the form `FILE:LINE: processes[i] (NAME).key: what is wrong; what is allowed`. What a
loaded file becomes (the dataclasses, their defaults, LaunchError) is in spec.py; its names
are imported here, so cfg.ProcessSpec and the rest keep working.
"""

import json
import os
import re
import shlex
import signal
from typing import Dict, List, Optional

import yaml

from .spec import (DEFAULT_GRACE_S, DEFAULT_HEARTBEAT_CHANNEL, DEFAULT_MAX_RESTARTS,  # noqa: F401
                   DEFAULT_READY_TIMEOUT_S, Backoff, HeartbeatSpec, LaunchError, LaunchSpec,
                   ProcessSpec, Ready)

RESTART_POLICIES = ("always", "on-failure", "never")
_NAME_RE = re.compile(r"^[A-Za-z0-9_.-]+$")

TOP_KEYS = ("name", "env", "config", "grace_s", "defaults", "heartbeat", "processes")
PROCESS_KEYS = ("name", "command", "args", "env", "cwd", "restart", "max_restarts", "backoff",
                "ready", "required", "oneshot", "grace_s", "stop_signal", "heartbeat_name",
                "heartbeat_timeout_s", "enabled")
DEFAULTS_KEYS = tuple(k for k in PROCESS_KEYS if k not in ("name", "command", "args",
                                                            "heartbeat_name"))
BACKOFF_KEYS = ("initial_s", "max_s", "reset_after_s")
READY_KEYS = ("after_s", "log", "heartbeat", "timeout_s")
HEARTBEAT_KEYS = ("monitor", "channel", "command")


class _Map(dict):
    """A YAML mapping that remembers the line of each key (1-based)."""
    line = 0
    key_lines: Dict[str, int] = {}


class _Loader(yaml.SafeLoader):
    pass


def _construct_map(loader, node):
    loader.flatten_mapping(node)
    m = _Map()
    m.line = node.start_mark.line + 1
    m.key_lines = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        m[key] = loader.construct_object(value_node, deep=True)
        m.key_lines[key] = key_node.start_mark.line + 1
    return m


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_map)


class _Ctx:
    """Where a value came from, for error messages."""

    def __init__(self, path: str, where: str, m: Optional[_Map]):
        self.path, self.where, self.m = path, where, m

    def fail(self, key: Optional[str], msg: str):
        line = 0
        if self.m is not None:
            line = self.m.key_lines.get(key, self.m.line) if key else self.m.line
        loc = f"{self.path}:{line}" if line else self.path
        dotted = f"{self.where}.{key}" if key and self.where else (key or self.where)
        raise LaunchError(f"{loc}: {dotted}: {msg}" if dotted else f"{loc}: {msg}")

    def check_keys(self, allowed):
        for k in self.m.keys():
            if k not in allowed:
                self.fail(k, f"unknown key '{k}'; known keys: {', '.join(allowed)}")

    def number(self, key, value, minimum=0.0, allow_zero=True):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.fail(key, f"expected a number of seconds, got {value!r}")
        if value < minimum or (not allow_zero and value == 0):
            self.fail(key, f"must be {'>' if not allow_zero else '>='} {minimum:g}, got {value!r}")
        return float(value)

    def boolean(self, key, value):
        if not isinstance(value, bool):
            self.fail(key, f"expected true or false, got {value!r}")
        return value

    def mapping(self, key, value) -> _Map:
        if not isinstance(value, dict):
            self.fail(key, f"expected a mapping, got {type(value).__name__} {value!r}")
        return value


def _split_braces(ctx: _Ctx, key: str, text: str):
    """Yields (literal, None) and (None, inner) pieces of text: inner is what stands between
    `${` and its matching `}` (nested `${...}` allowed, as in ${env:X:-${STATE}/x})."""
    i, n = 0, len(text)
    while i < n:
        j = text.find("${", i)
        if j < 0:
            yield text[i:], None
            return
        if j > i:
            yield text[i:j], None
        depth, k = 1, j + 2
        while k < n and depth:
            if text.startswith("${", k):
                depth, k = depth + 1, k + 2
                continue
            if text[k] == "}":
                depth -= 1
            k += 1
        if depth:
            ctx.fail(key, f"unclosed ${{ in {text!r}")
        yield None, text[j + 2:k - 1]
        i = k


def _substitute(ctx: _Ctx, key: str, text: str, values: Dict[str, str]) -> str:
    def repl(var):
        if var.startswith("env:"):
            name, sep, default = var[4:].partition(":-")
            if name in os.environ:
                return os.environ[name]
            if sep:
                return _substitute(ctx, key, default, values)  # the default may substitute
            ctx.fail(key, f"${{env:{name}}} is not set in the environment; export it or write"
                     f" ${{env:{name}:-DEFAULT}}")
        if var == "CONFIG":
            ctx.fail(key, "${CONFIG} must be a word of its own (it becomes --config FILE for"
                     " each file of the launch file's `config:`)")
        if var not in values or var.startswith("\0"):
            ctx.fail(key, f"unknown substitution ${{{var}}} in {text!r}; known: "
                     + ", ".join("${%s}" % v for v in values if not v.startswith("\0"))
                     + ", ${CONFIG}, ${env:VAR}, ${env:VAR:-DEFAULT}")
        return values[var]
    return "".join(lit if var is None else repl(var)
                   for lit, var in _split_braces(ctx, key, text))


def _words(ctx: _Ctx, key: str, value, values) -> List[str]:
    """A command or args value: a string (split like a shell, no shell runs) or a list."""
    if isinstance(value, str):
        try:
            words = shlex.split(value)
        except ValueError as e:
            ctx.fail(key, f"cannot split {value!r}: {e}")
    elif isinstance(value, list):
        words = []
        for w in value:
            if isinstance(w, (dict, list)) or w is None:
                ctx.fail(key, f"list items must be strings or numbers, got {w!r}")
            words.append(str(w).lower() if isinstance(w, bool) else str(w))
    else:
        ctx.fail(key, f"expected a string or a list of strings, got {value!r}")
    out: List[str] = []
    for w in words:
        if w == "${CONFIG}":
            if "\0config" not in values:
                ctx.fail(key, "${CONFIG} needs a top-level `config:` list of config files")
            # The stacked config files (the launch file's `config:`): one --config each.
            for f in values.get("\0config", []):
                out += ["--config", f]
        else:
            out.append(_substitute(ctx, key, w, values))
    return out


def _config_files(ctx: _Ctx, value, values) -> List[str]:
    """`config:` a list of config files stacked in order (later ones override earlier ones,
    docs/configuration.md). Each item is substituted, then split on ':' like PATH, so
    `${env:COCO_CONFIG:-}` adds any number of overlays and nothing when unset."""
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not value:
        ctx.fail("config", f"expected a list of config files, got {value!r}")
    files: List[str] = []
    for item in value:
        if not isinstance(item, str):
            ctx.fail("config", f"list items must be file names, got {item!r}")
        files += [f for f in _substitute(ctx, "config", item, values).split(":") if f]
    if not files:
        ctx.fail("config", "names no file once substituted")
    # Relative to the repo root (where processes run unless cwd says otherwise), checked now
    # so a typo stops the launch before any process starts.
    files = [os.path.normpath(os.path.join(values["ROOT"], f)) for f in files]
    for f in files:
        if not os.path.isfile(f):
            ctx.fail("config", f"config file {f} does not exist")
    return files


def _env(ctx: _Ctx, key: str, value, values) -> Dict[str, Optional[str]]:
    m = ctx.mapping(key, value)
    out: Dict[str, Optional[str]] = {}
    for k, v in m.items():
        if not isinstance(k, str) or not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", k):
            ctx.fail(key, f"bad environment variable name {k!r}")
        if v is None:
            out[k] = None
        elif isinstance(v, bool):
            out[k] = "true" if v else "false"
        elif isinstance(v, (str, int, float)):
            out[k] = _substitute(ctx, key, str(v), values)
        else:
            ctx.fail(key, f"{k}: expected a string, a number or null (unset), got {v!r}")
    return out


def _backoff(ctx: _Ctx, value) -> Backoff:
    m = ctx.mapping("backoff", value)
    sub = _Ctx(ctx.path, f"{ctx.where}.backoff" if ctx.where else "backoff", m)
    sub.check_keys(BACKOFF_KEYS)
    b = Backoff()
    if "initial_s" in m:
        b.initial_s = sub.number("initial_s", m["initial_s"])
    if "max_s" in m:
        b.max_s = sub.number("max_s", m["max_s"])
    if "reset_after_s" in m:
        b.reset_after_s = sub.number("reset_after_s", m["reset_after_s"])
    if b.max_s < b.initial_s:
        sub.fail("max_s", f"must be >= initial_s ({b.initial_s:g}), got {b.max_s:g}")
    return b


def _ready(ctx: _Ctx, value) -> Ready:
    m = ctx.mapping("ready", value)
    sub = _Ctx(ctx.path, f"{ctx.where}.ready" if ctx.where else "ready", m)
    sub.check_keys(READY_KEYS)
    kinds = [k for k in ("after_s", "log", "heartbeat") if k in m]
    if len(kinds) != 1:
        sub.fail(None, "give exactly one of after_s: SECONDS, log: \"REGEX\", heartbeat: true"
                 f" (got {', '.join(kinds) or 'none'})")
    r = Ready()
    if "timeout_s" in m:
        r.timeout_s = sub.number("timeout_s", m["timeout_s"], allow_zero=False)
    if "after_s" in m:
        r.kind, r.after_s = "after", sub.number("after_s", m["after_s"])
    elif "log" in m:
        if not isinstance(m["log"], str) or not m["log"]:
            sub.fail("log", f"expected a non-empty regular expression, got {m['log']!r}")
        try:
            r.kind, r.log = "log", re.compile(m["log"])
        except re.error as e:
            sub.fail("log", f"bad regular expression {m['log']!r}: {e}")
    else:
        if sub.boolean("heartbeat", m["heartbeat"]) is not True:
            sub.fail("heartbeat", "only `heartbeat: true` makes sense; leave `ready` out instead")
        r.kind = "heartbeat"
    return r


def _signal(ctx: _Ctx, value) -> int:
    name = str(value).upper()
    if not name.startswith("SIG"):
        name = "SIG" + name
    try:
        return int(signal.Signals[name])
    except KeyError:
        ctx.fail("stop_signal", f"unknown signal {value!r}; e.g. SIGTERM, SIGINT, SIGHUP")


def _apply_common(ctx: _Ctx, m: _Map, p: ProcessSpec, values):
    """Keys shared by `defaults:` and a process entry; later calls override earlier ones."""
    if "env" in m:
        p.env.update(_env(ctx, "env", m["env"], values))
    if "cwd" in m:
        if not isinstance(m["cwd"], str):
            ctx.fail("cwd", f"expected a path, got {m['cwd']!r}")
        p.cwd = os.path.normpath(os.path.join(values["ROOT"],
                                              _substitute(ctx, "cwd", m["cwd"], values)))
    if "restart" in m:
        if m["restart"] not in RESTART_POLICIES:
            ctx.fail("restart", f"{m['restart']!r} is not one of {', '.join(RESTART_POLICIES)}")
        p.restart = m["restart"]
    if "max_restarts" in m:
        v = m["max_restarts"]
        if v is None:
            v = -1
        if isinstance(v, bool) or not isinstance(v, int) or v < -1:
            ctx.fail("max_restarts", f"expected an integer >= 0 (or -1 / null = unlimited), got {v!r}")
        p.max_restarts = v
    if "backoff" in m:
        p.backoff = _backoff(ctx, m["backoff"])
    if "ready" in m:
        p.ready = _ready(ctx, m["ready"])
    if "required" in m:
        p.required = ctx.boolean("required", m["required"])
    if "oneshot" in m:
        p.oneshot = ctx.boolean("oneshot", m["oneshot"])
    if "grace_s" in m:
        p.grace_s = ctx.number("grace_s", m["grace_s"])
    if "stop_signal" in m:
        p.stop_signal = _signal(ctx, m["stop_signal"])
    if "heartbeat_timeout_s" in m:
        p.heartbeat_timeout_s = ctx.number("heartbeat_timeout_s", m["heartbeat_timeout_s"])


def write_state_config(state: str, name: str) -> str:
    """The overlay `${STATE_CONFIG}` names: the config keys that say where a node writes,
    pointed into the state dir (never the install prefix). Written atomically; returns it."""
    run = os.path.join(state, "run")
    os.makedirs(run, exist_ok=True)
    out = os.path.join(run, f"{name}.state.yaml")
    text = ("# Written by coco-launch (docs/supervisor.md, \"The state dir\"): where the nodes"
            " of this launch write.\n"
            f"llm:\n  cache_path: {json.dumps(os.path.join(state, 'llm_cache.sqlite'))}\n")
    tmp = f"{out}.tmp.{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, out)
    return out


def load(path: str, root: str, build: str, state: Optional[str] = None) -> LaunchSpec:
    """Reads and validates a launch file. `root` is the repo (or installed share/coco) root,
    `build` what ${BUILD} stands for (the build dir, or the install prefix), `state` the
    writable state dir (${STATE}; default `build`)."""
    state = state or build
    try:
        with open(path, encoding="utf-8") as f:
            doc = yaml.load(f, Loader=_Loader)
    except OSError as e:
        raise LaunchError(f"{path}: cannot read launch file: {e.strerror}")
    except yaml.YAMLError as e:
        raise LaunchError(f"{path}: not valid YAML: {e}")
    if not isinstance(doc, dict):
        raise LaunchError(f"{path}: expected a mapping with a `processes:` list at the top")
    top = _Ctx(path, "", doc)
    top.check_keys(TOP_KEYS)

    name = doc.get("name", os.path.splitext(os.path.basename(path))[0])
    if not isinstance(name, str) or not _NAME_RE.match(name):
        top.fail("name", f"expected letters, digits, '_', '.', '-', got {name!r}")
    values = {"ROOT": root, "BUILD": build, "LAUNCH": name, "STATE": state}
    if "${STATE_CONFIG}" in str(doc.get("config", "")):
        try:
            values["STATE_CONFIG"] = write_state_config(state, name)
        except OSError as e:
            top.fail("config", f"cannot write the state overlay under {state} (--state-dir): "
                     f"{e.strerror}")

    env = _env(top, "env", doc["env"], values) if "env" in doc else {}
    if "config" in doc:
        values["\0config"] = _config_files(top, doc["config"], values)
    grace_s = top.number("grace_s", doc["grace_s"]) if "grace_s" in doc else DEFAULT_GRACE_S

    defaults = ProcessSpec(name="", argv=[], env=dict(env), cwd=root, grace_s=grace_s)
    if "defaults" in doc:
        dm = top.mapping("defaults", doc["defaults"])
        dctx = _Ctx(path, "defaults", dm)
        dctx.check_keys(DEFAULTS_KEYS)
        _apply_common(dctx, dm, defaults, dict(values, NAME="${NAME}"))
        if "enabled" in dm:
            dctx.boolean("enabled", dm["enabled"])
    default_enabled = doc.get("defaults", {}).get("enabled", True)

    hb = HeartbeatSpec()
    if "heartbeat" in doc:
        hm = top.mapping("heartbeat", doc["heartbeat"])
        hctx = _Ctx(path, "heartbeat", hm)
        hctx.check_keys(HEARTBEAT_KEYS)
        if "monitor" in hm:
            v = hm["monitor"]
            if v is True or v == "on":
                hb.monitor = "on"
            elif v is False or v == "off":
                hb.monitor = "off"
            elif v == "auto":
                hb.monitor = "auto"
            else:
                hctx.fail("monitor", f"expected auto, true or false, got {v!r}")
        if "channel" in hm:
            if not isinstance(hm["channel"], str) or not hm["channel"]:
                hctx.fail("channel", f"expected a channel name, got {hm['channel']!r}")
            hb.channel = hm["channel"]
        if "command" in hm:
            hb.argv = _words(hctx, "command", hm["command"], dict(values, CHANNEL=hb.channel))
    if not hb.argv:
        hb.argv = [os.path.join(build, "bin", "coco_ping"), "--mode", "sub", "--channel",
                   hb.channel, "--name", "coco_launch_monitor"]

    if "processes" not in doc:
        top.fail(None, "missing `processes:` (a list of {name, command, ...})")
    procs_raw = doc["processes"]
    if not isinstance(procs_raw, list) or not procs_raw:
        top.fail("processes", "expected a non-empty list of {name, command, ...}")
    processes: List[ProcessSpec] = []
    seen = set()
    for i, pm in enumerate(procs_raw):
        if not isinstance(pm, dict):
            _Ctx(path, f"processes[{i}]", None).fail(None, f"expected a mapping, got {pm!r}")
        pname = pm.get("name")
        where = f"processes[{i}]" + (f" ({pname})" if isinstance(pname, str) else "")
        ctx = _Ctx(path, where, pm)
        ctx.check_keys(PROCESS_KEYS)
        if not isinstance(pname, str) or not _NAME_RE.match(pname):
            ctx.fail("name", f"required; letters, digits, '_', '.', '-', got {pname!r}")
        if pname in seen:
            ctx.fail("name", f"duplicate process name {pname!r}")
        if pname == "coco-launch":
            ctx.fail("name", "'coco-launch' is reserved for the supervisor's own messages")
        seen.add(pname)
        pvalues = dict(values, NAME=pname)
        if "command" not in pm:
            ctx.fail(None, "missing `command:` (a string or a list)")
        argv = _words(ctx, "command", pm["command"], pvalues)
        if not argv:
            ctx.fail("command", "is empty")
        if "args" in pm:
            argv += _words(ctx, "args", pm["args"], pvalues)
        # Relative program paths are relative to the repo root, whatever cwd is.
        if "/" in argv[0] and not os.path.isabs(argv[0]):
            argv[0] = os.path.normpath(os.path.join(root, argv[0]))
        p = ProcessSpec(name=pname, argv=argv, env={}, cwd=defaults.cwd.replace("${NAME}", pname),
                        restart=defaults.restart, max_restarts=defaults.max_restarts,
                        backoff=defaults.backoff, ready=defaults.ready,
                        required=defaults.required, oneshot=defaults.oneshot,
                        grace_s=defaults.grace_s, stop_signal=defaults.stop_signal,
                        heartbeat_name=pname, heartbeat_timeout_s=defaults.heartbeat_timeout_s,
                        line=pm.line)
        p.env = {k: (v.replace("${NAME}", pname) if v is not None else None)
                 for k, v in defaults.env.items()}
        _apply_common(ctx, pm, p, pvalues)
        if "heartbeat_name" in pm:
            if not isinstance(pm["heartbeat_name"], str) or not pm["heartbeat_name"]:
                ctx.fail("heartbeat_name", f"expected a name, got {pm['heartbeat_name']!r}")
            p.heartbeat_name = pm["heartbeat_name"]
        if p.oneshot:
            if "restart" in pm and p.restart != "never":
                ctx.fail("restart", "a oneshot process is never restarted: its exit ends the"
                         " set; remove `restart` or set it to never")
            p.restart = "never"
        enabled = ctx.boolean("enabled", pm["enabled"]) if "enabled" in pm else default_enabled
        if enabled:
            processes.append(p)
    if not processes:
        top.fail("processes", "every process has enabled: false")
    return LaunchSpec(name=name, path=path, root=root, build=build, env=env, grace_s=grace_s,
                      heartbeat=hb, processes=processes)
