"""A waypoint predictor written and exported in Python (Debian's python3-torch) loads in
safevln, gives the Python module's heatmap, and drives `safevln eval --waypoint-model`."""
import json

import numpy as np
import pytest

import safevln
from conftest import run_cli

torch = pytest.importorskip("torch")


class TinyPredictor(torch.nn.Module):
    """depth [B, 12, 1, R, R] -> logits [B, 120, 12]: a conv feature per view, 10 rows each."""
    input_resolution: int

    def __init__(self):
        super().__init__()
        self.input_resolution = 16
        self.conv = torch.nn.Conv2d(1, 4, 3, padding=1)
        self.head = torch.nn.Linear(4, 10 * 12)

    def forward(self, x):
        b = x.size(0)
        f = torch.relu(self.conv(x.reshape(b * 12, 1, x.size(-2), x.size(-1)))).mean([2, 3])
        return self.head(f).reshape(b, 120, 12)


@pytest.fixture(scope="module")
def scripted(tmp_path_factory):
    torch.manual_seed(0)
    path = tmp_path_factory.mktemp("ts") / "waypoint.pt"
    module = TinyPredictor().eval()
    torch.jit.save(torch.jit.script(module), str(path))
    return module, path


def test_safevln_loads_the_module_and_gives_its_logits(scripted):
    module, path = scripted
    p = safevln.WaypointPredictor.load(str(path))
    assert p.is_torchscript and p.input_resolution == 16
    rng = np.random.default_rng(3)
    views = [rng.random((16, 16), dtype=np.float32) for _ in range(12)]
    with torch.no_grad():
        want = module(torch.from_numpy(np.stack(views))[None, :, None]).numpy()[0]
    np.testing.assert_allclose(p.predict_logits(views), want, rtol=1e-4, atol=1e-5)
    soft = np.exp(want - want.max())
    np.testing.assert_allclose(p.predict(views), soft / soft.sum(), rtol=1e-3, atol=1e-7)


def test_eval_runs_with_the_python_module(scripted, tiny_benchmark, tmp_path):
    _, path = scripted
    out = tmp_path / "run"
    p = run_cli("eval", "--agent", "etpnav", "--planner", "teacher", "--waypoints", "learned",
                "--waypoint-model", str(path), "--split", "tiny", "--data-dir",
                str(tiny_benchmark), "--max-episodes", "2", "--out", str(out))
    assert p.returncode == 0, p.stderr
    meta = json.load(open(out / "metrics.json"))["meta"]
    assert meta["waypoint_model"] == str(path)
    assert len(json.load(open(out / "results.json"))) == 2


def test_a_broken_module_is_a_one_line_input_error(tmp_path):
    bad = tmp_path / "bad.pt"
    bad.write_bytes(b"PK\x03\x04 not a zip")
    with pytest.raises(safevln.InputError, match="bad.pt"):
        safevln.WaypointPredictor.load(str(bad))
