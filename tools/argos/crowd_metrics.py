#!/usr/bin/env python3
"""Crowd metrics of a per-tick trace (docs/fidelity.md, "Where the crowd diverges").

A trace is a CSV with a line per robot per tick: tick,robot,x,y,heading,carrying,move
(ARGoS's from the tracing loop functions of tools/argos/trace/, forage's from
tools/argos/forage_trace.py; move: 0 stop, 1 left, 2 right, 3 forward, 4 back).
Prints, per window of simulated time: robots farther than 1.5 m from the nest
centre, deliveries, touching pairs (within 0.5 mm of contact) and their
overlap, and how often a robot that did not drive was moved by another body
(pushed).

  crowd_metrics.py TRACE.csv [TRACE.csv ...] [--ticks-per-second N] [--window 60]

A trace's clock is its first line, `# ticks_per_second N` (both tracers write
it); --ticks-per-second is for traces without one (16 then, CPFA-ARGoS's).
"""
import argparse
import csv
import math
import sys
from collections import defaultdict

ROBOT_RADIUS = 0.085
# Two bodies count as touching within this much of contact: forage's solver
# leaves pressed bodies exactly touching, chipmunk's keeps them 0.1-0.2 mm
# into each other (its collision slop), so "overlapping" alone would count
# ARGoS's pressed pairs and not forage's.
TOUCHING = 0.0005


def read_clock(path, fallback):
    with open(path) as handle:
        words = handle.readline().split()
    return int(float(words[2])) if words[:2] == ["#", "ticks_per_second"] and len(words) == 3 else fallback


def read_trace(path):
    ticks = defaultdict(dict)
    with open(path) as handle:
        for row in csv.DictReader(line for line in handle if not line.startswith("#")):
            ticks[int(row["tick"])][int(row["robot"])] = (
                float(row["x"]), float(row["y"]), int(row["carrying"]), int(row["move"]))
    return ticks


def metrics(ticks, ticks_per_second, window):
    rows = []
    ordered = sorted(ticks)
    per_window = ticks_per_second * window
    bins = defaultdict(lambda: defaultdict(float))
    previous = {}
    before = {}
    for tick in ordered:
        robots = ticks[tick]
        b = bins[(max(tick, 1) - 1) // per_window]  # forage traces have tick 0, ARGoS from tick 1
        b["ticks"] += 1
        positions = list(robots.values())
        b["out"] += sum(1 for x, y, _, _ in positions if math.hypot(x, y) > 1.5)
        ids = sorted(robots)
        for n, i in enumerate(ids):
            xi, yi = robots[i][0], robots[i][1]
            for j in ids[n + 1:]:
                d = math.hypot(robots[j][0] - xi, robots[j][1] - yi)
                if d < 2 * ROBOT_RADIUS + TOUCHING:
                    b["contacts"] += 1
                    if d < 2 * ROBOT_RADIUS:  # the overlap's mean is over the pairs that overlap
                        b["overlapping"] += 1
                        b["overlap"] += 2 * ROBOT_RADIUS - d
                    b["max_overlap"] = max(b["max_overlap"], 2 * ROBOT_RADIUS - d)
        for i, (x, y, carrying, move) in robots.items():
            if i in previous:
                px, py, pcarrying, pmove = previous[i]
                if pcarrying and not carrying and math.hypot(x, y) < 0.5:
                    b["delivered"] += 1
                # Not driving last tick nor the tick before (the command lag): any move is a push.
                if pmove in (0, 1, 2) and before.get(i, (0, 0, 0, 3))[3] in (0, 1, 2):
                    b["still_ticks"] += 1
                    step = math.hypot(x - px, y - py)
                    if step > 1e-4:
                        b["pushed"] += 1
                        b["pushed_distance"] += step
        before = previous
        previous = dict(robots)
    for key in sorted(bins):
        b = bins[key]
        rows.append({
            "from_s": key * window, "robots_out": b["out"] / b["ticks"], "delivered": b["delivered"],
            "contacts": b["contacts"] / b["ticks"],
            "mean_overlap_mm": 1000 * b["overlap"] / b["overlapping"] if b["overlapping"] else 0.0,
            "max_overlap_mm": 1000 * b["max_overlap"],
            "pushed_share": b["pushed"] / b["still_ticks"] if b["still_ticks"] else 0.0,
            "pushed_mm_per_tick": 1000 * b["pushed_distance"] / b["pushed"] if b["pushed"] else 0.0,
        })
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("traces", nargs="+")
    parser.add_argument("--ticks-per-second", type=int, default=None)
    parser.add_argument("--window", type=float, default=60)
    options = parser.parse_args()
    columns = ["from_s", "robots_out", "delivered", "contacts", "mean_overlap_mm", "max_overlap_mm",
               "pushed_share", "pushed_mm_per_tick"]
    writer = csv.writer(sys.stdout)
    writer.writerow(["trace"] + columns)
    for path in options.traces:
        given = options.ticks_per_second
        rate = given if given is not None else read_clock(path, 16)
        for row in metrics(read_trace(path), rate, int(options.window)):
            writer.writerow([path] + [f"{row[c]:.3f}" if isinstance(row[c], float) else row[c] for c in columns])


if __name__ == "__main__":
    main()
