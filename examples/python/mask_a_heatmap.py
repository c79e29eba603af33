"""Safe-VLN's occupancy mask on a heatmap of your own.

A waypoint heatmap in ETPNav's format (120 headings x 12 ranges, here a made-up one that
prefers straight ahead), a depth panorama from the simulator at the start of an episode, the
occupancy mask from that depth, the fusion H* = norm(H + delta M) and ETPNav's NMS.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/mask_a_heatmap.py
"""
import argparse
import math

import numpy as np

import safevln
from safevln import safety

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--data-dir", default="data/benchmark")
parser.add_argument("--split", default="val_unseen")
args = parser.parse_args()

# A heatmap that likes 2 m straight ahead and, less, 1.5 m to the left (softmax-like, sums to 1).
heading = np.arange(120)[:, None] * 3.0  # degrees clockwise of row a
rng_m = (np.arange(12)[None, :] + 1) * 0.25
h = np.exp(-((heading - 0) % 360 / 20) ** 2 - (rng_m - 2.0) ** 2) \
    + 0.5 * np.exp(-((heading - 270) / 20) ** 2 - (rng_m - 1.5) ** 2)
h = (h / h.sum()).astype(np.float32)

# The simulator's depth panorama at the episode start: 12 views, view i at i * 30 deg clockwise.
env = safevln.Env(data_dir=args.data_dir, split=args.split, rgb=False, depth_resolution=128)
obs = env.reset()
mask = safety.occupancy_mask(obs["depth"])  # 2-D LiDAR in the cameras' plane
print(f"episode {obs['episode_id']}: p_o = {safety.occupied_proportion(mask):.3f}")

for w in safety.safe_waypoints(h, mask, delta=1e-4):
    print(f"waypoint heading {math.degrees(w.heading_rad):6.1f} deg CCW, "
          f"{w.distance_m:.2f} m, score {w.score:.4f}, in mask: {w.in_mask}")
