#!/usr/bin/python3
"""Checks that two riembez results folders hold the same sweep: table.csv,
convergence.csv and orders.csv equal cell for cell in every column but the
timings. A merged set of shards must pass against the unsharded run of the
same config (scripts/test-slurm.sh).

The timings are the only columns that differ between runs of the same config
(lib/include/riembez/experiments/sweep.hpp, "Determinism"): construct_s and
eval_ns in table.csv, elapsed_s in convergence.csv. Every other field is
compared as text, since the sweep promises bit-identical output, not merely
close numbers.

Exit status: 0 equal, 1 different (the first differences are printed),
2 bad input (a folder without table.csv, an unreadable file)."""
import argparse
import csv
import os
import sys

TIMING_COLUMNS = {"construct_s", "eval_ns", "elapsed_s"}
TABLES = ["table.csv", "convergence.csv", "orders.csv"]
MAX_REPORTED = 10


class BadInput(Exception):
    pass


def read_table(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise BadInput(f"{path}: {e}") from e
    if not rows:
        return [], []
    return rows[0], rows[1:]


def compare_table(name, dir_a, dir_b):
    """Differences between DIR_A/name and DIR_B/name, as messages."""
    path_a, path_b = os.path.join(dir_a, name), os.path.join(dir_b, name)
    exists_a, exists_b = os.path.isfile(path_a), os.path.isfile(path_b)
    if not exists_a and not exists_b:
        return []
    if exists_a != exists_b:
        return [f"{name}: only in {dir_a if exists_a else dir_b}"]
    header_a, rows_a = read_table(path_a)
    header_b, rows_b = read_table(path_b)
    if header_a != header_b:
        return [f"{name}: headers differ:\n  {','.join(header_a)}\n  {','.join(header_b)}"]
    problems = []
    if len(rows_a) != len(rows_b):
        problems.append(f"{name}: {len(rows_a)} rows in {dir_a}, {len(rows_b)} in {dir_b}")
    compared = [j for j, column in enumerate(header_a) if column not in TIMING_COLUMNS]
    for line, (row_a, row_b) in enumerate(zip(rows_a, rows_b), start=2):
        if len(row_a) != len(header_a) or len(row_b) != len(header_a):
            problems.append(f"{name}:{line}: {len(row_a)} and {len(row_b)} fields, header has {len(header_a)}")
            continue
        for j in compared:
            if row_a[j] != row_b[j]:
                where = ",".join(row_a[k] for k in range(min(4, len(header_a))))
                problems.append(f"{name}:{line} ({where}) {header_a[j]}: {row_a[j]!r} != {row_b[j]!r}")
    return problems


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dir_a", help="a riembez results folder (holding table.csv)")
    parser.add_argument("dir_b", help="the folder to compare it with")
    args = parser.parse_args(argv)
    try:
        for d in (args.dir_a, args.dir_b):
            if not os.path.isfile(os.path.join(d, "table.csv")):
                raise BadInput(f"{d}: no table.csv (not a finished riembez results folder)")
        problems = []
        for name in TABLES:
            problems += compare_table(name, args.dir_a, args.dir_b)
    except BadInput as e:
        print(f"compare_results: {e}", file=sys.stderr)
        return 2
    if problems:
        print(f"compare_results: {len(problems)} difference(s) between {args.dir_a} and {args.dir_b}:", file=sys.stderr)
        for p in problems[:MAX_REPORTED]:
            print(f"  {p}", file=sys.stderr)
        if len(problems) > MAX_REPORTED:
            print(f"  ... and {len(problems) - MAX_REPORTED} more", file=sys.stderr)
        return 1
    rows = sum(len(read_table(os.path.join(args.dir_a, n))[1]) for n in TABLES if os.path.isfile(os.path.join(args.dir_a, n)))
    print(f"compare_results: {args.dir_a} and {args.dir_b} agree ({rows} rows; timings "
          f"{', '.join(sorted(TIMING_COLUMNS))} not compared)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
