#!/usr/bin/env python3
"""Writes a model-selection split of unseen houses from a benchmark's train_aug split.

Usage: scripts/select_split.py BENCHMARK FIRST_HOUSE OUT_DIR
Keeps the train_aug episodes of houses aug_FIRST_HOUSE and above (houses that no planner
trained with `--houses-train-aug FIRST_HOUSE` has seen) and writes OUT_DIR/select.json.gz and
OUT_DIR/select_gt.json.gz, for `safevln eval --episodes OUT_DIR/select.json.gz
--scenes-dir BENCHMARK`.
"""
import gzip
import json
import os
import sys


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    root, first, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    src = os.path.join(root, "train_aug", "train_aug")
    with gzip.open(src + ".json.gz", "rt") as f:
        data = json.load(f)
    with gzip.open(src + "_gt.json.gz", "rt") as f:
        gt = json.load(f)

    def house(ep):
        return int(ep["scene_id"].split("/")[1].split("_")[1])

    data["episodes"] = [e for e in data["episodes"] if house(e) >= first]
    if not data["episodes"]:
        sys.exit(f"{src}.json.gz: no train_aug episodes in houses >= aug_{first:03d}")
    keep = {str(e["episode_id"]) for e in data["episodes"]}
    gt = {k: v for k, v in gt.items() if k in keep}
    os.makedirs(out, exist_ok=True)
    for name, obj in (("select.json.gz", data), ("select_gt.json.gz", gt)):
        tmp = os.path.join(out, name + ".tmp")
        with gzip.open(tmp, "wt") as f:
            json.dump(obj, f)
        os.replace(tmp, os.path.join(out, name))
    houses = len({e["scene_id"] for e in data["episodes"]})
    print(f"wrote {out}/select.json.gz: {len(data['episodes'])} episodes in {houses} houses")


if __name__ == "__main__":
    main()
