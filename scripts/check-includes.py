#!/usr/bin/env python3
"""Checks the layers of the build (docs/LAYOUT.md).

From the build's compile_commands.json and the sources:
  1. No compile command puts the repository root, or any folder of it, on the
     include path (each target exposes only its own headers, through
     build/include/<target>/).
  2. Every project header a file includes ("planner/plan.h") is reachable
     through the include path of the file's target, i.e. the target links the
     header's target. Headers are checked with the include path of their own
     target (a header of api/ may include only what palletplan_api links).
  3. The folders' include graph has no cycle.
Exit 0 when all hold, 1 with one line per problem otherwise.

  scripts/check-includes.py --source-dir . --build-dir build
"""
import argparse
import json
import os
import re
import shlex
import sys
from collections import defaultdict

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
SOURCE_EXT = (".cc", ".h")


def target_of(command, build_dir):
    m = re.search(r"-o\s+(\S+)", command)
    if not m:
        return None
    t = re.search(r"CMakeFiles/([^/]+)\.dir/", m.group(1))
    return t.group(1) if t else None


def include_dirs(command, directory):
    args = shlex.split(command)
    dirs = []
    for i, a in enumerate(args):
        for flag in ("-I", "-isystem"):
            if a == flag and i + 1 < len(args):
                dirs.append(args[i + 1])
            elif a.startswith(flag) and len(a) > len(flag):
                dirs.append(a[len(flag):])
    return [os.path.normpath(os.path.join(directory, d)) for d in dirs]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--build-dir", required=True)
    args = ap.parse_args()
    src = os.path.realpath(args.source_dir)
    build = os.path.realpath(args.build_dir)
    with open(os.path.join(build, "compile_commands.json")) as f:
        commands = json.load(f)

    problems = []
    # The include path of each target, and the target of each source file.
    roots_of_target = {}
    target_of_file = {}
    for c in commands:
        cmd = c.get("command") or " ".join(c["arguments"])
        file = os.path.realpath(os.path.join(c["directory"], c["file"]))
        if not file.startswith(src + os.sep):
            continue  # generated sources (protos, stubs)
        target = target_of(cmd, build)
        if target is None:
            continue
        dirs = include_dirs(cmd, c["directory"])
        for d in dirs:
            real = os.path.realpath(d)
            if (real == src or real.startswith(src + os.sep)) and not d.startswith(build):
                problems.append(f"{os.path.relpath(file, src)}: include path has the source "
                                f"folder {os.path.relpath(real, src) or '.'}")
        roots_of_target[target] = [d for d in dirs if d.startswith(build)]
        target_of_file[os.path.relpath(file, src)] = target

    # Headers belong to the target whose sources share their folder.
    folder_target = {}
    for f, t in target_of_file.items():
        folder = os.path.dirname(f)
        if not f.startswith("tests/"):
            folder_target.setdefault(folder, t)

    def reachable(rel_header, roots):
        return any(os.path.exists(os.path.join(r, rel_header)) for r in roots)

    graph = defaultdict(set)
    files = []
    for dirpath, dirnames, filenames in os.walk(src):
        # Build trees (build/, build-asan/, build-fuzz/, ... and --build-dir) are not sources.
        dirnames[:] = [d for d in dirnames if not d.startswith(".") and
                       os.path.realpath(os.path.join(dirpath, d)) != build and d != "build" and
                       not (os.path.realpath(dirpath) == src and d.startswith("build"))]
        for n in filenames:
            if n.endswith(SOURCE_EXT):
                files.append(os.path.relpath(os.path.join(dirpath, n), src))
    for rel in sorted(files):
        if rel.startswith("tests/data/"):
            continue
        with open(os.path.join(src, rel), errors="replace") as f:
            text = f.read()
        folder = os.path.dirname(rel)
        target = target_of_file.get(rel) or folder_target.get(folder)
        roots = roots_of_target.get(target)
        for inc in INCLUDE.findall(text):
            if not os.path.exists(os.path.join(src, inc)):
                # A generated message header: only targets that link the
                # proto library may include it (app/, jobs/, planner/ never).
                if os.path.exists(os.path.join(build, "proto", inc)) and roots is not None and \
                        not reachable(inc, roots):
                    problems.append(f"{rel} ({target}) includes {inc} without linking the protos")
                continue  # a system header
            inc_folder = os.path.dirname(inc)
            if inc_folder != folder and not inc.startswith("tests/") and \
                    not rel.startswith("tests/"):
                graph[folder].add(inc_folder)
            if roots is None:
                # fuzz/ is configured only with -DPALLETPLAN_FUZZ=ON (clang).
                if not rel.startswith(("tests/", "fuzz/")):
                    problems.append(f"{rel}: belongs to no target of the build")
                continue
            if not reachable(inc, roots):
                problems.append(f"{rel} ({target}) includes {inc}, whose target it does not link")

    # Cycles in the folder graph (depth-first search).
    state = {}
    stack = []

    def visit(n):
        state[n] = 1
        stack.append(n)
        for m in sorted(graph[n]):
            if state.get(m) == 1:
                problems.append("include cycle: " + " -> ".join(stack[stack.index(m):] + [m]))
            elif m not in state:
                visit(m)
        stack.pop()
        state[n] = 2

    for n in sorted(list(graph)):
        if n not in state:
            visit(n)

    for p in sorted(set(problems)):
        print(p)
    if not problems:
        edges = sum(len(v) for v in graph.values())
        print(f"ok: {len(target_of_file)} sources, {len(graph)} folders, {edges} folder edges, "
              f"no cycle, every include within the links")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
