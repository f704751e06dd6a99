#!/usr/bin/env python3
"""Lists Rust functions longer than a limit (default 120 lines), and source
files longer than 700 lines, outside tests: the house rules of issue #26.

    python3 scripts/long-functions.py [LIMIT]
"""
import pathlib, re, sys

limit = int(sys.argv[1]) if len(sys.argv) > 1 else 120
roots = ["crates", "src", "benches"]
start = re.compile(r"^(\s*)(pub(\([^)]*\))?\s+)?(const\s+)?(async\s+)?(unsafe\s+)?fn\s+(\w+)")
found = False
for root in roots:
    for path in sorted(pathlib.Path(root).rglob("*.rs")):
        if "/tests/" in f"/{path}" or path.name == "tests.rs":
            continue
        lines = path.read_text().split("\n")
        test_from = next((i for i, l in enumerate(lines) if l.strip() == "#[cfg(test)]"), len(lines))
        if test_from > 700:
            print(f"{path}: {test_from} lines (before its tests)")
            found = True
        i = 0
        while i < test_from:
            m = start.match(lines[i])
            if m and not lines[i].rstrip().endswith(";"):
                indent = m.group(1)
                j = i
                while j < len(lines) and lines[j] != indent + "}":
                    j += 1
                n = j - i + 1
                if n > limit:
                    print(f"{path}:{i + 1}: fn {m.group(7)} is {n} lines")
                    found = True
                i = j
            i += 1
sys.exit(1 if found else 0)
