"""Tests of slam_vs_mrpt.py, the FastSLAM harness's scorer, on a constructed runs folder: the
median and range over seeds, the largest error of any run, a failed seed failing its tool, and
the summary's counts (run by ctest as python.slam_vs_mrpt)."""
import json
import math
import os
import sys
import tempfile

sys.path.insert(0, __file__.rsplit("/", 1)[0])
import slam_vs_mrpt as h  # noqa: E402

T0 = 1000.0
N = 20  # scans, 0.1 s apart, the ground truth along x at 0.1 m a scan


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def make_log(root, name, ours_offsets, mrpt_offsets, ours_rc=None):
    """A log whose runs are the ground truth shifted sideways by a constant offset per seed (so
    each run's ATE is its offset), ours_offsets[k] and mrpt_offsets[k] for seed k + 1."""
    d = os.path.join(root, name)
    write(os.path.join(d, "gt.txt"),
          "".join(f"{T0 + 0.1 * i:.6f} {0.1 * i:.3f} 0.000 0.000\n" for i in range(N)))
    write(os.path.join(d, "stamps.txt"), "".join(f"{T0 + 0.1 * i:.6f}\n" for i in range(N)))
    for k, (a, b) in enumerate(zip(ours_offsets, mrpt_offsets)):
        r = os.path.join(d, f"s{k + 1}")
        tum = "".join(f"{0.1 * i:.6f} {0.1 * i:.6f} {a:.6f} 0 0 0 0 1\n" for i in range(N))
        write(os.path.join(r, "ours", "trajectory_slam.tum"), tum)
        write(os.path.join(r, "ours", "trajectory_odom.tum"),
              "".join(f"{0.1 * i:.6f} {0.1 * i:.6f} 0.5 0 0 0 0 1\n" for i in range(N)))
        write(os.path.join(r, "mrpt", "log_estimated_path.txt"),
              "".join(f"{i} {0.1 * i:.6f} {b:.6f} 0 0 0 0 {T0 + 0.1 * i:.6f}\n" for i in range(N)))
        for tool, wall in (("ours", 1.0 + k), ("mrpt", 2.0 + k)):
            write(os.path.join(r, f"{tool}.wall_s"), f"{wall}\n")
            rc = ours_rc[k] if tool == "ours" and ours_rc else 0
            write(os.path.join(r, f"{tool}.rc"), f"{rc}\n")


def run(root):
    out = os.path.join(root, "out.json")
    assert h.main(["--runs", root, "--json", out]) == 0
    with open(out, encoding="utf-8") as f:
        return json.load(f)


def test_figures_are_medians_over_the_seeds_and_the_largest_error_is_any_runs():
    with tempfile.TemporaryDirectory() as root:
        make_log(root, "a", [0.1, 0.5, 0.2], [0.4, 0.4, 1.0])  # medians are not means
        j = run(root)
        lg = j["logs"][0]
        assert lg["seeds"] == [1, 2, 3], lg["seeds"]
        o, m = lg["ours"], lg["mrpt"]
        assert math.isclose(o["ate_rmse_m"], 0.2, abs_tol=1e-6), o
        assert math.isclose(o["ate_rmse_m_min"], 0.1, abs_tol=1e-6), o
        assert math.isclose(o["ate_rmse_m_max"], 0.5, abs_tol=1e-6), o
        assert math.isclose(o["max_error_m"], 0.5, abs_tol=1e-6), o
        assert math.isclose(o["wall_time_s"], 2.0), o
        assert len(o["seeds"]) == 3 and o["seeds"][1]["seed"] == 2, o["seeds"]
        assert math.isclose(m["ate_rmse_m"], 0.4, abs_tol=1e-6), m
        assert math.isclose(m["max_error_m"], 1.0, abs_tol=1e-6), m
        assert math.isclose(lg["odometry"]["ate_rmse_m"], 0.5, abs_tol=1e-6), lg["odometry"]
        s = j["summary"]
        assert math.isclose(s["ate_ratio_geomean"], 0.5, abs_tol=1e-5), s
        assert s["ours_lower_on"] == 1 and s["ours_at_most_half_on"] == 1, s


def test_an_even_number_of_seeds_takes_the_mean_of_the_middle_two():
    with tempfile.TemporaryDirectory() as root:
        make_log(root, "a", [0.1, 0.4], [0.2, 0.2])
        o = run(root)["logs"][0]["ours"]
        assert math.isclose(o["ate_rmse_m"], 0.25, abs_tol=1e-6), o
        s = run(root)["summary"]
        assert s["ours_at_most_half_on"] == 0 and s["ours_lower_on"] == 0, s


def test_a_failed_seed_fails_its_tool_and_names_the_seed():
    with tempfile.TemporaryDirectory() as root:
        make_log(root, "a", [0.1, 0.2, 0.3], [0.4, 0.4, 0.4], ours_rc=[0, 3, 0])
        j = run(root)
        o = j["logs"][0]["ours"]
        assert "ate_rmse_m" not in o and o["error"] == "seed 2: exit status 3", o
        assert j["summary"]["logs_compared"] == 0, j["summary"]


def test_a_log_without_runs_is_an_error_naming_it():
    with tempfile.TemporaryDirectory() as root:
        make_log(root, "a", [], [])
        assert h.main(["--runs", root, "--json", os.path.join(root, "o.json")]) == 1


if __name__ == "__main__":
    from testing import run_tests
    run_tests(globals())
