"""The Python examples run and their outputs are what they say."""
import json
import os
import subprocess
import sys

from conftest import SOURCE, run_cli


def run_example(name, *args):
    env = dict(os.environ)
    return subprocess.run([sys.executable, os.path.join(SOURCE, "examples", "python", name),
                           *args], capture_output=True, text=True, env=env)


def test_mask_a_heatmap(tiny_benchmark):
    p = run_example("mask_a_heatmap.py", "--data-dir", str(tiny_benchmark), "--split", "tiny")
    assert p.returncode == 0, p.stderr
    lines = [l for l in p.stdout.splitlines() if l.startswith("waypoint")]
    assert 1 <= len(lines) <= 5
    assert "p_o" in p.stdout


def test_random_agent_writes_results_compare_reads(tiny_benchmark, tmp_path):
    out = tmp_path / "random"
    p = run_example("random_agent.py", "--data-dir", str(tiny_benchmark), "--split", "tiny",
                    "--out", str(out))
    assert p.returncode == 0, p.stderr
    results = json.load(open(out / "results.json"))
    assert len(results) == 10
    q = run_cli("eval", "--agent", "oracle", "--split", "tiny", "--data-dir",
                str(tiny_benchmark), "--max-episodes", "10", "--out", str(tmp_path / "oracle"))
    assert q.returncode == 0, q.stderr
    c = run_cli("compare", str(tmp_path / "oracle"), str(out))
    assert c.returncode == 0, c.stderr
