#!/usr/bin/env python3
"""Can a generated quadcopter mission fly two patterns at all?

Usage: scripts/quad_pattern_pairs.py PROBLEM.pddl   (from `tplan gen quadcopter [--variant recharge]`)

An optimistic check of every ordered pair of patterns: take off at the start waypoint, fly directly to the
first pattern's entry, fly it (waiting only for its window to open), fly directly to the second, fly it, land.
Hover and relocalisation are left out and confusion is ignored, so a pair that fails here fails in every plan.
Without a recharge, the pair must fit the battery and the flight time (when the problem has one); with one
recharge (the `recharge` variant: land after the first pattern, recharge, take off again), each leg must fit the
battery and the second pattern must still end inside its window. Prints counts and the closest misses.
"""
import itertools
import re
import sys

text = open(sys.argv[1]).read()


def table(pattern):
    return {m.group(1): float(m.group(2)) for m in re.finditer(pattern, text)}


def scalar(name, default=None):
    m = re.search(r"\(= \(%s\) ([\d.]+)\)" % name, text)
    return float(m.group(1)) if m else default


time_for = table(r"\(= \(timeFor (\S+)\) ([\d.]+)\)")
battery_for = table(r"\(= \(batteryRequired (\S+)\) ([\d.]+)\)")
begin = {m.group(2): m.group(1) for m in re.finditer(r"\(beginAt (\S+) (\S+)\)", text)}
end = {m.group(2): m.group(1) for m in re.finditer(r"\(endAt (\S+) (\S+)\)", text)}
fly_time = {(m.group(1), m.group(2)): float(m.group(3))
            for m in re.finditer(r"\(= \(flyTime (\S+) (\S+)\) ([\d.]+)\)", text)}
fly_battery = {(m.group(1), m.group(2)): float(m.group(3))
               for m in re.finditer(r"\(= \(flyBattery (\S+) (\S+)\) ([\d.]+)\)", text)}
closes = {m.group(2): float(m.group(1)) for m in re.finditer(r"\(at ([\d.]+) \(not \(active (\S+)\)\)\)", text)}
opens = {m.group(2): float(m.group(1)) for m in re.finditer(r"\(at ([\d.]+) \(active (\S+)\)\)", text)}
flight_time = scalar("flightTime", float("inf"))
capacity = scalar("batteryCapacity", scalar("batteryLevel"))
battery = scalar("batteryLevel")
take_off, take_off_battery = scalar("takeOffTime"), scalar("takeOffBattery")
land, land_battery = scalar("landTime"), scalar("landBattery")
recharge = scalar("rechargeTime")
init = text[text.index(":init"):]
start = re.search(r"\(at ([^\s()]+)\)", init).group(1)


def fly(a, b):
    return (0.0, 0.0) if a == b else (fly_time.get((a, b), float("inf")), fly_battery.get((a, b), float("inf")))


def pattern(t, at, p):
    """Fly from `at` to p's entry at time t and fly p: (end time, battery used), or None past its window."""
    d, b = fly(at, begin[p])
    t = max(t + d, opens.get(p, 0.0) - time_for[p]) + time_for[p]
    if t >= closes.get(p, float("inf")):
        return None
    return t, b + battery_for[p]


pairs = list(itertools.permutations(time_for, 2))
windows_ok, feasible, min_time, min_battery = 0, 0, float("inf"), float("inf")
recharged_ok, closest_miss = 0, float("inf")
for p, q in pairs:
    first = pattern(take_off, start, p)
    if first is None:
        continue
    t1, b1 = first
    second = pattern(t1, end[p], q)
    if second is not None:
        t2, b2 = second
        t2 += land
        used = take_off_battery + b1 + b2 + land_battery
        windows_ok += 1
        min_time, min_battery = min(min_time, t2), min(min_battery, used)
        feasible += t2 <= flight_time and used <= battery
    if recharge is not None and take_off_battery + b1 + land_battery <= battery:
        t = t1 + land + recharge + take_off
        d, b = fly(end[p], begin[q])
        t = max(t + d, opens.get(q, 0.0) - time_for[q]) + time_for[q]
        if take_off_battery + b + battery_for[q] + land_battery <= capacity:
            closest_miss = min(closest_miss, t - closes.get(q, float("inf")))
            recharged_ok += t < closes.get(q, float("inf"))
print(f"{len(pairs)} ordered pairs; {windows_ok} meet both windows without a recharge, needing at least "
      f"{min_time:.0f} s (limit {flight_time:.0f}) and {min_battery:.2f} battery (have {battery:.0f}); "
      f"{feasible} feasible")
if recharge is not None:
    print(f"with one recharge of {recharge:.0f} s: {recharged_ok} feasible; the closest second pattern ends "
          f"{closest_miss:.0f} s after its window closes")
