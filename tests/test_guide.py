#!/usr/bin/python3
"""docs/guide.md's commands run as written: every shell command of its
indented code blocks, in order, and every ```python block, from a scratch
folder laid out as the top of a checkout after ./scripts/build.sh (build/ is
this build; examples/, configs/, scripts/ and results/ are the sources'), so
that nothing is written into the source tree.

    test_guide.py BUILD_DIR SOURCE_DIR

A command that exits non-zero, or a guide with no command to run, fails."""

import os
import re
import subprocess
import sys
import tempfile


def blocks(text):
    """(kind, code) in order: "sh" for 4-space indented blocks, "python" for ```python fences."""
    out, lines, i = [], text.splitlines(), 0
    while i < len(lines):
        if lines[i].startswith("```python"):
            j = i + 1
            while not lines[j].startswith("```"):
                j += 1
            out.append(("python", "\n".join(lines[i + 1:j]) + "\n"))
            i = j + 1
        elif lines[i].startswith("    ") and (i == 0 or not lines[i - 1].strip()):
            j = i
            while j < len(lines) and (lines[j].startswith("    ") or not lines[j].strip()):
                j += 1
            out.append(("sh", "\n".join(l[4:] for l in lines[i:j]).strip() + "\n"))
            i = j
        else:
            i += 1
    return out


def main():
    build, source = (os.path.abspath(p) for p in sys.argv[1:3])
    with open(os.path.join(source, "docs", "guide.md")) as f:
        found = blocks(f.read())
    commands = [(k, c) for k, c in found if k == "python" or re.search(r"^(build/bin/riembez|/usr/bin/python3|mkdir)",
                                                                       c, re.M)]
    if len([1 for k, _ in commands if k == "sh"]) < 2 or not any(k == "python" for k, _ in commands):
        sys.exit(f"test_guide: expected shell and Python blocks in docs/guide.md, found {found}")
    with tempfile.TemporaryDirectory(prefix="riembez-guide-") as top:
        os.symlink(build, os.path.join(top, "build"))
        for d in ("examples", "configs", "scripts", "results"):
            os.symlink(os.path.join(source, d), os.path.join(top, d))
        env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1")
        for kind, code in commands:
            print(f"--- {kind}:\n{code}", flush=True)
            if kind == "sh":
                r = subprocess.run(["bash", "-e", "-c", code], cwd=top, env=env)
            else:
                r = subprocess.run(["/usr/bin/python3", "-"], input=code, text=True, cwd=top,
                                   env=dict(env, PYTHONPATH=os.path.join(top, "build", "python")))
            if r.returncode != 0:
                sys.exit(f"test_guide: that {kind} block exited {r.returncode}")
    print(f"test_guide: {len(commands)} blocks of docs/guide.md ran")


if __name__ == "__main__":
    main()
