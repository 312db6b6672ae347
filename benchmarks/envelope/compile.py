#!/usr/bin/env python3
"""Compile timed initial literals away into an envelope, the IPC 2004 way.

For every problem of the IPC 2004 time-window sets (or the sets given), write
a domain and a problem without timed initial literals:

- a wrapper action `tl-envelope` (duration at least the last literal's time)
  whose start adds `(tl-running)`, which every action of the domain needs at
  its start and over all, and whose end (after every helper has fired) adds
  `(tl-finished)`, which the goal needs: all work happens inside it;
- per distinct literal time T a helper `tl-at-K` of duration exactly T whose
  end has the literals of that time as effects;
- a short clip `tl-clip` (duration 0.01) that opens `(tl-open)` for the
  helpers' and the envelope's starts, so they all start within 0.01 of one
  another: the literals happen at their times (to within 0.01) after the
  envelope starts.

The objects the literals name become constants of the compiled domain (one
domain file per problem), and leave the problem's `:objects`.

Usage: compile.py OUT [SET ...]
  OUT  folder to write `<set>-envelope/` folders into (not the repository)
  SET  corpus folders (default: the IPC 2004 time-window sets under
       $TPLAN_CORPUS or ../shared/benchmarks)
Each output folder has a `pairs.tsv` (`problem<TAB>domain`), as the corpus.
Python 3 standard library only.
"""

import os
import sys

DEFAULT_SETS = [
    "ipc2004-temporal/satellite-time-time-windows-strips",
    "ipc2004-temporal/satellite-complex-time-windows-strips",
    "ipc2004-temporal/airport-temporal-time-windows-adl",
    "ipc2004-temporal/pipesworld-no-tankage-temporal-deadlines-strips",
    "ipc2004-temporal/umts-flaw-temporal-time-windows-strips",
]

CLIP = "0.01"


def tokens(text):
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c == ";":
            while i < n and text[i] != "\n":
                i += 1
        elif c in "()":
            out.append(c)
            i += 1
        elif c.isspace():
            i += 1
        else:
            j = i
            while j < n and not text[j].isspace() and text[j] not in "();":
                j += 1
            out.append(text[i:j])
            i = j
    return out


def parse(text):
    """The s-expression of a PDDL file (lists of lists and strings)."""
    stack = [[]]
    for t in tokens(text):
        if t == "(":
            stack.append([])
        elif t == ")":
            if len(stack) < 2:
                raise ValueError("unbalanced ')'")
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(t)
    if len(stack) != 1 or len(stack[0]) != 1:
        raise ValueError("unbalanced parentheses")
    return stack[0][0]


def flat(e):
    if isinstance(e, str):
        return e
    return "(" + " ".join(flat(x) for x in e) + ")"


def show(tree):
    """A file: `(define`, then each top-level section flat on its own line
    (VAL's parser rejects some multi-line layouts of the airport domain
    that other readers accept; one line per section it reads)."""
    return "(define\n" + "\n".join(" " + flat(x) for x in tree[1:]) + ")"


def low(x):
    return x.lower() if isinstance(x, str) else x


def section(tree, key):
    for e in tree:
        if isinstance(e, list) and e and low(e[0]) == key:
            return e
    return None


def typed(items):
    """A typed list as (name, type) pairs (type `object` when untyped)."""
    out, names = [], []
    i = 0
    while i < len(items):
        if items[i] == "-":
            t = items[i + 1]
            out.extend((n, t) for n in names)
            names = []
            i += 2
        else:
            names.append(items[i])
            i += 1
    out.extend((n, "object") for n in names)
    return out


def untyped(pairs):
    out = []
    for n, t in pairs:
        out += [n, "-", t] if not isinstance(t, str) or t != "object" else [n]
    return out


def atoms(e):
    if isinstance(e, str):
        return {low(e)}
    s = set()
    for x in e:
        s |= atoms(x)
    return s


def compile_pair(domain, problem):
    """The compiled (domain, problem) trees, or None when there is no TIL."""
    init = section(problem, ":init")
    tils = [e for e in init[1:] if isinstance(e, list) and e and low(e[0]) == "at"
            and len(e) == 3 and not isinstance(e[1], list)]
    if not tils:
        return None
    times = sorted({float(e[1]) for e in tils})
    group = {t: k for k, t in enumerate(times)}
    by_time = {k: [] for k in range(len(times))}
    for e in tils:
        by_time[group[float(e[1])]].append(e[2])
    # Objects the literals name become domain constants.
    objs_sec = section(problem, ":objects")
    objects = typed(objs_sec[1:]) if objs_sec else []
    named = set()
    for e in tils:
        named |= atoms(e[2])
    moved = [(n, t) for n, t in objects if low(n) in named]
    moved_names = {low(n) for n, _ in moved}

    dom = [x for x in domain]
    req = section(dom, ":requirements")
    if req is None:
        req = [":requirements"]
        dom.insert(2, req)
    flags = [r for r in req[1:] if low(r) != ":timed-initial-literals"]
    for f in (":durative-actions", ":duration-inequalities"):
        if f not in [low(r) for r in flags]:
            flags.append(f)
    req[1:] = flags
    if moved:
        const = section(dom, ":constants")
        if const is None:
            const = [":constants"]
            at = max(dom.index(s) for s in (section(dom, ":requirements"), section(dom, ":types")) if s is not None)
            dom.insert(at + 1, const)
        have = {low(n) for n, _ in typed(const[1:])}
        const[1:] = const[1:] + untyped([(n, t) for n, t in moved if low(n) not in have])
    preds = section(dom, ":predicates")
    new_preds = [["tl-idle"], ["tl-open"], ["tl-running"], ["tl-finished"]]
    for k in range(len(times)):
        new_preds += [["tl-pending-%d" % k], ["tl-fired-%d" % k]]
    preds.extend(new_preds)
    for e in dom:
        if not isinstance(e, list) or not e:
            continue
        head = low(e[0])
        if head == ":action":
            i = next((j for j, x in enumerate(e) if low(x) == ":precondition"), None)
            if i is None:
                e[2:2] = [":precondition", ["tl-running"]]
            else:
                e[i + 1] = ["and", ["tl-running"], e[i + 1]]
        elif head == ":durative-action":
            i = next((j for j, x in enumerate(e) if low(x) == ":condition"), None)
            guard = [["at", "start", ["tl-running"]], ["over", "all", ["tl-running"]]]
            if i is None:
                e[2:2] = [":condition", ["and"] + guard]
            else:
                e[i + 1] = ["and"] + guard + [e[i + 1]]
    last = "%g" % times[-1]
    dom.append([":durative-action", "tl-clip", ":parameters", [],
                ":duration", ["=", "?duration", CLIP],
                ":condition", ["at", "start", ["tl-idle"]],
                ":effect", ["and", ["at", "start", ["not", ["tl-idle"]]],
                            ["at", "start", ["tl-open"]], ["at", "end", ["not", ["tl-open"]]]]])
    dom.append([":durative-action", "tl-envelope", ":parameters", [],
                ":duration", [">=", "?duration", last],
                ":condition", ["and", ["at", "start", ["tl-open"]]]
                + [["at", "end", ["tl-fired-%d" % k]] for k in range(len(times))],
                ":effect", ["and", ["at", "start", ["tl-running"]],
                            ["at", "end", ["not", ["tl-running"]]], ["at", "end", ["tl-finished"]]]])
    for k, t in enumerate(times):
        effects = [["at", "end", lit] for lit in by_time[k]]
        dom.append([":durative-action", "tl-at-%d" % k, ":parameters", [],
                    ":duration", ["=", "?duration", "%g" % t],
                    ":condition", ["and", ["at", "start", ["tl-open"]],
                                   ["at", "start", ["tl-pending-%d" % k]]],
                    ":effect", ["and", ["at", "start", ["not", ["tl-pending-%d" % k]]],
                                ["at", "end", ["tl-fired-%d" % k]]] + effects])

    prob = [x for x in problem]
    if objs_sec is not None:
        objs_sec[1:] = untyped([(n, t) for n, t in objects if low(n) not in moved_names])
    init[1:] = [e for e in init[1:] if not any(e is x for x in tils)]
    init.append(["tl-idle"])
    init.extend(["tl-pending-%d" % k] for k in range(len(times)))
    goal = section(prob, ":goal")
    goal[1] = ["and", ["tl-finished"], goal[1]]
    return dom, prob


def corpus():
    return os.environ.get("TPLAN_CORPUS") or os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared", "benchmarks")


def pairs(folder):
    with open(os.path.join(folder, "pairs.tsv")) as f:
        rows = [l.rstrip("\n").split("\t") for l in f if l.strip()]
    return [(r[0], r[1]) for r in rows[1:] if len(r) >= 2]


def main(argv):
    if len(argv) < 2 or argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(argv) >= 2 else 2
    out = argv[1]
    sets = argv[2:] or [os.path.join(corpus(), s) for s in DEFAULT_SETS]
    for folder in sets:
        name = os.path.basename(os.path.normpath(folder)) + "-envelope"
        target = os.path.join(out, name)
        os.makedirs(target, exist_ok=True)
        rows = []
        for prob_file, dom_file in pairs(folder):
            with open(os.path.join(folder, dom_file)) as f:
                domain = parse(f.read())
            with open(os.path.join(folder, prob_file)) as f:
                problem = parse(f.read())
            compiled = compile_pair(domain, problem)
            if compiled is None:
                print("%s/%s: no timed initial literal, skipped" % (folder, prob_file), file=sys.stderr)
                continue
            stem = os.path.splitext(prob_file)[0]
            dname = "domain-%s.pddl" % stem
            with open(os.path.join(target, dname), "w") as f:
                f.write(show(compiled[0]) + "\n")
            with open(os.path.join(target, prob_file), "w") as f:
                f.write(show(compiled[1]) + "\n")
            rows.append((prob_file, dname))
        with open(os.path.join(target, "pairs.tsv"), "w") as f:
            f.write("#problem\tdomain\n")
            for p, d in rows:
                f.write("%s\t%s\n" % (p, d))
        print("%s: %d problems" % (target, len(rows)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
