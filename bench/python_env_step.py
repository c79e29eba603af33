"""Env.step with its observations from Python against the same step + observation in C++.

The Python loop calls env.step() (one action, a 12-view panorama returned as NumPy views of
the rendered buffers); the C++ loop runs the same actions and renders in the extension without
returning to Python. The ratio is what Python costs on top.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_env_step.py --data-dir data/benchmark
"""
import argparse
import json
import time

import safevln

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--data-dir", default="data/benchmark")
parser.add_argument("--split", default="val_unseen")
parser.add_argument("--steps", type=int, default=200)
parser.add_argument("--repeats", type=int, default=3)
parser.add_argument("--json", action="store_true", help="print one JSON object")
args = parser.parse_args()

env = safevln.Env(data_dir=args.data_dir, split=args.split, max_episodes=1)


def python_seconds():
    env.reset()
    t0 = time.perf_counter()
    for i in range(args.steps):
        if env.done:
            break
        env.step(safevln.Action.TURN_LEFT if i % 4 == 3 else safevln.Action.MOVE_FORWARD)
    return time.perf_counter() - t0


def native_seconds():
    env.reset()
    return env._native_step_seconds(args.steps)


# Same actions, same episode; the best of several repeats of each, interleaved.
py = min(python_seconds() for _ in range(args.repeats))
cc = min(native_seconds() for _ in range(args.repeats))
result = {"steps": args.steps, "python_ms_per_step": 1e3 * py / args.steps,
          "cpp_ms_per_step": 1e3 * cc / args.steps, "ratio": py / cc}
if args.json:
    print(json.dumps(result))
else:
    print(f"Env.step + observation: Python {result['python_ms_per_step']:.2f} ms, "
          f"C++ {result['cpp_ms_per_step']:.2f} ms per step, ratio {result['ratio']:.3f}")
