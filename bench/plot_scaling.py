#!/usr/bin/env python3
"""Draws the scaling series as an SVG: each series' cost relative to its smallest size, against
the size on a log scale, with the 1.3x bound the goal sets.

    cargo bench -p profeta-bench --bench scaling | bench/plot_scaling.py > docs/scaling.svg
    bench/instructions.sh --scaling | bench/plot_scaling.py > scaling.svg

Reads either table from standard input (Python 3 standard library only)."""

import math
import re
import sys

WIDTH, HEIGHT = 640, 360
LEFT, RIGHT, TOP, BOTTOM = 60, 170, 30, 50
BOUND = 1.3
COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"]


# instructions.sh's names for the series, and what the bench calls them.
NAMES = {
    "distinct": "plans, distinct triggers",
    "functor": "plans, one functor",
    "same": "same fact",
    "any": "a different fact",
}


def series(text):
    """(name, [(size, ratio)]) for each series in the bench's or instructions.sh's output."""
    found, name = [], None
    for line in text.splitlines():
        heading = re.match(r"^(Plan library, .*|Belief base, .*):", line)
        short = re.match(r"^(distinct|functor|same|any)\s+size", line)
        if heading or short:
            name = (heading or short).group(1)
            if name.startswith("Belief base"):
                found += [("same fact", []), ("a different fact", [])]
            else:
                found.append((NAMES.get(name, name.replace("Plan library, ", "plans, ")), []))
            continue
        if name is None:
            continue
        ratios = [float(r) for r in re.findall(r"([0-9.]+)x", line)]
        numbers = re.findall(r"^\s*([0-9]+)\s", line)
        if not numbers or not ratios:
            continue
        size = int(numbers[0])
        if name.startswith("Belief base") and len(ratios) == 2:
            found[-2][1].append((size, ratios[0]))
            found[-1][1].append((size, ratios[1]))
        elif not name.startswith("Belief base"):
            found[-1][1].append((size, ratios[-1]))
    return [(n, points) for n, points in found if points]


def svg(all_series, title):
    sizes = [s for _, points in all_series for s, _ in points]
    ratios = [r for _, points in all_series for _, r in points] + [BOUND]
    x0, x1 = math.log10(min(sizes)), math.log10(max(sizes))
    y0, y1 = min(0.8, min(ratios)), max(1.5, max(ratios) + 0.1)

    def x(size):
        return LEFT + (math.log10(size) - x0) / (x1 - x0) * (WIDTH - LEFT - RIGHT)

    def y(ratio):
        return HEIGHT - BOTTOM - (ratio - y0) / (y1 - y0) * (HEIGHT - TOP - BOTTOM)

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{HEIGHT}" '
        f'font-family="sans-serif" font-size="12">',
        f'<rect width="{WIDTH}" height="{HEIGHT}" fill="white"/>',
        f'<text x="{LEFT}" y="18">{title}, relative to the smallest size</text>',
    ]
    for power in range(int(x0), int(x1) + 1):
        px = x(10**power)
        out.append(f'<line x1="{px:.1f}" y1="{TOP}" x2="{px:.1f}" y2="{HEIGHT - BOTTOM}" '
                   'stroke="#ddd"/>')
        out.append(f'<text x="{px:.1f}" y="{HEIGHT - BOTTOM + 16}" text-anchor="middle">'
                   f'{10**power:,}</text>')
    tick = 0.8
    while tick <= y1 + 1e-9:
        py = y(tick)
        out.append(f'<line x1="{LEFT}" y1="{py:.1f}" x2="{WIDTH - RIGHT}" y2="{py:.1f}" '
                   'stroke="#eee"/>')
        out.append(f'<text x="{LEFT - 6}" y="{py + 4:.1f}" text-anchor="end">{tick:.1f}x</text>')
        tick = round(tick + 0.1, 1)
    out.append(f'<line x1="{LEFT}" y1="{y(BOUND):.1f}" x2="{WIDTH - RIGHT}" y2="{y(BOUND):.1f}" '
               'stroke="black" stroke-dasharray="5,4"/>')
    out.append(f'<text x="{LEFT + 6}" y="{y(BOUND) - 5:.1f}">goal: at most {BOUND}x</text>')
    out.append(f'<text x="{(LEFT + WIDTH - RIGHT) / 2}" y="{HEIGHT - 12}" text-anchor="middle">'
               'plans in the library, or facts in the belief base</text>')
    for i, (name, points) in enumerate(all_series):
        colour = COLOURS[i % len(COLOURS)]
        path = " ".join(f"{x(s):.1f},{y(r):.1f}" for s, r in points)
        out.append(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="2"/>')
        for s, r in points:
            out.append(f'<circle cx="{x(s):.1f}" cy="{y(r):.1f}" r="3" fill="{colour}"/>')
        ly = TOP + 20 + 18 * i
        out.append(f'<line x1="{WIDTH - RIGHT + 6}" y1="{ly + 60}" x2="{WIDTH - RIGHT + 24}" '
                   f'y2="{ly + 60}" stroke="{colour}" stroke-width="2"/>')
        out.append(f'<text x="{WIDTH - RIGHT + 28}" y="{ly + 64}">{name}</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def main():
    text = sys.stdin.read()
    found = series(text)
    if not found:
        sys.exit("plot_scaling: no scaling table on standard input "
                 "(pipe `cargo bench -p profeta-bench --bench scaling` into it)")
    counted = "instructions/iteration" in text
    title = "Instructions per loop iteration" if counted else "Time per event or lookup"
    sys.stdout.write(svg(found, title))


if __name__ == "__main__":
    main()
