#!/usr/bin/python3
"""Prints a summary table of `riembez interpolate --json` summaries."""
import argparse
import json
import sys


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("summaries", nargs="+", help="summary JSON files")
    args = parser.parse_args(argv)
    cols = ["interp_err_max", "interp_err_last", "c1_defect_max", "c2_defect_max", "c2_defect_rel"]
    print(f"{'method':<16}{'status':<8}" + "".join(f"{c:>17}" for c in cols))
    for path in args.summaries:
        with open(path) as f:
            s = json.load(f)
        m = s.get("metrics", {})
        print(f"{s['method']:<16}{s['status']:<8}" + "".join(
            f"{m[c]:>17.3e}" if c in m else f"{'-':>17}" for c in cols))
    return 0


if __name__ == "__main__":
    sys.exit(main())
