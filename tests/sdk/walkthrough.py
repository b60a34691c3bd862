#!/usr/bin/env python3
"""Follows docs/writing-a-plugin.md as a new user would, against an installed SDK: runs its
`<!-- run -->` shell blocks in order, writing each `<!-- file: PATH -->` block just before the
first command that runs after it. $HOME/atoll is the prefix (HOME points at a scratch folder).
    walkthrough.py DOC PREFIX WORK_DIR"""
import os, re, shutil, subprocess, sys

doc, prefix, work = sys.argv[1:4]
text = open(doc, encoding="utf-8").read()
steps = re.findall(r"<!-- (file: (\S+)|run) -->\n```\w*\n(.*?)```", text, re.S)
if len(steps) < 8:
    sys.exit(f"{doc}: found {len(steps)} marked blocks; the walkthrough needs its file and run markers")
shutil.rmtree(work, ignore_errors=True)
home = os.path.join(work, "home")
os.makedirs(home)
os.symlink(os.path.abspath(prefix), os.path.join(home, "atoll"))
env = dict(os.environ, HOME=home)
env.pop("ATOLL_PLUGIN_PATH", None)
cwd = home
for kind, path, body in steps:
    if kind == "run":
        for line in body.strip().splitlines():
            print("$", line, flush=True)
            for part in line.split(" && "):  # a `cd` must outlive its part, as in a shell
                if part.startswith("cd "):
                    cwd = os.path.join(cwd, part[3:].strip())
                    continue
                r = subprocess.run(part, shell=True, cwd=cwd, env=env)
                if r.returncode:
                    sys.exit(f"{doc}: `{part}` failed with status {r.returncode} (in {cwd})")
    else:
        target = os.path.join(cwd, path)
        os.makedirs(os.path.dirname(target), exist_ok=True)
        open(target, "w", encoding="utf-8").write(body)
print("walkthrough of", doc, "passed")
