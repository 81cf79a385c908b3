#!/usr/bin/env python3
"""The documented synopsis and `gaitopt SUBCOMMAND --help` are one source of truth.

The full synopsis is the fenced block under "## Synopsis" in docs/commands.md: for every
subcommand, the long flags it names are exactly those --help lists (the first long name of each
option), and every `[--flag VALUE]` it writes shows the default --help prints. The README's short
tour, the fenced block under "## Use", must name every subcommand, and every flag it names must
exist and every default it shows must be --help's (it need not name them all).
Usage: readme_synopsis_test.py GAITOPT README.md [SYNOPSIS.md]   (default: docs/commands.md next to
README.md)
"""
import os
import re
import subprocess
import sys

SUBCOMMANDS = ["optimize", "simulate", "render", "plot", "collisional", "boundaries", "map", "run", "slopes",
               "choose"]


def help_options(gaitopt, sub):
    """{flag: default or None} from `gaitopt SUB --help`, keyed by the first long name."""
    text = subprocess.run([gaitopt, sub, "--help"], check=True, capture_output=True, text=True).stdout
    options, short = {}, {}
    for line in text.splitlines():
        m = re.match(r"\s+(?:(-\w),)?(--[\w-]+)(?:,--[\w-]+)*(?:\s+(\w+)(?:=(\S+))?)?", line)
        if not m or m.group(2) == "--help":
            continue
        flag = m.group(2)
        if m.group(1):
            short[m.group(1)] = flag
        default = m.group(4)
        options[flag] = default.strip("[]") if default is not None else None
    return options, short


def synopsis_block(path, heading):
    """{sub: (set of flags, {flag: shown default})} from the first ```sh block under `## heading`."""
    text = open(path, encoding="utf-8").read()
    marker = f"\n## {heading}\n"
    if marker not in text:
        sys.exit(f"FAIL: {path} has no section '## {heading}'")
    section = text.split(marker, 1)[1].split("\n## ", 1)[0]
    if "```sh\n" not in section:
        sys.exit(f"FAIL: {path}, '## {heading}' has no ```sh block")
    block = section.split("```sh\n", 1)[1].split("```", 1)[0]
    synopsis, sub = {}, None
    for line in block.splitlines():
        code = line.split("#", 1)[0]
        m = re.match(r"\s*gaitopt (\S+)", code)
        if m:
            sub = m.group(1)
        if sub is None or sub == "SUBCOMMAND":
            continue
        flags, defaults = synopsis.setdefault(sub, (set(), {}))
        flags.update(re.findall(r"(?<![\w-])(--[a-z][\w-]*|-[a-z](?![\w-]))", code))
        for flag, value in re.findall(r"\[(--[a-z][\w-]*) ([^\s\]|]+)\]", code):
            defaults[flag] = value
    return synopsis


def same_value(a, b):
    """Equal as text, or as numbers (1e-3 is 0.001)."""
    try:
        return a == b or float(a) == float(b)
    except ValueError:
        return False


def check(gaitopt, where, synopsis, complete, failures):
    """Every flag `synopsis` names exists and shows --help's default; if `complete`, it names all."""
    for sub in SUBCOMMANDS:
        probe = subprocess.run([gaitopt, sub, "--help"], capture_output=True, text=True)
        if probe.returncode != 0:
            failures.append(f"gaitopt {sub} --help failed")
            continue
        if sub not in synopsis:
            failures.append(f"{where} does not show 'gaitopt {sub}'")
            continue
        options, short = help_options(gaitopt, sub)
        flags, defaults = synopsis[sub]
        flags = {short.get(f, f) for f in flags}
        if complete:
            for flag in sorted(set(options) - flags - {"--version"}):
                failures.append(f"{where}: the synopsis of '{sub}' lacks {flag}")
        for flag in sorted(flags - set(options)):
            failures.append(f"{where}: the synopsis of '{sub}' names {flag}, which --help does not list")
        for flag, shown in sorted(defaults.items()):
            if flag in options and options[flag] is not None and not same_value(options[flag], shown):
                failures.append(f"{where} shows '{sub} {flag} {shown}', --help's default is {options[flag]}")


def main():
    gaitopt, readme = sys.argv[1], sys.argv[2]
    full = sys.argv[3] if len(sys.argv) > 3 else os.path.join(os.path.dirname(os.path.abspath(readme)), "docs", "commands.md")
    failures = []
    check(gaitopt, f"{os.path.basename(full)} (Synopsis)", synopsis_block(full, "Synopsis"), True, failures)
    check(gaitopt, "README.md (Use)", synopsis_block(readme, "Use"), False, failures)
    for f in failures:
        print("FAIL:", f)
    if failures:
        sys.exit(1)
    print(f"the synopsis of {os.path.basename(full)} and README's tour agree with --help for {len(SUBCOMMANDS)} subcommands")


if __name__ == "__main__":
    main()
