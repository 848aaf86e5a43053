#!/usr/bin/python3
"""Checks a sweep's table.csv against the stress sweep's acceptance rules.

  * every row has a typed status: ok, not_converged, error or unsupported;
  * no NaN or Inf in any metric of an `ok` row, and the metrics that apply
    to every curve (interp_err_max, msa) are present there;
  * every row that is not `ok` carries a message: `error` for error and
    unsupported rows, `error` or `notes` for not_converged rows (the method
    returned a curve and says why it stopped);
  * no crash: with a meta.json beside the table, the run is complete and
    every planned row is in the table.

Prints the failure table (method x cause: the status, and for errors the
exception type that starts the message) and exits 1 if any rule is broken.
"""
import argparse
import collections
import csv
import json
import math
import pathlib
import sys

STATUSES = {"ok", "not_converged", "error", "unsupported"}
METRICS = ["interp_err_max", "interp_err_last", "c1_defect_max", "c2_defect_max", "c2_defect_rel",
           "c2_defect_cubic_max", "c2_defect_cubic_rel", "c2_defect_end_max", "msa", "msa_ratio", "truth_err_max",
           "moved_dist_max", "construct_s", "eval_ns"]
ALWAYS = ["interp_err_max", "msa"]


def cause(row):
    """The status, and for an error its exception type ("error: CutLocusError")."""
    status = row["status"]
    if status != "error":
        return status
    parts = [p.strip() for p in row["error"].split(":")]
    if parts and parts[0] == "generator" and len(parts) > 1:  # the data could not be made
        parts = ["generator " + parts[1]]
    head = parts[0] if parts else ""
    typed = head and " " not in head.replace("generator ", "", 1)
    return "error: " + (head if typed else "untyped")


def check(rows, meta):
    problems = []
    for k, row in enumerate(rows, start=2):  # line 1 is the header
        where = f"line {k} ({row['cell']} {row['manifold']} N={row['N']} sigma={row['sigma']} {row['method']})"
        status = row["status"]
        if status not in STATUSES:
            problems.append(f"{where}: untyped status '{status}'")
            continue
        if status == "ok":
            for m in METRICS:
                v = row.get(m, "")
                if v == "":
                    if m in ALWAYS:
                        problems.append(f"{where}: ok row without {m}")
                    continue
                try:
                    x = float(v)
                except ValueError:
                    problems.append(f"{where}: {m} = '{v}' is not a number")
                    continue
                if not math.isfinite(x):
                    problems.append(f"{where}: {m} = {v} in an ok row")
        elif status == "not_converged":
            if not row["error"] and not row["notes"]:
                problems.append(f"{where}: not_converged without a message (error and notes empty)")
        elif not row["error"]:
            problems.append(f"{where}: {status} without a message")
        if status == "error" and cause(row) == "error: untyped":
            problems.append(f"{where}: error message does not start with an exception type: {row['error'][:80]}")
    if meta is not None:
        if meta.get("status") != "complete":
            problems.append(f"meta.json: status '{meta.get('status')}', not complete")
        cells = meta.get("cells", {})
        if cells.get("done") != cells.get("total"):
            problems.append(f"meta.json: {cells.get('done')} of {cells.get('total')} cells done")
        if cells.get("rows") != len(rows):
            problems.append(f"meta.json: {cells.get('rows')} rows recorded, {len(rows)} in the table")
    return problems


def failure_table(rows):
    counts = collections.Counter((r["method"], cause(r)) for r in rows if r["status"] != "ok")
    causes = sorted({c for _, c in counts})
    methods = list(dict.fromkeys(r["method"] for r in rows))
    ok = collections.Counter(r["method"] for r in rows if r["status"] == "ok")
    total = collections.Counter(r["method"] for r in rows)
    lines = ["| method | rows | ok | " + " | ".join(causes) + " |", "|---" * (3 + len(causes)) + "|"]
    for m in methods:
        lines.append(f"| `{m}` | {total[m]} | {ok[m]} | " + " | ".join(str(counts[(m, c)]) for c in causes) + " |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("table", help="table.csv of a sweep (a meta.json beside it is checked too)")
    ap.add_argument("--max-problems", type=int, default=20, help="problems to print (all are counted)")
    args = ap.parse_args()
    table = pathlib.Path(args.table)
    with table.open(newline="") as f:
        rows = list(csv.DictReader(f))
    meta_path = table.with_name("meta.json")
    meta = json.loads(meta_path.read_text()) if meta_path.exists() else None
    problems = check(rows, meta)
    print(f"{table}: {len(rows)} rows, {sum(r['status'] == 'ok' for r in rows)} ok")
    print(failure_table(rows))
    for p in problems[: args.max_problems]:
        print("FAIL " + p)
    if problems:
        print(f"{len(problems)} problems", file=sys.stderr)
        return 1
    print("all rules hold")
    return 0


if __name__ == "__main__":
    sys.exit(main())
