"""Hashes every output of fixed_runs.sh less what legitimately differs between two runs of the same
code: provenance (git revision, command, versions), wall-clock and CPU seconds, and the lines that
print them, and which worker solved what (ranks, worker processes). Prints `sha256  path` for each file, sorted."""
import hashlib
import json
import os
import re
import sys

DROP_KEYS = {"provenance", "seconds", "core_seconds", "ranks", "worker_processes"}
TIME_LINE = re.compile(r"^\s*(time|iterations .*time)\s", re.I)
SECONDS = re.compile(r"\b\d+(\.\d+)?\s*(s|ms|min)\b")


def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if k not in DROP_KEYS}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value


def normalized(path):
    with open(path, "rb") as f:
        data = f.read()
    if path.endswith(".json"):
        return json.dumps(strip(json.loads(data)), sort_keys=True).encode()
    if path.endswith(".jsonl"):
        lines = [json.dumps(strip(json.loads(l)), sort_keys=True) for l in data.decode().splitlines() if l.strip()]
        return "\n".join(sorted(lines)).encode()
    text = data.decode()
    if path.endswith(".csv"):
        rows = text.splitlines()
        header = rows[0].split(",") if rows else []
        drop = [i for i, h in enumerate(header) if h in DROP_KEYS]
        out = [",".join(c for i, c in enumerate(r.split(",")) if i not in drop) for r in rows]
        return "\n".join(out).encode()
    # Printed text: drop timing lines and progress (stderr's .err files are not hashed).
    keep = [SECONDS.sub("<t>", l) for l in text.splitlines() if not TIME_LINE.match(l)]
    return "\n".join(keep).encode()


def manifest(root):
    rows = []
    for dirpath, _, files in os.walk(root):
        for name in files:
            path = os.path.join(dirpath, name)
            rel = os.path.relpath(path, root)
            if name.endswith((".err", ".png", ".sha256")) or ".tmp" in name:
                continue
            rows.append((rel, hashlib.sha256(normalized(path)).hexdigest()))
    return dict(rows)


def main(argv):
    root = argv[1] if len(argv) > 1 else "."
    found = manifest(root)
    if len(argv) < 4 or argv[2] != "--expected":
        for rel, digest in sorted(found.items()):
            print(f"{digest}  {rel}")
        return 0
    expected = {}
    with open(argv[3]) as f:
        for line in f:
            digest, rel = line.split()
            expected[rel] = digest
    ran_ipopt = any("_ipopt_" in rel for rel in found)
    bad = 0
    for rel, digest in sorted(expected.items()):
        if "_ipopt_" in rel and not ran_ipopt:
            continue
        if rel not in found:
            print(f"missing: {rel}")
            bad += 1
        elif found[rel] != digest:
            print(f"changed: {rel}")
            bad += 1
    for rel in sorted(set(found) - set(expected)):
        print(f"new (not in the record): {rel}")
        bad += 1
    print(f"fixed runs: {len(expected) - bad} identical, {bad} differ")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
