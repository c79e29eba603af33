"""A random waypoint agent on safevln.Env for 10 episodes; writes results `safevln compare`
reads.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/random_agent.py --out out/py_random
    build/bin/safevln compare out/oracle out/py_random
"""
import argparse
import random

import safevln

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--data-dir", default="data/benchmark")
parser.add_argument("--split", default="val_unseen")
parser.add_argument("--episodes", type=int, default=10)
parser.add_argument("--seed", type=int, default=0)
parser.add_argument("--out", default="out/py_random")
args = parser.parse_args()

rng = random.Random(args.seed)
env = safevln.Env(data_dir=args.data_dir, split=args.split, max_episodes=args.episodes,
                  observe=False)
for _ in range(len(env)):
    env.reset()
    done = False
    for decision in range(20):  # the candidate agents' decision limit
        waypoint = (rng.uniform(0, 6.2832), rng.choice([0.5, 1.0, 1.5, 2.0]))
        _, _, done, info = env.step(waypoint)
        if done:
            break
    if not done:
        _, _, done, info = env.step(safevln.Action.STOP)
    m = info["metrics"]
    print(f"episode {env.episode['episode_id']}: SR {m['success']:.0f}, "
          f"NE {m['distance_to_goal']:.2f} m, collisions {m['collisions']:.0f}")
env.write_results(args.out, name="python-random")
print(f"wrote {args.out}/results.json")
