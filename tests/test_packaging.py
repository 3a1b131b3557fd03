"""A packaged install works: the wheel carries the MJCF files, every data file
(the truth maps ``demo`` scores against among them), the licence and ``py.typed``,
and an installed (not editable) package finds them from any directory.

An editable install sees the source tree, so a file that lives beside the
package but not in it (``models/`` before it moved into ``fkmujoco/models``, the
truth maps before they moved into ``fkmujoco/data/truth``) works there and nowhere
else; only a wheel tells. The wheel is installed into an empty venv beside the
locked versions of its dependencies, from uv's cache (``make test`` filled it), so
that no test needs the network."""

from __future__ import annotations

import email.parser
import os
import re
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
UV = Path(sys.executable).with_name("uv")
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def _package_files() -> set[str]:
    """Every non-Python file under fkmujoco/ that git tracks: what the wheel must ship."""
    out = subprocess.run(
        ["git", "ls-files", "fkmujoco"], cwd=ROOT, capture_output=True, text=True, check=True
    ).stdout.split()
    return {p for p in out if not p.endswith(".py")}


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    if not UV.exists():
        pytest.skip("uv is not in this environment (make test installs it)")
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [str(UV), "build", "--wheel", "-q", "-o", str(out), str(ROOT)], check=True, timeout=300
    )
    (whl,) = out.glob("fkmujoco-*.whl")
    return whl


@pytest.fixture(scope="module")
def venv(wheel: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An empty venv, then the locked dependencies (``uv sync`` without the project and
    without extras, offline) and the wheel without its dependencies."""
    venv = tmp_path_factory.mktemp("installed") / "venv"
    subprocess.run([str(UV), "venv", "-q", "--python", sys.executable, str(venv)], check=True)
    env = {**os.environ, "UV_PROJECT_ENVIRONMENT": str(venv)}
    env.pop("VIRTUAL_ENV", None)
    sync = [str(UV), "sync", "-q", "--locked", "--offline", "--no-install-project"]
    subprocess.run([*sync, "--python", str(venv / "bin" / "python")], cwd=ROOT, env=env,
                   check=True, timeout=600)  # fmt: skip
    env = {**os.environ, "VIRTUAL_ENV": str(venv)}
    env.pop("UV_PROJECT_ENVIRONMENT", None)
    install = [str(UV), "pip", "install", "-q", "--offline", "--no-deps", str(wheel)]
    subprocess.run(install, env=env, check=True, timeout=300)
    return venv


def _run(venv: Path, cwd: Path, *argv: str, timeout: float = 120) -> subprocess.CompletedProcess:
    """``argv`` run with the venv's executables first, from ``cwd``, outside any venv."""
    env = {k: v for k, v in os.environ.items() if k not in ("VIRTUAL_ENV", "PYTHONPATH")}
    env["PATH"] = f"{venv / 'bin'}{os.pathsep}{env.get('PATH', '')}"
    exe = venv / "bin" / argv[0]
    return subprocess.run([str(exe), *argv[1:]], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=timeout)  # fmt: skip


def test_wheel_ships_models_and_data(wheel: Path) -> None:
    names = set(zipfile.ZipFile(wheel).namelist())
    wanted = _package_files()
    assert {"fkmujoco/models/ssl_field.xml", "fkmujoco/models/ssl_robot.xml"} <= wanted
    assert "fkmujoco/data/plans.toml" in wanted
    missing = wanted - names
    assert not missing, f"not in the wheel: {sorted(missing)}"
    py = {p for p in names if p.startswith("fkmujoco/") and p.endswith(".py")}
    assert "fkmujoco/physics/scene.py" in py and "fkmujoco/cli.py" in py
    assert "fkmujoco/py.typed" in names
    assert {f"fkmujoco/data/truth/{d}/map.csv" for d in ("time", "angle", "combined")} <= names
    info = f"fkmujoco-{PYPROJECT['version']}.dist-info"
    assert f"{info}/licenses/LICENSE" in names


def test_wheel_metadata_is_complete(wheel: Path) -> None:
    """What ``pip show`` and an index page show: licence, authors, classifiers, extras."""
    with zipfile.ZipFile(wheel) as whl:
        (name,) = [n for n in whl.namelist() if n.endswith(".dist-info/METADATA")]
        meta = email.parser.Parser().parsestr(whl.read(name).decode())
    assert meta["Version"] == PYPROJECT["version"]
    assert meta["License-Expression"] == "Apache-2.0"
    assert meta["Author"] and meta["Keywords"]
    classifiers = meta.get_all("Classifier")
    assert "Typing :: Typed" in classifiers and len(classifiers) >= 5
    assert {"ray", "dev"} <= set(meta.get_all("Provides-Extra"))
    assert any(r.startswith("ray") and 'extra == "ray"' in r for r in meta.get_all("Requires-Dist"))


def test_installed_package_stands_alone(venv: Path, tmp_path: Path) -> None:
    """From an empty folder the installed package is the one imported, its version
    answers, and the truth maps it ships are read from inside it."""
    probe = (
        "import fkmujoco, pathlib; from fkmujoco.commands.demo import shipped_truth; "
        "print(pathlib.Path(fkmujoco.__file__).parent); print(shipped_truth('combined')); "
        "print(fkmujoco.__version__)"
    )
    out = _run(venv, tmp_path, "python", "-c", probe)
    assert out.returncode == 0, out.stderr
    package, truth, version = out.stdout.split()
    assert Path(package).is_relative_to(venv) and Path(truth).is_relative_to(Path(package))
    assert version == PYPROJECT["version"]
    v = _run(venv, tmp_path, "fkmujoco", "--version")
    assert v.returncode == 0 and v.stdout.startswith(
        f"fkmujoco {PYPROJECT['version']} on MuJoCo 4."
    )
    assert list(tmp_path.iterdir()) == []


def test_no_source_path_climbs_out_of_the_package() -> None:
    """``Path(__file__)`` climbs at most to ``fkmujoco/`` itself: nothing in the
    package reads the repository around it (``runs/``, ``docs/``)."""
    found, seen = [], 0
    for path in sorted((ROOT / "fkmujoco").rglob("*.py")):
        depth = len(path.relative_to(ROOT / "fkmujoco").parts) - 1  # parents[depth] is fkmujoco/
        text = path.read_text()
        for m in re.finditer(
            r"__file__\)(?:\.resolve\(\))?((?:\.parent)+|\.parents\[(\d+)\])", text
        ):
            up = int(m.group(2)) if m.group(2) else m.group(1).count(".parent") - 1
            seen += 1
            if up > depth:
                found.append(f"{path.relative_to(ROOT)}: {m.group(0)}")
    assert seen >= 2 and not found, found  # scene.py's models/, pass_scores.py's data/


@pytest.mark.slow
def test_installed_wheel_runs_from_another_directory(venv: Path, tmp_path: Path) -> None:
    """``fkmujoco scene`` and one ``fkmujoco kick`` from a directory outside the
    repository, with the installed wheel."""
    work = tmp_path / "elsewhere"
    work.mkdir()
    scene = _run(venv, work, "fkmujoco", "scene", "--out", "X.xml", timeout=900)
    assert scene.returncode == 0, scene.stderr
    assert "<mujoco" in (work / "X.xml").read_text()
    kick = _run(venv, work, "fkmujoco", "kick", "--plan", "fk3", "--defense", "combined",
                "--ball", "2.5", "1.5", timeout=900)  # fmt: skip
    assert kick.returncode == 0, kick.stderr
    site = next((venv / "lib").glob("python*/site-packages/fkmujoco"))
    assert not (site / "models").is_symlink() and (site / "models" / "ssl_robot.xml").is_file()


def test_installed_wheel_demo_in_an_empty_folder(venv: Path, tmp_path: Path) -> None:
    """``fkmujoco demo --kicks 3`` in an empty folder: it makes ``runs/demo`` and prints
    a regret table with numbers (the shipped truth map), not "n/a". About 35 s on the
    2-core machine, most of it numba compiling the kernels for the new install: not
    marked slow, so that ``make test`` (and CI) holds the installed package to it."""
    demo = _run(venv, tmp_path, "fkmujoco", "demo", "--kicks", "3", "--no-progress", timeout=900)
    assert demo.returncode == 0, demo.stderr
    rows = re.findall(r"^\s+(\d+)\s+(\d+\.\d{3}) \+- (\d+\.\d{3})\s", demo.stdout, re.MULTILINE)
    assert [r[0] for r in rows] == ["1", "3"], demo.stdout
    assert "n/a" not in demo.stdout and "shipped as fkmujoco/data/truth/combined" in demo.stdout
    assert (tmp_path / "runs" / "demo" / "results.json").is_file()
    assert len(list((tmp_path / "runs" / "demo" / "episodes").glob("*.rrd"))) == 3


def test_citation_cites_this_version_and_the_paper() -> None:
    """CITATION.cff (checked valid against CFF 1.2.0 with cffconvert 2.0.0 when it was
    written) says the version and licence pyproject.toml says, and cites the paper."""
    import yaml

    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"
    assert cff["version"] == PYPROJECT["version"] and cff["license"] == PYPROJECT["license"]
    (paper,) = cff["references"]
    assert (
        paper["title"] == "Online Learning of Robot Soccer Free Kick Plans Using a Bandit Approach"
    )
    assert [a["family-names"] for a in paper["authors"]] == ["Mendoza", "Simmons", "Veloso"]
    assert paper["year"] == 2016 and "ICAPS 2016" in paper["conference"]["name"]
    assert (ROOT / "LICENSE").read_text().split()[:3] == ["Apache", "License", "Version"]
