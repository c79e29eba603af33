"""safevln.data on the real R2R-CE val_unseen files, checked against Python's own json."""
import gzip
import json
import os

import numpy as np
import pytest

import safevln


def test_load_episodes_reads_every_real_r2r_ce_episode(shared_data):
    path = os.path.join(shared_data, "r2r-ce", "val_unseen.json.gz")
    raw = json.load(gzip.open(path))["episodes"]
    eps = safevln.data.load_episodes(path)
    assert len(eps) == len(raw) == 1839
    for e, r in zip(eps[:50], raw[:50]):
        assert e["episode_id"] == int(r["episode_id"])
        assert e["scene_id"] == r["scene_id"]
        assert e["instruction_text"] == r["instruction"]["instruction_text"]
        assert list(e["instruction_tokens"]) == r["instruction"]["instruction_tokens"]
        np.testing.assert_allclose(e["start_position"], r["start_position"], rtol=1e-6)
        np.testing.assert_allclose(e["start_rotation"], r["start_rotation"], rtol=1e-6)
        np.testing.assert_allclose(e["reference_path"], r["reference_path"], rtol=1e-6)
        assert e["goals"][0]["radius"] == pytest.approx(r["goals"][0]["radius"])


def test_load_ground_truth_matches_the_file(shared_data):
    path = os.path.join(shared_data, "r2r-ce", "val_unseen_gt.json.gz")
    raw = json.load(gzip.open(path))
    gt = safevln.data.load_ground_truth(path)
    assert len(gt) == len(raw)
    key = next(iter(raw))
    assert gt[int(key)]["actions"] == raw[key]["actions"]
    assert gt[int(key)]["forward_steps"] == raw[key]["forward_steps"]
    np.testing.assert_allclose(gt[int(key)]["locations"], raw[key]["locations"], rtol=1e-6)


def test_a_broken_file_names_itself(tmp_path):
    bad = tmp_path / "eps.json"
    bad.write_text('{"episodes": [{"episode_id": 1}]}')
    with pytest.raises(safevln.InputError) as e:
        safevln.data.load_episodes(str(bad))
    assert str(e.value).startswith(str(bad))
    assert "\n" not in str(e.value)
