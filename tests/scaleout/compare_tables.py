#!/usr/bin/env python3
"""Two sweep output folders hold the same results: every table a sweep writes, cell by cell as
text (so bit for bit as written), except the columns that say how the run went rather than
what it measured (docs/scale-out.md): ms and ms.* (shader device times), gt.seconds (how long
the truth took) and gt.from_cache (whether the process that made the row found its truth in
the store: two shards racing for one truth differ there). Exit 0 when equal, 1 naming the
first difference."""
import csv
import sys
from pathlib import Path

TABLES = ["results.csv", "results_ao.csv", "results_motion_blur.csv", "results_long.csv"]


def timing(column):
    return column == "ms" or column.startswith("ms.") or column in ("gt.seconds", "gt.from_cache")


def long_timing_row(row):
    # The tidy table holds each cost as a row: its "metric" names the column.
    return timing(row.get("metric", ""))


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main(a, b):
    a, b = Path(a), Path(b)
    compared = 0
    for name in TABLES:
        if not (a / name).exists() and not (b / name).exists():
            continue
        for folder in (a, b):
            if not (folder / name).exists():
                print(f"{folder / name}: missing")
                return 1
        ra, rb = read(a / name), read(b / name)
        if name == "results_long.csv":
            ra = [r for r in ra if not long_timing_row(r)]
            rb = [r for r in rb if not long_timing_row(r)]
        if len(ra) != len(rb):
            print(f"{name}: {len(ra)} rows in {a}, {len(rb)} in {b}")
            return 1
        if ra and list(ra[0].keys()) != list(rb[0].keys()):
            print(f"{name}: the columns differ")
            return 1
        for i, (x, y) in enumerate(zip(ra, rb)):
            for column, value in x.items():
                if timing(column):
                    continue
                if y[column] != value:
                    print(f"{name} row {i + 1} column {column}: {value!r} in {a}, {y[column]!r} in {b}")
                    return 1
                compared += 1
    if compared == 0:
        print("no cells compared")
        return 1
    print(f"equal: {compared} cells")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
