"""safevln.safety: the mask, fusion, NMS and re-selection layer against analytic cases."""
import math

import numpy as np
import pytest

import safevln
from safevln import safety


def wall_scan(distance_m, half_width_deg=10.0, beams=1440):
    """A 360 deg scan that sees a wall at `distance_m` within +-half_width_deg of the heading."""
    angles = np.arange(beams) * 2 * math.pi / beams
    ranges = np.full(beams, np.inf, dtype=np.float32)
    ahead = np.minimum(angles, 2 * math.pi - angles) <= math.radians(half_width_deg)
    ranges[ahead] = distance_m
    return {"ranges": ranges, "angle_min": 0.0, "angle_increment": 2 * math.pi / beams,
            "range_min": 0.0, "range_max": 10.0}


def test_scan_mask_blocks_cells_at_and_beyond_the_wall_only():
    m = safety.occupancy_mask(wall_scan(1.0))
    assert m.shape == (120, 12) and m.dtype == np.float32
    # Row 0 looks along the heading: cells with (d + 1) * 0.25 >= 1.0, i.e. d >= 3, are occupied.
    assert list(m[0]) == [0, 0, 0] + [-1] * 9
    # Rows within the wall's +-10 deg (3 deg rows) are masked; a row at 90 deg is free.
    assert (m[3, 3:] == -1).all() and (m[117, 3:] == -1).all()
    assert (m[30] == 0).all() and (m[60] == 0).all()
    assert safety.occupied_proportion(m) == pytest.approx(-m.sum() / 1440)


def test_fuse_is_norm_of_h_plus_delta_m():
    rng = np.random.default_rng(1)
    h = rng.random((120, 12)).astype(np.float32)
    h /= h.sum()
    m = safety.occupancy_mask(wall_scan(0.6))
    delta = 1e-4
    expected = np.clip(h + delta * m, 0, None)
    expected /= expected.sum()
    np.testing.assert_allclose(safety.fuse(h, m, delta), expected, rtol=1e-5, atol=1e-9)
    # A fully masked map carries no preference: H comes back unchanged.
    np.testing.assert_allclose(safety.fuse(h, -np.ones((120, 12)), delta), h, rtol=1e-6)


def peaks_heatmap(cells):
    h = np.full((120, 12), 1e-6, dtype=np.float32)
    for (a, d), v in cells.items():
        h[a, d] = v
    return h / h.sum()


def test_nms_returns_isolated_peaks_in_etpnav_conventions():
    h = peaks_heatmap({(10, 2): 5.0, (50, 6): 4.0, (90, 9): 3.0})
    picks = safety.nms(h, max_predictions=3)
    # The reference's output order is by heading row; heading = 2 pi - a * 2 pi / 120 (CCW).
    assert [(round(th, 5), dist) for th, dist, _ in picks] == [
        (round(2 * math.pi - 10 * 2 * math.pi / 120, 5), 0.75),
        (round(2 * math.pi - 50 * 2 * math.pi / 120, 5), 1.75),
        (round(2 * math.pi - 90 * 2 * math.pi / 120, 5), 2.5)]
    assert [s for _, _, s in picks] == pytest.approx([h[10, 2], h[50, 6], h[90, 9]])


def test_nms_and_safe_waypoints_pick_the_same_cells():
    rng = np.random.default_rng(7)
    for _ in range(20):
        h = rng.random((120, 12)).astype(np.float32) ** 8
        h /= h.sum()
        picks = safety.nms(h)
        wps = safety.safe_waypoints(h)
        assert 1 <= len(picks) == len(wps) <= 5  # a pick in a wrap row is dropped
        for (th, dist, score), w in zip(picks, wps):
            assert (th, dist) == pytest.approx((w.heading_rad, w.distance_m))
            assert w.forward_m == pytest.approx(dist * math.cos(th), abs=1e-5)
            assert w.left_m == pytest.approx(dist * math.sin(th), abs=1e-5)
            assert score == pytest.approx(w.score)


def test_mask_pushes_the_waypoint_out_of_the_wall():
    # A spread-out map (as a softmax gives) whose best cell, 1.5 m ahead, lies behind a wall at
    # 1.0 m; with delta above its probability the fusion removes it.
    h = np.ones((120, 12), dtype=np.float32)
    h[0, 5], h[40, 3] = 10.0, 5.0
    h /= h.sum()
    m = safety.occupancy_mask(wall_scan(1.0))
    best = lambda wps: max(wps, key=lambda w: w.score).heading_bin  # noqa: E731
    assert best(safety.safe_waypoints(h, None)) == 0
    fused = safety.safe_waypoints(h, m, delta=1e-2)
    assert best(fused) == 40
    assert not any(w.in_mask for w in fused)
    assert all(m[w.heading_bin, w.range_bin] == 0 for w in fused)


def test_layer_reselects_the_next_best_waypoint_and_never_a_failed_one():
    layer = safety.SafetyLayer(use_mask=True, reselect=True)
    h = peaks_heatmap({(10, 4): 3.0, (50, 4): 2.0, (90, 4): 1.0})
    wps = layer.propose(h, np.zeros((120, 12), dtype=np.float32))
    assert len(wps) == 3
    layer.start_leg(1, [0.2, 0.9, 0.5])  # the planner prefers waypoint 1, then 2, then 0
    assert layer.report_forward_step(False, 1.0, 0.75) == safety.LegAction.KEEP_GOING
    # Two colliding steps that gain < 0.1 m: stalled, the next best by the scores is 2.
    layer.report_forward_step(True, 0.75, 0.74)
    assert layer.report_forward_step(True, 0.74, 0.73) == safety.LegAction.NEW_WAYPOINT
    assert layer.current_waypoint == 2
    assert layer.report_failure() == safety.LegAction.NEW_WAYPOINT
    assert layer.current_waypoint == 0
    assert layer.report_failure() == safety.LegAction.REPLAN  # every waypoint failed
    assert layer.stalls == 1 and layer.reselections == 2


def test_bad_input_raises_the_cli_message():
    with pytest.raises(safevln.InputError, match=r"^heatmap: shape: expected a \(120, 12\)"):
        safety.nms(np.zeros((12, 120)))
    with pytest.raises(ValueError, match="ranges"):
        safety.occupancy_mask({"angle_min": 0.0, "angle_increment": 0.1})
    with pytest.raises(safevln.ConfigError):
        safety.nms(np.ones((120, 12)), max_predictions=-1)


def test_everything_has_a_docstring():
    for obj in (safety.occupancy_mask, safety.fuse, safety.nms, safety.safe_waypoints,
                safety.SafetyLayer, safety.SafetyLayer.propose, safevln.Simulator,
                safevln.Simulator.observe, safevln.Env, safevln.Env.step,
                safevln.data.load_episodes, safevln.WaypointPredictor):
        assert obj.__doc__ and len(obj.__doc__) > 20, obj
