#!/usr/bin/env python3
"""First lock of an `ldy track` run: the first frame whose box has IoU >= 0.5
with the ground truth, its time from the first frame, and the frames skipped
(real time) in the run. Usage: first-lock.py DATA_DIR RESULTS.jsonl"""
import json
import sys


def iou(a, b):
    x0, y0, x1, y1 = max(a[0], b[0]), max(a[1], b[1]), min(a[2], b[2]), min(a[3], b[3])
    inter = max(0.0, x1 - x0) * max(0.0, y1 - y0)
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0 else 0.0


def main(data_dir, results_path):
    truth = {}
    with open(f"{data_dir}/groundtruth.jsonl") as f:
        for number, line in enumerate(f, 1):
            try:
                row = json.loads(line)
                truth[row["image"]] = row
            except (ValueError, KeyError) as e:
                sys.exit(f"{data_dir}/groundtruth.jsonl:{number}: {e}")
    rows = []
    with open(results_path) as f:
        for number, line in enumerate(f, 1):
            try:
                rows.append(json.loads(line))
            except ValueError as e:
                sys.exit(f"{results_path}:{number}: {e}")
    skipped = sum(1 for r in rows if r.get("state") == "skipped")
    t0 = rows[0]["time_s"] if rows else 0.0
    for r in rows:
        g = truth.get(r.get("image"))
        if g is None:
            sys.exit(f"{results_path}: image {r.get('image')!r} is not in {data_dir}/groundtruth.jsonl")
        if r.get("bbox_px") and g.get("bbox_px") and iou(r["bbox_px"], g["bbox_px"]) >= 0.5:
            print(f"frame {r['frame']} ({r['time_s'] - t0:.3f} s), {skipped} of {len(rows)} skipped")
            return
    print(f"never, {skipped} of {len(rows)} skipped")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
