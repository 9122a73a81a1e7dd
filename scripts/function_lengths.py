#!/usr/bin/env python3
"""Lists C++ function bodies longer than a limit (issue [W2 3/8]: none over 150 lines outside tests).

A function body is a brace block opened right after a parameter list (`) {`, `) const {`,
`) -> T {`, constructor initializer lists included) at namespace or class scope; lambdas and
blocks inside it count toward it. Comments, strings and character literals are skipped.
Usage: function_lengths.py [--limit N] PATH...   (exit 1 when any body is over the limit)
"""
import os
import re
import sys


def strip(text):
    """The text with comments, string and char literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i)); i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif c == 'R' and text.startswith('R"', i) and (i == 0 or not (text[i-1].isalnum() or text[i-1] == '_')):
            m = re.match(r'R"([^(\s]{0,16})\(', text[i:])
            if not m:
                out.append(c); i += 1; continue
            end = text.find(")" + m.group(1) + '"', i)
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j])); i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i-1].isalnum():  # digit separator 1'000
                out.append(" "); i += 1; continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            out.append(" " * (min(j + 1, n) - i)); i = min(j + 1, n)
        else:
            out.append(c); i += 1
    return "".join(out)


SIGNATURE_END = re.compile(
    r"\)\s*(const|noexcept|override|final|mutable|&|&&|\s)*(->\s*[\w:<>,\s\*&]+)?\s*$")


def bodies(path):
    text = strip(open(path, encoding="utf-8", errors="replace").read())
    stack = []  # for each open brace: (is_function_body, start_line, name)
    line, start = 1, 0
    for i, c in enumerate(text):
        if c == "\n":
            line += 1
        elif c == "{":
            inside_function = any(f for f, _, _ in stack)
            head = text[start:i]
            is_fn = False
            name = ""
            if not inside_function:
                head_flat = " ".join(head.split())
                # constructor initializer lists: ") : a_(x), b_{y}" ... end with ) or }
                ctor = re.search(r"\)\s*:\s*[\w:]+\s*[\(\{].*$", head_flat)
                if SIGNATURE_END.search(head_flat) or ctor:
                    if not re.search(r"\b(namespace|class|struct|enum|union)\b[^;]*$", head_flat) \
                            and not re.search(r"=\s*$", head_flat):
                        is_fn = True
                        m = re.search(r"([~\w:]+(?:operator\s*\S+)?)\s*\(", head_flat)
                        name = m.group(1) if m else "?"
            stack.append((is_fn, line, name))
            start = i + 1
        elif c == "}":
            if stack:
                is_fn, l0, name = stack.pop()
                if is_fn:
                    yield name, l0, line, line - l0 + 1
            start = i + 1
        elif c == ";":
            start = i + 1


def main(argv):
    limit, paths = 150, []
    it = iter(argv)
    for a in it:
        if a == "--limit":
            limit = int(next(it))
        else:
            paths.append(a)
    files = []
    for p in paths:
        if os.path.isdir(p):
            for root, _, names in os.walk(p):
                files += [os.path.join(root, f) for f in names if f.endswith((".cpp", ".hpp", ".h", ".cc"))]
        else:
            files.append(p)
    over = []
    for f in sorted(files):
        for name, l0, l1, count in bodies(f):
            if count > limit:
                over.append((count, f, l0, name))
    for count, f, l0, name in sorted(over, reverse=True):
        print(f"{f}:{l0}: {name}: {count} lines (limit {limit})")
    print(f"{len(over)} function(s) over {limit} lines in {len(files)} files")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
