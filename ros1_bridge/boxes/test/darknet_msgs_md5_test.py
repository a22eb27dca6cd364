#!/usr/bin/python3
"""darknet_ros_msgs_md5 (label unit): the vendored darknet_ros_msgs match the robot's.

ROS 1 connects a publisher and a subscriber only if type name and md5sum agree, so the
vendored .msg files (ros1_bridge/msg/darknet_ros_msgs) must give upstream's md5sums. Checks:
  1. each file's definition equals the upstream text (leggedrobotics/darknet_ros, ROS 1
     darknet_ros_msgs/msg, quoted below with the commit it was read from);
  2. md5 of the upstream text by ROS's rule, computed here from scratch with hashlib;
  3. md5 of the vendored files by genmsg (the library gencpp/genpy use);
  4. the md5sum compiled into the gencpp headers of the build;
all four equal the known upstream values (BoundingBoxes' also appears in third-party code
generated from the same definition).

  python3 darknet_msgs_md5_test.py --msg-dir ros1_bridge/msg/darknet_ros_msgs/msg \
      --gen-dir build/devel/include/darknet_ros_msgs --std-msgs-dir DIR

(DIR: std_msgs' msg folder, from its catkin package; ctest passes it.)
"""
import argparse
import hashlib
import os
import re
import sys

# Upstream text, github.com/leggedrobotics/darknet_ros, darknet_ros_msgs/msg/
# (BoundingBox.msg at 1d5201481a6b8c53a088f3dfb070be08b7b47cb5, ObjectCount.msg at
# 4c733b7de5d31563a4071e5a8134609155c5a624; BoundingBoxes.msg as on the ROS 1 branch, some
# revisions write "std_msgs/Header", the same type).
UPSTREAM = {
    "BoundingBox": "float64 probability\nint64 xmin\nint64 ymin\nint64 xmax\nint64 ymax\n"
                   "int16 id\nstring Class\n",
    "BoundingBoxes": "Header header\nHeader image_header\nBoundingBox[] bounding_boxes\n",
    "ObjectCount": "Header header\nint8 count\n",
}
KNOWN_MD5 = {
    "BoundingBox": "6b8f03f076d75c692c40b501a56253e0",
    "BoundingBoxes": "004f6f4f48a741582d10735997905846",
    "ObjectCount": "123675bf4420958597b5a78cb3800a1f",
}
HEADER_TEXT = "uint32 seq\ntime stamp\nstring frame_id\n"  # std_msgs/Header, comments removed
HEADER_MD5 = "2176decaecbce78abc3b96ef049fabed"
BUILTIN = {"bool", "byte", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32",
           "int64", "uint64", "float32", "float64", "string", "time", "duration"}


def ros_md5(text, local):
    """ROS 1 md5sum of a definition with no constants: fields as 'type name', nested message
    types replaced by their md5 (arrays of them too, without brackets)."""
    lines = []
    for raw in text.splitlines():
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        ftype, name = line.split()
        base = ftype.split("[", 1)[0]
        if base in BUILTIN:
            lines.append(f"{ftype} {name}")
        elif base in ("Header", "std_msgs/Header"):
            lines.append(f"{ros_md5(HEADER_TEXT, {})} {name}")
        else:
            lines.append(f"{ros_md5(local[base], local)} {name}")
    return hashlib.md5("\n".join(lines).encode()).hexdigest()


def genmsg_md5(msg_dir, std_msgs_dir, name):
    import genmsg
    import genmsg.msg_loader as loader
    ctx = loader.MsgContext.create_default()
    search = {"darknet_ros_msgs": [msg_dir], "std_msgs": [std_msgs_dir]}
    spec = loader.load_msg_by_type(ctx, "darknet_ros_msgs/" + name, search)
    loader.load_depends(ctx, spec, search)
    return genmsg.compute_md5(ctx, spec)


def header_md5(gen_dir, name):
    path = os.path.join(gen_dir, name + ".h")
    with open(path) as f:
        text = f.read()
    m = re.search(r"struct MD5Sum< ::darknet_ros_msgs::" + name +
                  r"_<ContainerAllocator> >\s*\{\s*static const char\* value\(\)\s*\{\s*"
                  r'return "([0-9a-f]{32})";', text)
    if not m:
        raise RuntimeError(f"{path}: no MD5Sum<darknet_ros_msgs::{name}>")
    return m.group(1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--msg-dir", required=True)
    ap.add_argument("--gen-dir", required=True)
    ap.add_argument("--std-msgs-dir", required=True, help="std_msgs' msg folder")
    args = ap.parse_args()
    fails = 0

    def check(what, ok, detail=""):
        nonlocal fails
        print(("ok   " if ok else "FAIL ") + what + (f": {detail}" if detail else ""))
        fails += 0 if ok else 1

    check("std_msgs/Header md5 by the rule", ros_md5(HEADER_TEXT, {}) == HEADER_MD5)
    for name, want in KNOWN_MD5.items():
        with open(os.path.join(args.msg_dir, name + ".msg")) as f:
            vendored = f.read()
        check(f"{name}.msg is the upstream text", vendored == UPSTREAM[name],
              "" if vendored == UPSTREAM[name] else repr(vendored))
        by_rule = ros_md5(UPSTREAM[name], UPSTREAM)
        check(f"{name} md5 of the upstream text (hashlib)", by_rule == want, by_rule)
        by_genmsg = genmsg_md5(args.msg_dir, args.std_msgs_dir, name)
        check(f"{name} md5 of the vendored file (genmsg)", by_genmsg == want, by_genmsg)
        try:
            in_header = header_md5(args.gen_dir, name)
        except (OSError, RuntimeError) as e:
            check(f"{name} md5 in the generated C++ header", False,
                  f"{e} (build the target darknet_ros_msgs_gen)")
            continue
        check(f"{name} md5 in the generated C++ header", in_header == want, in_header)
    print("darknet_ros_msgs_md5: " + ("all checks passed" if fails == 0 else f"{fails} failed"))
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
