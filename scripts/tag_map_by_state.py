"""A tag map's error against tags.csv, pooled over several maps and split by the state column.

Usage: python3 scripts/tag_map_by_state.py DATASET TAGS_CSV [DATASET TAGS_CSV ...]
The tags are compared as written (map-tags along --ground-truth). For the placed (state
present) and the unplaced tags: count, mean / median / p90 error, share inside the 95 % ellipse
(squared Mahalanobis distance <= 5.991) and the mean 95 % radius (sqrt(5.991 lambda_max)) over
the mean error, as map-tags computes them.
"""
import csv
import math
import sys


def main(args):
    if len(args) < 2 or len(args) % 2 or args[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if args[:1] in (["-h"], ["--help"]) else 2
    groups = {"present": [], "unplaced": []}
    for dataset, tags in zip(args[::2], args[1::2]):
        truth = {r["epc"]: (float(r["x"]), float(r["y"]))
                 for r in csv.DictReader(open(f"{dataset}/tags.csv"))}
        for r in csv.DictReader(open(tags)):
            if r["epc"] not in truth:
                continue
            tx, ty = truth[r["epc"]]
            ex, ey = tx - float(r["x"]), ty - float(r["y"])
            a, b, c = float(r["cov_xx"]), float(r["cov_xy"]), float(r["cov_yy"])
            det = a * c - b * b
            d2 = (c * ex * ex - 2 * b * ex * ey + a * ey * ey) / det if det > 0 else math.inf
            lam = 0.5 * (a + c) + math.sqrt(0.25 * (a - c) ** 2 + b * b)
            groups[r.get("state") or "present"].append(
                (math.hypot(ex, ey), d2 <= 5.991, math.sqrt(5.991 * max(0.0, lam))))
    for state, rows in groups.items():
        if not rows:
            print(f"{state}: 0 tags")
            continue
        errs = sorted(e for e, _, _ in rows)
        n = len(errs)
        mean = sum(errs) / n
        inside = sum(i for _, i, _ in rows) / n
        radius = sum(r for _, _, r in rows) / n
        print(f"{state}: {n} tags, mean {mean:.3f} m, median {errs[n // 2]:.3f} m, "
              f"p90 {errs[min(n - 1, int(0.9 * n))]:.3f} m, inside 95 % ellipse "
              f"{100 * inside:.1f} %, mean 95 % radius {radius / mean:.2f} x the mean error")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
