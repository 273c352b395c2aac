#!/usr/bin/env python3
"""Holds a report page, as headless Chromium rendered it, to copvk eval's JSON.

Usage: check_report.py DUMPED_DOM.html EVAL.json SCREENSHOT.png CHROMIUM_STDERR
- every summary row's and every segment row's cells carry (data-key, data-value) equal to
  eval.json's number for that key, and show it rounded as the page's table says;
- every summary group and every segment of eval.json is on the page;
- the screenshot is not blank (a good share of its pixels differ from the background);
- Chromium logged no console message and no failed load.
"""
import html.parser
import json
import math
import struct
import sys
import zlib

dom_file, eval_file, png_file, log_file = sys.argv[1:5]
problems = []

# key -> (scale, decimals) as the page shows them
SHOWN = {"segments": (1, 0), "add_m": (100, 2), "add_success.0": (100, 1),
         "add_success.1": (100, 1), "add_success.2": (100, 1), "rotation_deg": (1, 2),
         "translation_cm": (1, 2), "iou": (100, 1), "sca": (100, 1)}
SEGMENT_SHOWN = dict(SHOWN, **{"add_success.2": (100, 0)})


class Rows(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.rows, self.row, self.cell = [], None, None

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "tr" and ("data-group" in attrs or "data-segment" in attrs):
            self.row = {"attrs": attrs, "cells": []}
        elif tag == "td" and self.row is not None and "data-key" in attrs:
            self.cell = {"key": attrs["data-key"], "value": attrs["data-value"], "text": ""}

    def handle_data(self, data):
        if self.cell is not None:
            self.cell["text"] += data

    def handle_endtag(self, tag):
        if tag == "td" and self.cell is not None:
            self.row["cells"].append(self.cell)
            self.cell = None
        elif tag == "tr" and self.row is not None:
            self.rows.append(self.row)
            self.row = None


def lookup(record, key):
    name, _, index = key.partition(".")
    value = record.get(name)
    if index and value is not None:
        value = value[int(index)]
    if isinstance(value, bool):
        value = 1.0 if value else 0.0
    return value


def compare(where, record, cells, shown):
    if not cells:
        problems.append(f"{where}: no cells with data")
    for c in cells:
        expected = lookup(record, c["key"])
        if expected is None:
            if c["value"] != "null":
                problems.append(f"{where} {c['key']}: page {c['value']}, eval.json null")
            continue
        value = float(c["value"])
        if not math.isclose(value, expected, rel_tol=1e-12, abs_tol=1e-15):
            problems.append(f"{where} {c['key']}: page {value}, eval.json {expected}")
        scale, decimals = shown[c["key"]]
        if c["text"] != f"{expected * scale:.{decimals}f}":
            problems.append(f"{where} {c['key']}: shows {c['text']!r} for {expected}")


parser = Rows()
parser.feed(open(dom_file, encoding="utf-8").read())
ev = json.load(open(eval_file))
groups = {r["attrs"]["data-group"]: r["cells"] for r in parser.rows if "data-group" in r["attrs"]}
segments = {(r["attrs"]["data-run"], int(r["attrs"]["data-segment"])): r["cells"]
            for r in parser.rows if "data-segment" in r["attrs"]}
for s in ev["summaries"]:
    if s["group"] not in groups:
        problems.append(f"summary {s['group']} is not on the page")
        continue
    compare(f"summary {s['group']}", s, groups[s["group"]], SHOWN)
for run in ev["runs"]:
    for s in run["segments"]:
        key = (run["name"], s["index"])
        if key not in segments:
            problems.append(f"segment {key} is not on the page")
            continue
        compare(f"segment {key}", s, segments[key], SEGMENT_SHOWN)


def png_pixels(path):
    """8-bit RGB or RGBA PNG -> (width, height, channels, rows of bytes)."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        chunk = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", chunk)
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + length
    width, height, depth, colour = header[:4]
    assert depth == 8 and colour in (2, 6), f"unexpected PNG format {depth}/{colour}"
    channels = 3 if colour == 2 else 4
    raw, stride, rows, previous = zlib.decompress(idat), width * channels, [], bytearray(width * channels)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b, c = previous[i], previous[i - channels] if i >= channels else 0
            if kind == 1: line[i] = (line[i] + a) & 255
            elif kind == 2: line[i] = (line[i] + b) & 255
            elif kind == 3: line[i] = (line[i] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        previous = line
    return width, height, channels, rows


width, height, channels, rows = png_pixels(png_file)
background = tuple(rows[0][:3])
differs = sum(1 for row in rows[::4] for x in range(0, width, 4)
              if tuple(row[x * channels:x * channels + 3]) != background)
share = differs / ((len(rows[::4])) * len(range(0, width, 4)))
if share < 0.05:
    problems.append(f"screenshot nearly blank: {100 * share:.1f} % of pixels differ from the background")

log = open(log_file, encoding="utf-8", errors="replace").read()
for line in log.splitlines():
    if "CONSOLE" in line or "Uncaught" in line or "Failed to load" in line or "ERR_" in line:
        problems.append(f"chromium: {line.strip()}")

for p in problems:
    print("report:", p)
print(f"report: {len(groups)} summary rows, {len(segments)} segment rows checked; "
      f"{100 * share:.0f} % of the screenshot drawn")
sys.exit(1 if problems else 0)
