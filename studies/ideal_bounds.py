"""The ideal-learner bound beside every control of the reproduction report, and every
control's numbers on the criterion window (studies/window.py), from the committed files.

For each set of controls the report quotes, the ideal learner
(:class:`fkmujoco.learning.ideal.IdealLearner`: the map known up to the plans' labels;
greedy, the bound, and Thompson, the check) is run on the same maps with the same
protocol as that set's committed learners (source, spots, seed, runs, kicks), so that
its runs are paired with theirs (common random numbers: the same spot at the same kick
of the same run). Beside it, the committed learners' own regret arrays are read back and
put on the window. Nothing here changes a learner or a map.

The sets (``SETS``):

* ``paper``: runs/paper's controls (grid spots, seed 11, 100 x 40), the three defenses
  and the three synthetic contrast maps (``controls.contrast_map``);
* ``paper-continuous``: the paper's protocol (spots drawn from the quadrant, seed 11,
  100 x 40), as runs/paper/surrogate. Those runs' per-run records are not committed
  (.gitignore), so GP-UCB, random and best-fixed are run again here and checked against
  the committed per-kick means (``surrogate/<defense>/<learner>/per_kick.csv``, to
  1e-6) before any number is used;
* ``paper-simulated``: the learning runs with simulated rewards
  (``learn-<defense>-gp-ucb/records.csv``, seed 1, continuous spots); the ideal learner
  draws its rewards from the map (it cannot kick), on the same spots (checked);
* ``principled``, ``calibrated``, ``calibrated-principled``: the other plan set and the
  calibrated kicker's maps, with their committed caches;
* ``pre-audit``: docs/reports/diagnostics.md's controls (runs/diagnostics, 50 x 25) on the maps
  of the game before the audit, read from git at commit ``PRE_AUDIT_COMMIT``.

    nice -n 19 .venv/bin/python -m studies.ideal_bounds [OUT]

Writes OUT/ideal-bounds.json and OUT/regret.npz (the ideal learners' and the regenerated
continuous-spot arrays; OUT: runs/paper/controls/ideal-bounds).
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from fkmujoco.constants import FIELD_2015, RULES
from fkmujoco.files import atomic_path
from fkmujoco.learning.ideal import IdealLearner
from fkmujoco.learning.loop import ContinuousSpots, GridSpots, run_experiment
from fkmujoco.learning.policies import Policy, make_policy
from fkmujoco.learning.reward_map import RewardMap, load_reward_map
from fkmujoco.learning.sources import SurrogateSource
from fkmujoco.provenance import environment
from studies._cli import REPO, run_study, study_parser, write_result
from studies.controls import CONTRASTS, DEFENSES, contrast_map, map_contrast
from studies.window import difference, resamples, spot_corrected, window

OUT = Path("runs/paper/controls/ideal-bounds")
PRE_AUDIT_COMMIT = "7ca6140"
"""The commit of docs/reports/diagnostics.md's controls (runs/diagnostics/controls.json): its
runs/paper/truth-*/map.csv are the maps those controls ran on (checked below)."""
IDEAL = ("ideal", "ideal-thompson")
SETS: dict[str, dict] = {
    "paper": {"root": "runs/paper", "cache": "runs/paper/controls/controls-cache",
              "contrast": True, "spots": "grid", "seed": 11, "runs": 100, "kicks": 40},
    "paper-continuous": {"root": "runs/paper", "surrogate": "runs/paper/surrogate",
                         "spots": "continuous", "seed": 11, "runs": 100, "kicks": 40},
    "paper-simulated": {"root": "runs/paper", "simulated": "runs/paper/learn-{}-gp-ucb",
                        "spots": "continuous", "seed": 1, "runs": 100, "kicks": 40},
    "principled": {"root": "runs/plans-principled",
                   "cache": "runs/plans-principled/controls-cache",
                   "spots": "grid", "seed": 11, "runs": 100, "kicks": 40},
    "calibrated": {"root": "runs/calibrated", "cache": "runs/calibrated/controls/controls-cache",
                   "spots": "grid", "seed": 11, "runs": 100, "kicks": 40},
    "calibrated-principled": {"root": "runs/calibrated/plans-principled",
                              "cache": "runs/calibrated/plans-principled/controls-cache",
                              "spots": "grid", "seed": 11, "runs": 100, "kicks": 40},
    "pre-audit": {"git": PRE_AUDIT_COMMIT, "cache": "runs/diagnostics/controls-cache",
                  "spots": "grid", "seed": 11, "runs": 50, "kicks": 25},
}  # fmt: skip
CONTINUOUS_LEARNERS = ("gp-ucb", "random", "best-fixed")


def ideal_factory(name: str, truth: RewardMap) -> Callable[[], Policy]:
    rule = "thompson" if name == "ideal-thompson" else "greedy"
    return lambda: IdealLearner(truth.plans, FIELD_2015, RULES, truth, rule=rule)


def policy_factory(name: str, truth: RewardMap) -> Callable[[], Policy]:
    return lambda: make_policy(name, truth.plans, truth=truth)


def regret(factory, truth: RewardMap, spots: str, seed: int, runs: int, kicks: int):
    sampler = GridSpots(truth.points) if spots == "grid" else ContinuousSpots(truth)
    exp = run_experiment(
        factory, SurrogateSource(truth), sampler, runs=runs, kicks=kicks, seed=seed, truth=truth
    )
    return exp.table()["regret"]


def maps_of(spec: dict) -> dict[str, RewardMap]:
    """The set's truth maps by key (the defenses, and the contrast maps for ``paper``)."""
    if "git" in spec:
        out = {}
        with tempfile.TemporaryDirectory() as tmp:
            for d in DEFENSES:
                text = subprocess.run(
                    ["git", "show", f"{spec['git']}:runs/paper/truth-{d}/map.csv"],
                    capture_output=True, text=True, check=True,
                ).stdout  # fmt: skip
                f = Path(tmp) / f"{d}.csv"
                f.write_text(text)
                out[d] = load_reward_map(f, FIELD_2015, RULES, False)
        return out
    root = Path(spec["root"])
    out = {
        d: load_reward_map(root / f"truth-{d}" / "map.csv", FIELD_2015, RULES, False)
        for d in DEFENSES
    }
    if spec.get("contrast"):
        pts, plans = out["time"].points, out["time"].plans
        out.update({f"c{c:g}": contrast_map(c, pts, plans) for c in CONTRASTS})
    return out


def committed(spec: dict, key: str) -> dict[str, np.ndarray]:
    """The set's committed regret arrays for one map, by learner."""
    if "cache" in spec:
        return {
            f.name[len(key) + 1 : -4]: np.load(f)
            for f in sorted(Path(spec["cache"]).glob(f"{key}_*.npy"))
        }
    if "simulated" in spec:
        path = Path(spec["simulated"].format(key)) / "records.csv"
        rows = list(csv.DictReader(open(path)))
        runs = 1 + max(int(r["run"]) for r in rows)
        kicks = 1 + max(int(r["kick"]) for r in rows)
        reg = np.full((runs, kicks), np.nan)
        for r in rows:
            reg[int(r["run"]), int(r["kick"])] = float(r["regret"])
        return {"gp-ucb": reg}
    return {}


def check_continuous(spec: dict, key: str, truth: RewardMap, arrays: dict) -> dict:
    """The regenerated continuous-spot arrays against the committed per-kick means."""
    worst = {}
    for name in CONTINUOUS_LEARNERS:
        path = Path(spec["surrogate"]) / key / name / "per_kick.csv"
        rows = list(csv.DictReader(open(path)))
        ref = np.array([float(r["regret_mean"]) for r in rows])
        got = arrays[name].mean(axis=0)
        err = float(np.abs(got[: len(ref)] - ref).max())
        if err > 1e-6:
            raise RuntimeError(f"{path}: regenerated mean differs by {err:g}")
        worst[name] = err
    return {"checked_against": str(Path(spec["surrogate"]) / key), "max_abs_error": worst}


def check_spots(spec: dict, key: str, truth: RewardMap) -> int:
    """The simulated runs' spots are the ones ContinuousSpots draws for their seed."""
    from fkmujoco.learning.loop import kick_generators

    path = Path(spec["simulated"].format(key)) / "records.csv"
    sampler = ContinuousSpots(truth)
    n = 0
    for r in csv.DictReader(open(path)):
        s = sampler(kick_generators(spec["seed"], int(r["run"]), int(r["kick"]))[0])
        if abs(s[0] - float(r["x"])) > 1e-9 or abs(s[1] - float(r["y"])) > 1e-9:
            raise RuntimeError(f"{path}: run {r['run']} kick {r['kick']} has another spot")
        n += 1
    return n


def check_random(spec: dict, truth: RewardMap, committed_random: np.ndarray) -> dict:
    """Random's committed array made again on this map with this protocol, to the bit:
    its regret is the map's (best minus chosen rbar), so equality says the map, the spots
    and the seed are those the committed learners ran with."""
    runs, kicks = committed_random.shape
    again = regret(lambda: make_policy("random", truth.plans), truth, spec["spots"],
                   spec["seed"], runs, kicks)  # fmt: skip
    if not np.array_equal(again, committed_random):
        raise RuntimeError(f"{spec['cache']}: random's array is not this map's and protocol's")
    return {"random_identical": [int(runs), int(kicks)]}


def run(out: Path = OUT) -> dict:
    result: dict = {"sets": {}, "environment": environment()}
    arrays: dict[str, np.ndarray] = {}
    for set_name, spec in SETS.items():
        entry: dict = {"protocol": {k: v for k, v in spec.items()}, "maps": {}}
        for key, truth in maps_of(spec).items():
            regs = committed(spec, key)
            runs = spec["runs"]
            for name in IDEAL:
                reg = regret(ideal_factory(name, truth), truth, spec["spots"], spec["seed"],
                             runs, spec["kicks"])  # fmt: skip
                regs[name] = reg
                arrays[f"{set_name}/{key}/{name}"] = reg
            m: dict = {"lead": map_contrast(truth)}
            if "surrogate" in spec:
                for name in CONTINUOUS_LEARNERS:
                    made = policy_factory(name, truth)
                    reg = regret(made, truth, "continuous", spec["seed"], runs, spec["kicks"])
                    regs[name] = reg
                    arrays[f"{set_name}/{key}/{name}"] = reg
                m["check"] = check_continuous(spec, key, truth, regs)
            if "simulated" in spec:
                m["check"] = {"spots_identical": check_spots(spec, key, truth)}
            if "cache" in spec and "random" in regs:
                m["check"] = check_random(spec, truth, regs["random"])
            n = min(len(r) for r in regs.values())
            idx = resamples(n)
            regs = {k: v[:n] for k, v in regs.items()}
            m["runs_compared"] = n
            m["learners"] = {k: window(v, idx) for k, v in regs.items() if k != "oracle"}
            if "gp-ucb" in regs:
                m["gp_ucb_minus_ideal"] = difference(regs["gp-ucb"], regs["ideal"], idx)
                for lib in ("library-loo", "library-loo-variants", "library-own"):
                    if lib in regs:
                        m[f"{lib}_minus_gp_ucb"] = difference(regs[lib], regs["gp-ucb"], idx)
                if "random" in regs:
                    m["gp_ucb_spot_corrected"] = spot_corrected(regs["gp-ucb"], regs["random"], idx)
            m["thompson_minus_ideal"] = difference(regs["ideal-thompson"], regs["ideal"], idx)
            entry["maps"][key] = m
            g = m["learners"].get("gp-ucb", {})
            i = m["learners"]["ideal"]
            print(
                f"{set_name:22s} {key:9s} ideal {i['kicks1_3']:.3f} -> {i['kicks16_20']:.3f} "
                f"({i['ratio']}) gp-ucb {g.get('kicks16_20')}",
                flush=True,
            )
        result["sets"][set_name] = entry
    out.mkdir(parents=True, exist_ok=True)
    with atomic_path(out / "regret.npz") as tmp, open(tmp, "wb") as f:
        np.savez_compressed(f, **arrays)
    write_result(out / "ideal-bounds.json", json.dumps(result, indent=1) + "\n")
    return result


def build_parser() -> argparse.ArgumentParser:
    p = study_parser("studies.ideal_bounds", __doc__)
    p.add_argument("out", nargs="?", type=Path, default=REPO / OUT, help="output folder")
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m studies.ideal_bounds``: every control set's bound, into OUT."""
    return run_study(build_parser(), lambda args: run(args.out) and None, argv)


if __name__ == "__main__":
    raise SystemExit(main())
