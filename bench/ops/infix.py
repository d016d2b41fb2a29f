#!/usr/bin/env python3
"""infix.py - rewrites the counting macros MUL/ADD/SUB/DIV/SQRT (src/msd_ops.h, issue 13 item 5)
into plain C operators with exactly the same evaluation tree.

    bench/ops/infix.py [--verify] [--dry-run] [ROOT]     (ROOT: the repository, default .)

Every .c and .h file under ROOT/src is rewritten: ADD(a, b) -> a + b, SUB -> -, MUL -> *,
DIV -> /, SQRT(a) -> sqrt(a). C's + - * / are left-associative, so ADD(ADD(a, b), c) becomes
a + b + c while ADD(a, ADD(b, c)) becomes a + (b + c); an argument keeps the parentheses its
precedence needs (a raw argument such as `x - y` inside MUL keeps them, `q[0]` does not), and a
call embedded in other code (a unary minus, a cast, a comparison) is parenthesised unless the
neighbouring tokens make that unnecessary. Line breaks between arguments are kept when the
equation does not fit on one line (100 columns), with continuation lines aligned under the
innermost open parenthesis or the start of the expression. Comments and strings are left alone.
Once no file uses the macros, src/msd_ops.h and its #include (with the comment above it) are
removed. Running the script again changes nothing.

Files outside src/ that still include msd_ops.h or call the macros (without defining them) are
listed, and the exit status is then 1.

--verify compiles every changed file before and after (gcc -S -O2, the library's flags) in
temporary copies of the tree and requires identical assembly: the proof that the evaluation
trees are unchanged. --dry-run writes nothing."""
import os
import re
import shutil
import subprocess
import sys
import tempfile

MACROS = {"ADD": "+", "SUB": "-", "MUL": "*", "DIV": "/", "SQRT": "sqrt"}
PREC = {"+": 4, "-": 4, "*": 5, "/": 5}
PRIMARY, UNARY, LOWEST = 10, 6, 0
WIDTH = 100
BREAK = "\x00"

TOKEN = re.compile(r"""
    (?P<ws>\s+)
  | (?P<comment>//[^\n]*|/\*.*?\*/)
  | (?P<string>"(?:\\.|[^"\\\n])*"|'(?:\\.|[^'\\\n])*')
  | (?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?[fFlLuU]*)
  | (?P<ident>[A-Za-z_]\w*)
  | (?P<op>->|\+\+|--|<<=|>>=|<<|>>|<=|>=|==|!=|&&|\|\||[-+*/%&|^!=<>]=|[-+*/%&|^~!<>=?:;,.(){}\[\]\#])
  | (?P<other>.)
""", re.S | re.X)


def tokens(text):
    """(kind, text, start) for every token, whitespace and comments included."""
    return [(m.lastgroup, m.group(), m.start()) for m in TOKEN.finditer(text)]


def code_tokens(text):
    return [t for t in tokens(text) if t[0] not in ("ws", "comment")]


# ---- parsing: a macro call into a tree ----

class Call:
    def __init__(self, name, args, start, end):
        self.name, self.args, self.start, self.end = name, args, start, end


def find_close(toks, i):
    """Index of the ')' matching the '(' at toks[i]."""
    depth = 0
    for j in range(i, len(toks)):
        kind, t, _ = toks[j]
        if kind == "op" and t in "([{":
            depth += 1
        elif kind == "op" and t in ")]}":
            depth -= 1
            if depth == 0:
                return j
    raise SyntaxError("unbalanced parentheses at offset %d" % toks[i][2])


def next_code(toks, i, step):
    while 0 <= i < len(toks) and toks[i][0] in ("ws", "comment"):
        i += step
    return i


def is_macro_at(toks, i):
    kind, t, _ = toks[i]
    if kind != "ident" or t not in MACROS:
        return False
    j = next_code(toks, i + 1, 1)
    if j >= len(toks) or toks[j][1] != "(":
        return False
    p = next_code(toks, i - 1, -1)
    return not (p >= 0 and toks[p][1] in (".", "->", "#"))


def parse_segment(text, toks, lo, hi):
    """The tokens lo..hi-1 as a list of pieces: strings (raw text) and Calls."""
    pieces, i, raw_start = [], lo, toks[lo][2] if lo < hi else 0
    while i < hi:
        if is_macro_at(toks, i):
            if toks[i][2] > raw_start:
                pieces.append(text[raw_start:toks[i][2]])
            call, i = parse_call(text, toks, i)
            pieces.append(call)
            raw_start = toks[i - 1][2] + len(toks[i - 1][1])
        else:
            i += 1
    end = toks[hi - 1][2] + len(toks[hi - 1][1]) if hi > lo else raw_start
    if end > raw_start:
        pieces.append(text[raw_start:end])
    return pieces


def parse_call(text, toks, i):
    name = toks[i][1]
    open_i = next_code(toks, i + 1, 1)
    close_i = find_close(toks, open_i)
    args, depth, start = [], 0, open_i + 1
    for j in range(open_i + 1, close_i):
        kind, t, _ = toks[j]
        if kind == "op" and t in "([{":
            depth += 1
        elif kind == "op" and t in ")]}":
            depth -= 1
        elif kind == "op" and t == "," and depth == 0:
            args.append(parse_segment(text, toks, start, j))
            start = j + 1
    args.append(parse_segment(text, toks, start, close_i))
    want = 1 if name == "SQRT" else 2
    if len(args) != want:
        raise SyntaxError("%s with %d arguments at offset %d" % (name, len(args), toks[i][2]))
    end = toks[close_i][2] + 1
    return Call(name, args, toks[i][2], end), close_i + 1


# ---- rendering ----

def squash(s):
    """Whitespace with a newline becomes one break marker; other runs stay as they are."""
    return re.sub(r"[ \t]*\n\s*", BREAK, s)


def raw_precedence(s):
    """Precedence of the expression in raw text s (no macro calls left at its top level)."""
    toks = code_tokens(s.replace(BREAK, "\n"))
    if not toks:
        return PRIMARY
    depth, lowest, prev = 0, PRIMARY, None
    for kind, t, _ in toks:
        if kind == "op" and t in "([{":
            depth += 1
        elif kind == "op" and t in ")]}":
            depth -= 1
        elif depth == 0 and kind == "op":
            operand_before = prev is not None and (
                prev[0] in ("ident", "number", "string") or prev[1] in (")", "]"))
            if t in ("+", "-", "*", "/", "%") and operand_before:
                lowest = min(lowest, PREC.get(t, 5))
            elif t in ("+", "-", "*", "&", "!", "~", "++", "--") and not operand_before:
                lowest = min(lowest, UNARY)
            elif t in (".", "->"):
                pass
            else:
                lowest = LOWEST
        if depth == 0 and kind == "op" and t == ")" and prev is not None:
            pass
        prev = (kind, t)
    # a cast: ( type ) operand at the top level
    if lowest == PRIMARY and toks[0][1] == "(":
        close = find_close(toks, 0)
        if close != len(toks) - 1:
            lowest = UNARY if toks[close + 1][1] not in ("[", "(", ".", "->") else lowest
    return lowest


def strip_ws(s):
    return s.strip(" \t").strip(BREAK + " \t")


def render_arg(pieces):
    """(text, precedence) of one argument."""
    solid = [k for k, p in enumerate(pieces) if isinstance(p, Call) or code_tokens(p)]
    if len(solid) == 1 and isinstance(pieces[solid[0]], Call):
        k = solid[0]
        lead, trail = "".join(pieces[:k]), "".join(pieces[k + 1:])
        text, prec = render_call(pieces[k])
        lead = squash(lead).strip(" \t")
        trail = squash(trail).rstrip(" \t")
        if lead and lead != BREAK:
            lead = lead.lstrip(BREAK) + ("" if lead.endswith(BREAK) else " ")
        return lead + text + trail, prec
    out = []
    for k, p in enumerate(pieces):
        if isinstance(p, Call):
            following = pieces[k + 1] if k + 1 < len(pieces) else ""
            out.append(embed(p, "".join(out), following if isinstance(following, str) else "x"))
        else:
            out.append(squash(p))
    text = "".join(out)
    lead = text[: len(text) - len(text.lstrip(" \t" + BREAK))]
    trail = text[len(text.rstrip(" \t" + BREAK)):]
    core = text.strip(" \t" + BREAK)
    return (lead.replace(" ", "").replace("\t", "") + core + trail.replace(" ", "").replace("\t", ""),
            raw_precedence(core))


def wrap(text, prec, need, strict):
    if prec < need or (strict and prec == need):
        return "(" + text + ")"
    return text


def render_call(c):
    if c.name == "SQRT":
        text, _ = render_arg(c.args[0])
        return "sqrt(" + text.strip(" \t") + ")", PRIMARY
    op = MACROS[c.name]
    p = PREC[op]
    (lt, lp), (rt, rp) = render_arg(c.args[0]), render_arg(c.args[1])
    lt, rt = lt.strip(" \t"), rt.strip(" \t")
    left = wrap(lt.strip(BREAK), lp, p, False)
    # a break before the right operand (the original had a newline after the comma) moves to
    # after the operator
    brk = BREAK if lt.endswith(BREAK) or rt.startswith(BREAK) else " "
    right = wrap(rt.strip(BREAK), rp, p, True)
    return left + " " + op + brk + right, p


SAFE_BEFORE = {"=", "(", ",", "{", "[", "?", ":", ";", "return", "+=", "-=", "*=", "/="}
SAFE_AFTER = {";", ")", ",", "}", "]", ":", "?"}


def embed(call, before, after):
    """A call inside the raw text of an argument: rendered, parenthesised unless it is a whole
    argument of a function call or of a subscript (between '(' or ',' and ')' or ',')."""
    text, prec = render_call(call)
    b = code_tokens(before.replace(BREAK, "\n"))
    a = code_tokens(after.replace(BREAK, "\n"))
    whole = b and b[-1][1] in ("(", ",", "[") and a and a[0][1] in (")", ",", "]")
    return text if prec == PRIMARY or whole else "(" + text + ")"


# ---- layout: break markers into newlines with indentation ----

def layout(rendered, start_col, prefix_len, suffix_len, keep_breaks):
    one_line = re.sub(BREAK, " ", rendered)
    one_line = re.sub(r"\( ", "(", one_line)
    if not keep_breaks and prefix_len + len(one_line) + suffix_len <= WIDTH:
        return one_line
    out, col, stack = [], start_col, []
    toks = re.split("(" + BREAK + "|[()])", rendered)
    for t in toks:
        if t == BREAK:
            while out and out[-1].endswith(" "):
                out[-1] = out[-1][:-1]
            indent = stack[-1] if stack else start_col
            out.append("\n" + " " * indent)
            col = indent
            continue
        if t == "(":
            stack.append(col + 1)
        elif t == ")":
            if stack:
                stack.pop()
        if col == (stack[-1] if stack else start_col) and out and out[-1].startswith("\n"):
            t = t.lstrip(" ")
        out.append(t)
        col += len(t)
    return "".join(out)


# ---- one file ----

def convert_text(text):
    toks = tokens(text)
    out, last, i = [], 0, 0
    while i < len(toks):
        if not is_macro_at(toks, i):
            i += 1
            continue
        call, j = parse_call(text, toks, i)
        if in_directive(text, call.start):
            line = text.count("\n", 0, call.start) + 1
            raise SyntaxError("line %d: %s in a preprocessor directive: a macro's parameters are "
                              "not parenthesised there; rewrite it by hand" % (line, call.name))
        p = next_code(toks, i - 1, -1)
        q = next_code(toks, j, 1)
        before = toks[p][1] if p >= 0 else ";"
        after = toks[q][1] if q < len(toks) else ";"
        compound = compound_target(toks, p, call) if before == "=" and after == ";" else None
        if compound is not None:
            # x = ADD(x, e) -> x += e: the same tree (C11 6.5.16.2: x is evaluated once)
            right, _ = render_arg(call.args[1])
            rendered = MACROS[call.name] + "= " + right.strip(" \t").lstrip(BREAK)
            out.append(text[last:toks[p][2]])
            last = toks[p][2]
            call.start = toks[p][2]
            indent = call.start - (text.rfind("\n", 0, call.start) + 1) + 3
        else:
            rendered, prec = render_call(call)
            if prec != PRIMARY and (before not in SAFE_BEFORE or after not in SAFE_AFTER):
                rendered = "(" + rendered + ")"
            indent = None
        line_start = text.rfind("\n", 0, call.start) + 1
        start_col = call.start - line_start
        line_end = text.find("\n", call.end)
        line_end = len(text) if line_end < 0 else line_end
        extent = text[call.start:call.end]
        keep = "//" in extent
        rendered = layout(rendered, start_col if indent is None else indent, start_col,
                          line_end - call.end, keep)
        out.append(text[last:call.start])
        out.append(rendered)
        last = call.end
        i = j
    out.append(text[last:])
    return "".join(out)


def walk(pieces):
    """Every piece of an argument, nested calls' arguments included."""
    for p in pieces:
        yield p
        if isinstance(p, Call):
            for a in p.args:
                yield from walk(a)


def compound_target(toks, eq, call):
    """For `x = OP(x, e);` as a statement, with x free of calls and side effects: x's tokens
    (the statement is then written x OP= e); else None."""
    if call.name == "SQRT":
        return None
    i = eq - 1
    lhs = []
    while i >= 0 and toks[i][1] not in (";", "{", "}"):
        if toks[i][0] not in ("ws", "comment"):
            lhs.append(toks[i][1])
        i -= 1
    lhs.reverse()
    first = call.args[0]
    if len(first) != 1 or not isinstance(first[0], str):
        first = [p for p in first if isinstance(p, Call) or p.strip()]
        if len(first) != 1 or not isinstance(first[0], str):
            return None
    second = call.args[1]
    if any(isinstance(p, Call) and p.name == "SQRT" for p in walk(second)) or any(
            re.search(r"[\w\]\)]\s*\(", p) for p in walk(second) if isinstance(p, str)):
        return None  # a call on the right: x += f() would load x after the call, not before
    arg = [t[1] for t in code_tokens(first[0])]
    if not lhs or lhs != arg or any(t in ("(", "++", "--", "=", ",", "?", ")") for t in lhs):
        return None
    return lhs


OPS_INCLUDE = re.compile(
    r'(?:/\*(?:(?!\*/).)*?(?:MSD_COUNT_OPS|[Oo]peration counting)(?:(?!\*/).)*\*/\n)?'
    r'[ \t]*#[ \t]*include[ \t]*"msd_ops\.h"[^\n]*\n', re.S)


def drop_ops_include(text):
    """Without #include "msd_ops.h" (and the comment on it); one blank line stays."""
    m = OPS_INCLUDE.search(text)
    if not m:
        return text
    before, after = text[:m.start()], text[m.end():]
    if before.endswith("\n\n") and after.startswith("\n"):
        after = after[1:]
    return before + after


def in_directive(text, pos):
    """Whether pos lies in a preprocessor directive (a #define's body, say)."""
    start = text.rfind("\n", 0, pos) + 1
    while start > 1 and text[start - 2] == "\\":
        start = text.rfind("\n", 0, start - 1) + 1
    return text[start:pos].lstrip().startswith("#")


def uses_macros(text):
    toks = tokens(text)
    return any(is_macro_at(toks, i) for i in range(len(toks)))


def sources(root):
    for d, _, files in os.walk(os.path.join(root, "src")):
        for f in sorted(files):
            if f.endswith((".c", ".h")) and f != "msd_ops.h":
                yield os.path.join(d, f)


def convert_tree(root):
    """{path: new text} of the files that change (msd_ops.h: None = removed)."""
    changes = {}
    for path in sources(root):
        with open(path) as f:
            old = f.read()
        new = convert_text(old)
        if uses_macros(new):
            raise SyntaxError("%s: macros left after conversion" % path)
        changes[path] = new
    ops_h = os.path.join(root, "src", "msd_ops.h")
    for path, new in changes.items():
        changes[path] = drop_ops_include(new)
    if os.path.exists(ops_h):
        changes[ops_h] = None
    result = {}
    for path, new in changes.items():
        if new is None:
            result[path] = None
            continue
        with open(path) as f:
            if f.read() != new:
                result[path] = new
    return result


def compile_tree(tree, files, cc):
    asm = {}
    for path in files:
        src = os.path.join(tree, path)
        cmd = [cc, "-std=c11", "-O2", "-g0", "-S", "-ffp-contract=off", "-DMSD_MAX_LINKS=16",
               "-I", os.path.join(tree, "include"), "-I", os.path.dirname(src),
               "-I", os.path.join(tree, "src"), "-o", "-", src]
        asm[path] = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return asm


def verify(root, changes):
    """Identical assembly before and after, for every changed .c file and every .c file that
    includes a changed header (all of src/ when a header changed)."""
    cc = os.environ.get("CC", "cc")
    rel = [os.path.relpath(p, root) for p in changes]
    header_changed = any(p.endswith(".h") for p in rel)
    cfiles = [os.path.relpath(p, root) for p in sources(root) if p.endswith(".c")]
    if not header_changed:
        cfiles = [p for p in rel if p.endswith(".c")]
    with tempfile.TemporaryDirectory() as tmp:
        before, after = os.path.join(tmp, "before"), os.path.join(tmp, "after")
        for d in (before, after):
            shutil.copytree(os.path.join(root, "src"), os.path.join(d, "src"))
            shutil.copytree(os.path.join(root, "include"), os.path.join(d, "include"))
        for path, new in changes.items():
            target = os.path.join(after, os.path.relpath(path, root))
            if new is None:
                os.remove(target)
            else:
                with open(target, "w") as f:
                    f.write(new)
        a, b = compile_tree(before, cfiles, cc), compile_tree(after, cfiles, cc)
    bad = [p for p in cfiles if a[p] != b[p]]
    for p in bad:
        print("infix.py: %s compiles to different code after the rewrite" % p, file=sys.stderr)
    return not bad, len(cfiles)


def main(argv):
    args = [a for a in argv if not a.startswith("--")]
    root = args[0] if args else "."
    changes = convert_tree(root)
    if "--verify" in argv and changes:
        ok, n = verify(root, changes)
        if not ok:
            return 1
        print("infix.py: %d files compile to identical assembly before and after" % n)
    if "--dry-run" in argv:
        for p in sorted(changes):
            print("would %s %s" % ("remove" if changes[p] is None else "rewrite", p))
        return 0
    for path, new in sorted(changes.items()):
        if new is None:
            os.remove(path)
            print("removed %s" % path)
        else:
            with open(path, "w") as f:
                f.write(new)
            print("rewrote %s" % path)
    if not changes:
        print("infix.py: nothing to rewrite")
    left = outside_uses(root)
    for path in left:
        print("infix.py: %s still uses msd_ops.h or its macros (outside src/: by hand)" % path,
              file=sys.stderr)
    return 1 if left else 0


def outside_uses(root):
    """Files outside src/ that include msd_ops.h or call its macros."""
    found = []
    for d, dirs, files in os.walk(root):
        dirs[:] = [x for x in dirs if not x.startswith((".", "build")) and
                   os.path.join(d, x) != os.path.join(root, "src")]
        for f in files:
            if f.endswith((".c", ".h", ".cc")) and not (d.endswith("ops") and f == "infix.py"):
                path = os.path.join(d, f)
                with open(path, errors="replace") as fh:
                    text = fh.read()
                own = re.search(r"#\s*define\s+(MUL|ADD|SUB|DIV|SQRT)\(", text)
                if '"msd_ops.h"' in text or (uses_macros(text) and not own):
                    found.append(path)
    return found


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
