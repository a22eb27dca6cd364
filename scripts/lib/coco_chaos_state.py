"""Chaos: checks of the state files the stack keeps (the estimator's CBOR snapshot, the
executor's JSON episode state, temporary files left behind), for the injector's checks
after the full disk (coco_chaos_inject.Chaos)."""
import json
import os


def _cbor_item(b, i, depth=0):
    """Parses one CBOR item at b[i] (the subset nlohmann::json::to_cbor writes); returns
    (value, next index). Raises ValueError on truncation or an unknown form."""
    if depth > 200 or i >= len(b):
        raise ValueError("truncated at byte %d" % i)
    ib = b[i]
    major, info = ib >> 5, ib & 31
    i += 1
    if major == 7:
        if info in (20, 21):
            return info == 21, i
        if info in (22, 23):
            return None, i
        n = {25: 2, 26: 4, 27: 8}.get(info)
        if n is None or i + n > len(b):
            raise ValueError("bad or truncated simple/float at byte %d" % (i - 1))
        import struct
        fmt = {2: ">e", 4: ">f", 8: ">d"}[n]
        return struct.unpack_from(fmt, b, i)[0], i + n
    if info < 24:
        arg = info
    elif info in (24, 25, 26, 27):
        n = 1 << (info - 24)
        if i + n > len(b):
            raise ValueError("truncated length at byte %d" % i)
        arg = int.from_bytes(b[i:i + n], "big")
        i += n
    else:
        raise ValueError("indefinite or reserved length at byte %d" % (i - 1))
    if major == 0:
        return arg, i
    if major == 1:
        return -1 - arg, i
    if major in (2, 3):
        if i + arg > len(b):
            raise ValueError("truncated string at byte %d" % i)
        s = bytes(b[i:i + arg])
        return (s.decode("utf-8", "replace") if major == 3 else s), i + arg
    if major == 4:
        out = []
        for _ in range(arg):
            v, i = _cbor_item(b, i, depth + 1)
            out.append(v)
        return out, i
    if major == 5:
        out = {}
        for _ in range(arg):
            k, i = _cbor_item(b, i, depth + 1)
            v, i = _cbor_item(b, i, depth + 1)
            out[k if not isinstance(k, list) else str(k)] = v
        return out, i
    raise ValueError("CBOR tag at byte %d (not written by the estimator)" % (i - 1))


def check_estimator_snapshot(path):
    """"" if the file is a whole version-2 estimator snapshot, else what is wrong."""
    try:
        with open(path, "rb") as f:
            b = f.read()
    except FileNotFoundError:
        return ""
    try:
        v, n = _cbor_item(b, 0)
    except ValueError as e:
        return "%s: not whole CBOR (%d bytes): %s" % (path, len(b), e)
    if n != len(b):
        return "%s: %d bytes after the CBOR item" % (path, len(b) - n)
    if not isinstance(v, dict) or v.get("format") != "coco_estimator_snapshot" or v.get("version") != 2:
        return "%s: not a version-2 coco_estimator_snapshot" % path
    return ""


def check_executor_state(path):
    try:
        with open(path) as f:
            json.load(f)
    except FileNotFoundError:
        return ""
    except (ValueError, UnicodeDecodeError) as e:
        return "%s: not whole JSON: %s" % (path, e)
    return ""


def leftover_tmp(disk):
    return sorted(f for f in os.listdir(disk) if ".tmp." in f)
