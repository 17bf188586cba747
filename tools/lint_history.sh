#!/usr/bin/env bash
# Docs say what is; how it came to be is in git log. This lint prints `file:line: text` for
# every date (YYYY-MM-DD) and every history word (the list is PATTERN below) in README.md,
# docs/*.md and models/README.md, and in the comments of src/, include/, tests/, tools/ and
# python/ (// and /* */ in C and C++, # in Python, shell, CMake and YAML). Exits 1 when it
# finds any, else prints "lint_history: OK".
#   bash tools/lint_history.sh [FILE ...]      (default: the files above, from the repo root)
set -euo pipefail
cd "$(dirname "$0")/.."
exec /usr/bin/python3 - "$@" <<'PY'
import glob
import io
import os
import re
import sys
import tokenize

PATTERN = re.compile(
    r"\b\d{4}-\d{2}-\d{2}\b"
    r"|\b(?:former|formerly|earlier|until|previously|no\s+longer|used\s+to|shipped\s+before)\b",
    re.IGNORECASE)

# The whole whitelist: (file, text on the line) pairs whose hit is meant. Keep it tiny.
ALLOWED = []

DOCS = ["README.md", *sorted(glob.glob("docs/*.md")), "models/README.md"]
CODE_DIRS = ["src", "include", "tests", "tools", "python"]
C_LIKE = (".c", ".cc", ".cpp", ".cxx", ".h", ".hh", ".hpp", ".hxx", ".ipp")
HASH = (".sh", ".bash", ".cmake", ".yaml", ".yml", ".txt")  # .txt: CMakeLists.txt


def c_comments(text):
    """(line number, comment text) of every // and /* */ comment, outside string literals."""
    out = []
    in_block = False
    for n, line in enumerate(text.splitlines(), 1):
        i, quote, parts = 0, None, []
        while i < len(line):
            c = line[i]
            if in_block:
                end = line.find("*/", i)
                parts.append(line[i:] if end < 0 else line[i:end])
                if end < 0:
                    break
                in_block, i = False, end + 2
                continue
            if quote:
                if c == "\\":
                    i += 2
                    continue
                if c == quote:
                    quote = None
            elif c in "\"'":
                # a digit separator (1'000'000) is not a character literal
                if c == "'" and i > 0 and line[i - 1].isalnum() and i + 1 < len(line) and line[i + 1].isalnum():
                    pass
                else:
                    quote = c
            elif line.startswith("//", i):
                parts.append(line[i + 2:])
                break
            elif line.startswith("/*", i):
                in_block, i = True, i + 2
                continue
            i += 1
        if parts:
            out.append((n, " ".join(parts)))
    return out


def hash_comments(text):
    """(line number, comment text) of # comments in shell, CMake and YAML, outside quotes."""
    out = []
    for n, line in enumerate(text.splitlines(), 1):
        quote = None
        for i, c in enumerate(line):
            if quote:
                if c == quote and (quote == "'" or line[i - 1] != "\\"):
                    quote = None
            elif c in "\"'":
                quote = c
            elif c == "#" and (i == 0 or line[i - 1] in " \t;"):
                out.append((n, line[i + 1:]))
                break
    return out


def py_comments(text):
    try:
        toks = tokenize.generate_tokens(io.StringIO(text).readline)
        return [(t.start[0], t.string[1:]) for t in toks if t.type == tokenize.COMMENT]
    except (tokenize.TokenError, SyntaxError, IndentationError):
        return hash_comments(text)


def code_files():
    for d in CODE_DIRS:
        for root, dirs, files in os.walk(d):
            dirs[:] = sorted(x for x in dirs if not x.startswith(".") and x != "__pycache__")
            for f in sorted(files):
                yield os.path.join(root, f)


def hits(path, lines_only=False):
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError):
        return []
    lines = text.splitlines()
    if path.endswith(".md"):
        cands = list(enumerate(lines, 1))
    elif path.endswith(C_LIKE):
        cands = c_comments(text)
    elif path.endswith(".py"):
        cands = py_comments(text)
    elif path.endswith(HASH) or os.path.basename(path) == "CMakeLists.txt":
        cands = hash_comments(text)
    else:
        return []
    found = []
    for n, comment in cands:
        if PATTERN.search(comment):
            line = lines[n - 1].strip()
            if any(path == p and t in line for p, t in ALLOWED):
                continue
            found.append(f"{path}:{n}: {line}")
    return found


paths = sys.argv[1:] or [p for p in DOCS if os.path.exists(p)] + list(code_files())
found = [h for p in paths for h in hits(p)]
for h in found:
    print(h)
if found:
    print(f"lint_history: {len(found)} hit(s): a date or a history word; say what is, "
          "the history is in git log", file=sys.stderr)
    sys.exit(1)
print("lint_history: OK")
PY
