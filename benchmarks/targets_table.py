#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The targets table of BENCHMARKS.md from the reports of several run.sh configurations.

    targets_table.py REPORT.md ...     (each the standard output of one benchmarks/run.sh)

One column per report, headed by the compiler and flags of its first line; each cell is the
measured ratio and "met" or **missed**. A target that a report does not contain is "n/a".
"""
import re
import sys


def read(path):
    with open(path) as f:
        lines = f.read().splitlines()
    header = lines[0].lstrip("# ").split(";")[0] if lines else path
    # "g++ (Debian 12.2.0-14+deb12u1) 12.2.0, -O2 -march=native" -> "g++ 12.2.0, -O2 -march=native"
    name, _, flags = header.partition(", ")
    versions = re.findall(r"\b\d+\.\d+\.\d+\b", name)
    if versions:
        compiler = "clang++" if "clang" in name else "g++"
        header = f"{compiler} {versions[-1]}, {flags.strip()}"
    rows = {}
    inside = False
    for line in lines:
        if line.startswith("## Targets"):
            inside = True
            continue
        if inside and line.startswith("| ") and not line.startswith("| target") \
                and not line.startswith("|---"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if len(cells) >= 4:
                rows[cells[0]] = (cells[2], cells[1], cells[3])
    return header, rows


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    reports = [read(path) for path in sys.argv[1:]]
    order = []
    for _, rows in reports:
        for name in rows:
            # Rows that name their worst level or method differ between reports: one row.
            key = re.sub(r" \([^)]*\)$", "", name) if "worst" in name else name
            if key not in order:
                order.append(key)
    print("| target | required | " + " | ".join(h for h, _ in reports) + " |")
    print("|---|---|" + "---|" * len(reports))
    for key in order:
        required = ""
        cells = []
        for _, rows in reports:
            match = [(n, r) for n, r in rows.items()
                     if n == key or ("worst" in n and re.sub(r" \([^)]*\)$", "", n) == key)]
            if not match:
                cells.append("n/a")
                continue
            name, (req, measured, verdict) = match[0]
            required = req
            where = re.search(r" \(([^)]*)\)$", name) if "worst" in name else None
            at = ""
            if where:
                level = re.match(r"(1e|10\^)", where.group(1))
                at = f" at {where.group(1)}" if level else f" ({where.group(1)})"
            verdict = "met" if verdict == "met" else ("**missed**" if verdict == "MISSED"
                                                      else verdict)
            cells.append(f"{measured} {verdict}{at}")
        print(f"| {key} | {required} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
