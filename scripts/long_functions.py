#!/usr/bin/env python3
"""The library and binary functions over 80 lines (issue 51: none without a reason stated beside
it), longest first: lines, file, first line, name, and `reason` where a comment within the six
lines above the `fn` says why (a comment holding "over 80 lines"). Test modules (a file's
trailing `#[cfg(test)] mod tests`, `tests.rs`), `src/layers.rs` and the dfdx oracle are left out.
rustfmt's layout is assumed: a `fn` ends at the first `}` line of its indentation.

    python3 scripts/long_functions.py         # every one
    python3 scripts/long_functions.py --count # how many, and how many without a reason
"""
import pathlib
import re
import sys

LIMIT = 80
root = pathlib.Path(__file__).resolve().parent.parent
found = []
for path in sorted([*root.glob("crates/*/src/**/*.rs"), *root.glob("src/**/*.rs")]):
    rel = str(path.relative_to(root))
    if rel.endswith("tests.rs") or rel == "src/layers.rs" or "dfdx_oracle" in rel:
        continue
    lines = path.read_text().split("\n")
    end = next(
        (i for i, l in enumerate(lines[:-1]) if l.startswith("#[cfg(test)]") and lines[i + 1].startswith("mod tests")),
        len(lines),
    )
    i = 0
    while i < end:
        m = re.match(r"^(\s*)(pub(\([a-z]+\))? )?(const )?fn (\w+)", lines[i])
        if m and not lines[i].rstrip().endswith(";"):
            indent = m.group(1)
            j = i + 1
            while j < end and lines[j] != indent + "}":
                j += 1
            n = j - i + 1
            if n > LIMIT:
                above = "\n".join(lines[max(0, i - 6):i])
                found.append((n, rel, i + 1, m.group(5), "reason" if "over 80 lines" in above else ""))
            i = j
        i += 1
found.sort(reverse=True)
if sys.argv[1:] == ["--count"]:
    print(f"{len(found)} over {LIMIT} lines, {sum(1 for f in found if not f[4])} without a reason")
else:
    for f in found:
        print(*f)
