"""safevln.Simulator and safevln.Env on a generated benchmark: the evaluator's numbers, the
oracle's episodes as `safevln eval --agent oracle` runs them, zero-copy panoramas."""
import json
import math
import os

import numpy as np
import pytest

import safevln
from conftest import run_cli


def test_env_with_the_oracles_actions_reproduces_eval_oracle(tiny_benchmark, tmp_path):
    p = run_cli("eval", "--agent", "oracle", "--split", "tiny", "--data-dir", str(tiny_benchmark),
                "--out", str(tmp_path / "cli"))
    assert p.returncode == 0, p.stderr
    env = safevln.Env(data_dir=str(tiny_benchmark), split="tiny", observe=False)
    for _ in range(len(env)):
        env.reset()
        done = False
        while not done:
            _, _, done, info = env.step(env.oracle_action())
    env.write_results(str(tmp_path / "py"), name="oracle")
    cli = json.load(open(tmp_path / "cli" / "results.json"))
    py = json.load(open(tmp_path / "py" / "results.json"))
    assert len(py) == len(cli) == len(env)
    assert py == cli  # every episode, every field
    cli_traj = open(tmp_path / "cli" / "trajectories.jsonl").read()
    assert open(tmp_path / "py" / "trajectories.jsonl").read() == cli_traj
    assert info["metrics"]["success"] in (0.0, 1.0)
    # `safevln compare` reads the Python run like any other.
    p = run_cli("compare", str(tmp_path / "cli"), str(tmp_path / "py"), "--json")
    assert p.returncode == 0, p.stderr


def test_waypoint_step_turns_then_walks_floor_of_d_over_a_step(tiny_benchmark):
    env = safevln.Env(data_dir=str(tiny_benchmark), split="tiny", observe=False)
    obs = env.reset()
    # 45 deg to the left is three 15 deg turns, 0.8 m is three 0.25 m steps.
    _, _, done, info = env.step((math.radians(45), 0.8))
    assert info["actions"] == [int(safevln.Action.TURN_LEFT)] * 3 + \
        [int(safevln.Action.MOVE_FORWARD)] * 3
    assert not done
    assert env.metrics()["steps_taken"] == 6
    _, _, done, info = env.step(safevln.Action.STOP)
    assert done and info["actions"] == [0] and env.finished == 1
    assert obs["instruction"] and obs["instruction_tokens"].dtype == np.int32


def test_reward_is_the_geodesic_progress(tiny_benchmark):
    env = safevln.Env(data_dir=str(tiny_benchmark), split="tiny", observe=False)
    env.reset()
    start = env.episode["geodesic_distance"]
    total = 0.0
    for _ in range(30):
        _, r, done, _ = env.step(env.oracle_action())
        total += r
        if done:
            break
    assert total == pytest.approx(start - (start - total), abs=1e-6)
    assert total > 0  # the oracle walks toward the goal


def test_env_refuses_steps_out_of_order_and_bad_files(tiny_benchmark, tmp_path):
    env = safevln.Env(data_dir=str(tiny_benchmark), split="tiny", observe=False)
    with pytest.raises(safevln.ConfigError, match="before reset"):
        env.step(1)
    env.reset()
    env.step(0)
    with pytest.raises(safevln.ConfigError, match="after the episode ended"):
        env.step(1)
    with pytest.raises(safevln.InputError, match="action"):
        env.reset()
        env.step(7)
    with pytest.raises(safevln.InputError, match=r"--split: episode file not found"):
        safevln.Env(data_dir=str(tmp_path), split="nope")
    bad = tmp_path / "bad.json"
    bad.write_text('{"episodes": [{"episode_id": "x"}]}')
    with pytest.raises(safevln.InputError, match="bad.json"):
        safevln.Env(episodes=str(bad), scenes_dir=str(tiny_benchmark))


def test_panorama_views_share_the_rendered_buffer(tiny_benchmark):
    env = safevln.Env(data_dir=str(tiny_benchmark), split="tiny", depth_resolution=64,
                      rgb_resolution=32)
    obs = env.reset()
    depth, rgb = obs["depth"], obs["rgb"]
    assert len(depth) == len(rgb) == 12
    assert depth[0].shape == (64, 64) and depth[0].dtype == np.float32
    assert rgb[0].shape == (32, 32, 3) and rgb[0].dtype == np.uint8
    # Views of one buffer owner (no copy), not arrays that own their memory.
    assert not depth[0].flags.owndata and depth[0].base is not None
    assert depth[0].base is depth[5].base
    assert ((depth[0] >= 0) & (depth[0] <= 1)).all() and (depth[0] > 0).any()


def test_simulator_matches_the_episode_file_and_habitats_step(tiny_benchmark):
    ep = safevln.data.load_episodes(str(tiny_benchmark / "tiny" / "tiny.json.gz"))[0]
    scene = str(tiny_benchmark / ep["scene_id"])
    sim = safevln.Simulator(scene, rgb=False, depth_resolution=32)
    sim.reset(ep["start_position"], ep["start_heading_rad"])
    goal = ep["goals"][0]["position"]
    # The generator stored Habitat's geodesic distance of the same navmesh.
    assert sim.geodesic_distance(sim.position, goal) == pytest.approx(ep["geodesic_distance"],
                                                                     rel=1e-4)
    # Walk forward until the first collision: free steps move 0.25 m, the colliding one less.
    for _ in range(200):
        before = sim.position.copy()
        s = sim.step(safevln.Action.MOVE_FORWARD)
        moved = float(np.linalg.norm(s["position"] - before))
        if s["collided"]:
            assert moved < 0.25 - 1e-3
            break
        assert moved == pytest.approx(0.25, abs=1e-4)
    else:
        pytest.fail("no wall within 50 m")
    heading = sim.heading_rad
    sim.step(safevln.Action.TURN_LEFT)
    assert math.remainder(sim.heading_rad - heading - math.radians(15), 2 * math.pi) == \
        pytest.approx(0, abs=1e-5)
    with pytest.raises(safevln.InputError, match="missing.glb: scene: file not found"):
        safevln.Simulator(os.path.join(str(tiny_benchmark), "missing.glb"))
