"""Figures 5 and 6 from study outputs (the regret table: tests/test_studies_reproduce.py)."""

import numpy as np

from fkmujoco.experiments.figures import figure5, figure6, optimal_action_image, read_map


def test_optimal_action_image_colours_the_best_plan_by_sqrt_reward():
    pts = np.array([[0.0, 0.0], [0.1, 0.0]])
    vals = np.array([[0.25, 0.1], [0.0, 1.0]])
    img, _ = optimal_action_image(pts, vals, ["a", "b"], 0.1)
    # first point: plan a (red-ish) at half intensity; second: plan b at full
    assert np.argmax(img[0, 0]) == 0 and img[0, 0].max() < 0.5 + 1e-9
    assert img[0, 1].max() > 0.6


def test_figures_from_results(tmp_path):
    m = tmp_path / "map.csv"
    m.write_text("x,y,plan,reward\n1,1,fk1,0.2\n1,1,fk2,0.7\n1.5,1,fk1,0.6\n1.5,1,fk2,0.1\n")
    pts, vals, plans = read_map(m)
    assert plans == ["fk1", "fk2"] and vals.shape == (2, 2)
    p5 = figure5({"time": (pts, vals, plans)}, tmp_path / "f5.png", step=0.5)
    curve = [0.3, 0.2, 0.1, 0.05] * 10
    result = {
        f"{k}_{s}": curve for k in ("regret", "optimal", "chosen") for s in ("mean", "ci95")
    } | {"policy": "gp-ucb", "runs": 3}
    p6 = figure6({"time": result}, tmp_path / "f6.png")
    assert p5.stat().st_size > 10_000 and p6.stat().st_size > 10_000
