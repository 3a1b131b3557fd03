"""Every command's options fed generated values (Hypothesis): the answer is exit 0
or exit 2 with one line, never a traceback, and nothing is written on exit 2.

The default suite feeds the options that are checked before any simulation
(fast); ``-m slow`` feeds every option of every command, valid values included
(which then run: a kick, a tiny truth study, a learning run)."""

from __future__ import annotations

import contextlib
import io
import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from fkmujoco.cli import main

NUMBERS = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "-1", "-0.5", "0", "1e400", "1e30", "abc", "", "1,5"]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(max_value=-1).map(str),
    st.integers(min_value=10**12).map(str),
)
"""Non-finite, negative, zero, huge and not numbers at all."""
REFUSED_NUMBERS = st.sampled_from(
    ["nan", "inf", "-inf", "-1", "1e400", "abc", "", "1,5", "-7.5", "99999999999999999999999"]
)
"""Values that every numeric option of these commands must refuse (no whole
number option takes them, no spot, step or range means them)."""
PATH_KINDS = st.sampled_from(["file", "folder", "missing", "missing-parent", "binary"])


def _path(tmp: Path, kind: str) -> str:
    if kind == "file":
        p = tmp / "a_file.txt"
        p.write_text("not what you expect\n")
    elif kind == "binary":
        p = tmp / "random.bin"
        p.write_bytes(bytes(range(256)) * 4)
    elif kind == "folder":
        p = tmp / "a_folder"
        p.mkdir(exist_ok=True)
    elif kind == "missing":
        p = tmp / "missing"
    else:
        p = tmp / "no" / "such" / "place"
    return str(p)


def _snapshot(root: Path) -> dict[str, int]:
    return {
        str(p.relative_to(root)): p.stat().st_size
        for p in root.rglob("*")
        if p.is_file() or p.is_dir()
    }


def _run(argv: list[str], root: Path) -> tuple[int, str]:
    before = _snapshot(root)
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(argv)  # an exception here is the traceback a user would see
    text = err.getvalue()
    assert code in (0, 2), (argv, code, text)
    assert "Traceback" not in text, (argv, text)
    if code == 2:
        lines = [ln for ln in text.strip().splitlines() if not ln.startswith("fkmujoco: warning")]
        assert len(lines) == 1, (argv, text)
        assert _snapshot(root) == before, (argv, "wrote something on exit 2")
    return code, text


LEARN_BASE = ["learn", "--runs", "2", "--kicks", "3", "--no-progress", "--json"]
LEARN_NUMBERS = [
    "--beta", "--length-scale", "--amplitude", "--noise", "--prior-mean", "--epsilon",
    "--delta", "--plan-correlation", "--runs", "--kicks", "--seed", "--workers",
]  # fmt: skip
LEARN_PATHS = ["--truth", "--prior-map", "--out", "--record", "--config"]
FAST_REFUSALS = [
    ["truth", "--defense", "time", "--grid"],
    ["truth", "--defense", "time", "--kicks-per-plan"],
    ["truth", "--defense", "time", "--seed"],
    ["truth", "--defense", "time", "--workers"],
    ["truth", "--defense", "time", "--address"],
    ["learn", "--runs", "2", "--address"],
    ["truth", "--defense", "time", "--x-range", "0.5"],
    ["truth", "--defense", "time", "--y-range", "0.5"],
    ["kick", "--plan", "fk1", "--defense", "none", "--seed"],
    ["kick", "--plan", "fk1", "--defense", "none", "--ball", "2.5"],
    ["demo", "--seed"],
    ["demo", "--kicks"],
    ["replay", "nowhere", "--kicks"],
]


@pytest.fixture
def root(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    return tmp_path


_FAST = settings(
    max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


@_FAST
@given(option=st.sampled_from(LEARN_NUMBERS), value=NUMBERS)
# drawn once by Hypothesis in a fresh clone's make test (2026-12-17): amplitude**2
# overflowed; a denormal length scale gave NaN predictions. Always tried now.
@example(option="--amplitude", value="1.3407807929942597e+154")
@example(option="--length-scale", value="1e-320")
def test_learn_numbers(root, option, value):
    if option in ("--runs", "--kicks", "--workers") and value.isdigit() and int(value) > 1:
        value = "-" + value  # valid, but more runs or processes would only be slow
    _run([*LEARN_BASE, option, value], root)


@_FAST
@given(option=st.sampled_from(LEARN_PATHS), kind=PATH_KINDS)
def test_learn_paths(root, option, kind):
    _run([*LEARN_BASE, option, _path(root, kind)], root)


@_FAST
@given(prefix=st.sampled_from(FAST_REFUSALS), value=REFUSED_NUMBERS)
# a huge grid step was taken once (a study of one spot, 6000 kicks): always tried
@example(prefix=["truth", "--defense", "time", "--grid"], value="99999999999999999999999")
def test_numbers_refused_before_anything_runs(root, prefix, value):
    # a ball coordinate of -1 is on the field (y = -1 is a legal spot): the one value of
    # the list that a spot may take
    assume(not ("--ball" in prefix and value == "-1"))
    code, _ = _run([*prefix, value, *(["1.5"] if prefix[-1] in ("--ball",) else [])], root)
    assert code == 2


REFUSED_AROUND_A_PATH = {
    "truth": ["truth", "--defense", "time", "--grid", "-1"],
    "kick": ["kick", "--plan", "fk1", "--defense", "none", "--ball", "nan", "1.5"],
}
"""With a path that is fine, these still refuse (so no study or kick is run)."""


@_FAST
@given(
    command=st.sampled_from(
        [
            ["truth", "--out"],
            ["truth", "--config"],
            ["truth", "--record"],
            ["truth", "--plans"],
            ["scene", "--out"],
            ["inspect"],
            ["replay"],
            ["kick", "--plans"],
            ["kick", "--record"],
        ]
    ),
    kind=PATH_KINDS,
)
def test_paths(root, command, kind):
    path = _path(root, kind)
    if command[0] == "scene" and kind == "missing":
        path += ".xml"
    base = REFUSED_AROUND_A_PATH.get(command[0], command[:1])
    if command[-1] == "--config":
        base = ["truth"]
    _run([*base, *command[1:], path], root)


@pytest.mark.slow
@settings(max_examples=30, deadline=None, suppress_health_check=list(HealthCheck))
@given(
    argv=st.one_of(
        st.tuples(
            st.just(["kick", "--plan", "fk1", "--defense", "none", "--ball"]), NUMBERS, NUMBERS
        ),
        st.tuples(
            st.just(
                ["truth", "--defense", "none", "--kicks-per-plan", "1", "--workers", "1", "--grid"]
            ),
            NUMBERS,
        ),
        st.tuples(st.just(["demo", "--kicks", "1", "--no-progress", "--seed"]), NUMBERS),
    )
)
def test_every_value_slow(root, argv):
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    _run([*argv[0], *argv[1:]], root)
