#!/usr/bin/env python3
"""The README's synopsis and `gaitopt SUBCOMMAND --help` are one source of truth.

For every subcommand: the long flags the README's "Use" block names are exactly those --help lists
(the first long name of each option), and every `[--flag VALUE]` the README writes shows the default
--help prints. Usage: readme_synopsis_test.py GAITOPT README.md
"""
import re
import subprocess
import sys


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


def readme_synopsis(readme):
    """{sub: (set of flags, {flag: shown default})} from the README's fenced "Use" block."""
    text = open(readme, encoding="utf-8").read()
    use = text.split("\n## Use\n", 1)[1]
    block = use.split("```sh\n", 1)[1].split("```", 1)[0]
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


def main():
    gaitopt, readme = sys.argv[1], sys.argv[2]
    failures = []
    synopsis = readme_synopsis(readme)
    for sub in ["optimize", "simulate", "render", "plot", "collisional", "boundaries", "map", "run"]:
        probe = subprocess.run([gaitopt, sub, "--help"], capture_output=True, text=True)
        if probe.returncode != 0:
            failures.append(f"gaitopt {sub} --help failed")
            continue
        options, short = help_options(gaitopt, sub)
        flags, defaults = synopsis.get(sub, (set(), {}))
        flags = {short.get(f, f) for f in flags}
        for flag in sorted(set(options) - flags - {"--version"}):
            failures.append(f"README's synopsis of '{sub}' lacks {flag}")
        for flag in sorted(flags - set(options)):
            failures.append(f"README's synopsis of '{sub}' names {flag}, which --help does not list")
        for flag, shown in sorted(defaults.items()):
            if flag in options and options[flag] is not None and not same_value(options[flag], shown):
                failures.append(f"README shows '{sub} {flag} {shown}', --help's default is {options[flag]}")
    for f in failures:
        print("FAIL:", f)
    if failures:
        sys.exit(1)
    print(f"README synopsis agrees with --help for {len(synopsis)} subcommands")


if __name__ == "__main__":
    main()
