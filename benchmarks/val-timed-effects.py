#!/usr/bin/env python3
"""Rewrites a domain's timed effects into the form VAL's grammar reads.

VAL's parser (pddl+.y, rule c_timed_effect) accepts only a conjunction of
literals and assignments inside (at start ...) / (at end ...); some IPC 2004
domains (airport-temporal-adl, airport-temporal-time-windows-adl) write
(at end (when C E)) and (at end (forall (?v) (when C E))). VAL logs a syntax
error, drops those effects, and answers "Bad plan description!" for every
plan. This script writes the PDDL 2.1 form with the same meaning,
(when (at end C) (at end E)) and (forall (?v) (when (at end C) (at end E))),
so VAL can check plans for these domains. Comments are dropped.
Usage: val-timed-effects.py IN.pddl OUT.pddl
"""
import re
import sys


def parse(text):
    text = re.sub(r";[^\n]*", "", text)
    tokens = re.findall(r"\(|\)|[^\s()]+", text)
    stack = [[]]
    for t in tokens:
        if t == "(":
            stack.append([])
        elif t == ")":
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(t)
    return stack[0]


def timed(spec, e):
    """(at spec e) as VAL reads it."""
    if isinstance(e, list) and e and isinstance(e[0], str):
        head = e[0].lower()
        if head == "when":
            return ["when", ["at", spec, e[1]], timed(spec, e[2])]
        if head == "forall":
            return ["forall", e[1], timed(spec, e[2])]
        if head == "and" and any(
            isinstance(x, list) and x and str(x[0]).lower() in ("when", "forall") for x in e[1:]
        ):
            return ["and"] + [timed(spec, x) for x in e[1:]]
    return ["at", spec, e]


def effect(e):
    """Rewrites the timed effects inside an action's :effect."""
    if not isinstance(e, list):
        return e
    if len(e) == 3 and isinstance(e[0], str) and e[0].lower() == "at" and e[1] in ("start", "end"):
        return timed(e[1], e[2])
    return [effect(x) for x in e]


def rewrite(e):
    """Finds every :effect (conditions are left alone)."""
    if not isinstance(e, list):
        return e
    out = []
    after_effect = False
    for x in e:
        out.append(effect(x) if after_effect else rewrite(x))
        after_effect = isinstance(x, str) and x.lower() == ":effect"
    return out


def show(e):
    return "(" + " ".join(show(x) for x in e) + ")" if isinstance(e, list) else e


def main():
    tree = parse(open(sys.argv[1]).read())
    with open(sys.argv[2], "w") as out:
        for top in tree:
            out.write(show(rewrite(top)) + "\n")


main()
