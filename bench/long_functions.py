#!/usr/bin/env python3
"""Lists the workspace's non-test Rust functions longer than a limit (default 100 lines),
longest first: `python3 bench/long_functions.py [--limit N] [--top K] [--check]`.

A function's length is the count of lines from its `fn` line to its closing brace. Test
code is left out: files under a `tests/` or `benches/` folder, files named `tests.rs` or
`*_tests.rs`, and `#[cfg(test)]` modules. Comments and string literals are skipped when
matching braces. The count is the last line; the exit status is 0, or with `--check` 1 when
any function is over the limit (`.ci/run` checks so).
"""
import argparse
import pathlib
import re
import subprocess
import sys

FN = re.compile(r"^\s*(?:pub(?:\([^)]*\))?\s+)?(?:const\s+)?(?:async\s+)?(?:unsafe\s+)?(?:extern\s+\"C\"\s+)?fn\s+([A-Za-z_][A-Za-z0-9_]*)")


def strip(line, state):
    """`line` without comments and the insides of string and char literals; `state`
    carries an open block comment or string across lines."""
    out = []
    i = 0
    while i < len(line):
        c = line[i]
        if state["block"]:
            if line.startswith("*/", i):
                state["block"] -= 1
                i += 2
            elif line.startswith("/*", i):
                state["block"] += 1
                i += 2
            else:
                i += 1
            continue
        if state["string"]:
            if c == "\\":
                i += 2
                continue
            if c == '"':
                state["string"] = False
            i += 1
            continue
        if line.startswith("//", i):
            break
        if line.startswith("/*", i):
            state["block"] += 1
            i += 2
            continue
        if c == '"':
            state["string"] = True
            i += 1
            continue
        m = re.match(r"'(\\.|[^\\'])'", line[i:])
        if m:
            i += len(m.group(0))
            continue
        out.append(c)
        i += 1
    return "".join(out)


def functions(path):
    """(name, first line, length) of every function of `path` outside test modules."""
    lines = path.read_text(encoding="utf-8").splitlines()
    state = {"block": 0, "string": False}
    code = [strip(l, state) for l in lines]
    found = []
    skip_until = -1
    depth = 0
    open_fns = []  # (name, start line, depth at which its body opened)
    pending_test = False
    for n, (raw, line) in enumerate(zip(lines, code)):
        if n <= skip_until:
            continue
        if re.match(r"^\s*#\[cfg\(test\)\]", raw):
            pending_test = True
            continue
        if pending_test and re.match(r"^\s*(pub\s+)?mod\s+\w+\s*\{", line):
            # skip the whole test module
            d = 0
            for m in range(n, len(code)):
                d += code[m].count("{") - code[m].count("}")
                if d == 0:
                    skip_until = m
                    break
            pending_test = False
            continue
        pending_test = False if line.strip() and not line.strip().startswith("#") else pending_test
        m = FN.match(line)
        if m:
            open_fns.append((m.group(1), n, depth))
        for ch in line:
            if ch == "{":
                depth += 1
            elif ch == "}":
                depth -= 1
                while open_fns and depth == open_fns[-1][2]:
                    name, start, _ = open_fns.pop()
                    found.append((name, start + 1, n - start + 1))
        if ";" in line and open_fns and depth == open_fns[-1][2] and "{" not in line:
            # a declaration without a body (trait method)
            open_fns.pop()
    return found


def is_test_file(rel):
    parts = rel.parts
    return (
        "tests" in parts[:-1]
        or "benches" in parts[:-1]
        or rel.name == "tests.rs"
        or rel.name.endswith("_tests.rs")
        or "fuzz" in parts
    )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limit", type=int, default=100)
    ap.add_argument("--top", type=int, default=0, help="also list the K longest")
    ap.add_argument("--check", action="store_true", help="exit 1 when any is over the limit")
    args = ap.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    files = subprocess.run(
        ["git", "ls-files", "*.rs"], cwd=root, capture_output=True, text=True, check=True
    ).stdout.split()
    rows = []
    for f in files:
        rel = pathlib.Path(f)
        if is_test_file(rel):
            continue
        for name, line, length in functions(root / rel):
            rows.append((length, f"{f}:{line}", name))
    rows.sort(key=lambda r: (-r[0], r[1]))
    long = [r for r in rows if r[0] > args.limit]
    shown = long if not args.top else rows[: max(args.top, len(long))]
    for length, where, name in shown:
        print(f"{length:5d}  {where}  {name}")
    print(f"{len(long)} non-test functions over {args.limit} lines")
    return 1 if args.check and long else 0


if __name__ == "__main__":
    sys.exit(main())
