#!/usr/bin/env python3
"""Checks that each thing is defined in one place (run by ctest as
Definitions.CheckScript):

1. every dotted scenario key (scenarios/outputs/scenario_keys.hpp, where each
   is spelled once) appears in a string literal of non-test C++ only there:
   the schema and every message name keys through those constants;
2. no `type == "..."` comparison of a choice's name remains outside the
   YAML edge (scenarios/loader/yaml_text.cpp, reader.cpp): the program
   compares the library's enums;
3. no source file is longer than 600 lines unless a line near its top says
   why ("Longer than 600 lines: ..." in its first 40 lines).

Prints each finding as FILE:LINE: what, and exits 1 when there is one.
Standard library only. Usage: tools/check_definitions.py [ROOT]
"""
import os
import re
import sys

ROOT = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
KEYS_FILE = os.path.join("scenarios", "outputs", "scenario_keys.hpp")
YAML_EDGE = {os.path.join("scenarios", "loader", f) for f in ("yaml_text.cpp", "reader.cpp", "values.cpp")}
CODE_DIRS = ["plugin", "scenarios", "render", "tools", "examples"]
SOURCE_DIRS = CODE_DIRS + ["tests", "cmake", ".ci"]
SOURCE_EXT = (".cpp", ".hpp", ".h", ".py", ".sh", ".cmake", ".txt")
MAX_LINES = 600
REASON = re.compile(r"Longer than 600 lines: \S")

STRING = re.compile(r'R"(?P<d>[^(]*)\((?P<raw>.*?)\)(?P=d)"|"(?P<s>(?:[^"\\\n]|\\.)*)"', re.S)
COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)


def files(dirs, exts):
    for d in dirs:
        for base, subdirs, names in os.walk(os.path.join(ROOT, d)):
            subdirs[:] = [s for s in subdirs if s not in ("build", ".git") and not s.startswith("build")]
            for n in names:
                if n.endswith(exts) or n == "CMakeLists.txt":
                    yield os.path.relpath(os.path.join(base, n), ROOT)


def read(rel):
    with open(os.path.join(ROOT, rel), encoding="utf-8", errors="replace") as f:
        return f.read()


def without_comments(text):
    """C++ text with comments blanked (strings kept; newlines kept for line numbers)."""
    out, i = [], 0
    for m in re.finditer(r'R"(?P<d>[^(]*)\(.*?\)(?P=d)"|"(?:[^"\\\n]|\\.)*"|//[^\n]*|/\*.*?\*/', text, re.S):
        out.append(text[i:m.start()])
        tok = m.group(0)
        out.append(tok if tok.startswith(('"', 'R"')) else re.sub(r"[^\n]", " ", tok))
        i = m.end()
    out.append(text[i:])
    return "".join(out)


def scenario_keys():
    text = read(KEYS_FILE)
    return sorted({m.group(1) for m in re.finditer(r'=\s*"([a-z_]+(?:\.[a-zA-Z0-9_]+)+)"', text)})


def line_of(text, pos):
    return text.count("\n", 0, pos) + 1


def main():
    findings = []
    keys = scenario_keys()
    if len(keys) < 50:
        findings.append(f"{KEYS_FILE}: only {len(keys)} dotted keys found; the check reads the wrong file")
    key_re = re.compile(r"(?<![A-Za-z0-9_.])(" + "|".join(re.escape(k) for k in keys) + r")(?![A-Za-z0-9_])")
    for rel in files(CODE_DIRS, (".cpp", ".hpp", ".h")):
        text = without_comments(read(rel))
        for m in STRING.finditer(text):
            body = m.group("raw") if m.group("raw") is not None else m.group("s")
            if rel != KEYS_FILE:
                for k in key_re.finditer(body):
                    findings.append(f"{rel}:{line_of(text, m.start())}: the scenario key `{k.group(1)}` spelled in a "
                                    f"string literal (name it through scenario_keys.hpp)")
        if rel not in YAML_EDGE:
            for m in re.finditer(r'\btype\s*==\s*"', text):
                findings.append(f"{rel}:{line_of(text, m.start())}: a `type == \"...\"` comparison of a name "
                                f"(compare the library's enum)")
    for rel in files(SOURCE_DIRS, SOURCE_EXT):
        text = read(rel)
        n = text.count("\n") + (0 if text.endswith("\n") else 1)
        if n > MAX_LINES and not REASON.search("\n".join(text.split("\n")[:40])):
            findings.append(f"{rel}:1: {n} lines, over {MAX_LINES} with no reason at its top "
                            f"(\"Longer than 600 lines: ...\")")
    for f in findings:
        print(f)
    print(f"check_definitions: {len(keys)} keys, {len(findings)} findings")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main())
