"""The latency benchmark runs and reports what ``bench`` reads (not a timed test)."""

from fkmujoco.learning.latency import main, measure_decision_latency


def test_measure_decision_latency_reports_medians():
    r = measure_decision_latency(n_plans=3, n_past=20, repeats=5)
    assert r["n_plans"] == 3 and r["n_past"] == 20
    assert 0 < r["predict_median_ms"] and 0 < r["decide_median_ms"]


def test_module_entry_point(capsys):
    assert main(["--plans", "2", "--past", "5", "--repeats", "3"]) == 0
    assert "median" in capsys.readouterr().out
