"""jointnet's BLAS thread policy (jointnet._threads): which limit applies, and that the
entry points apply it and restore the pool. Speed is measured in
benchmarks/bench_threads.py, never here."""

from __future__ import annotations

import numpy as np
import pytest
from threadpoolctl import threadpool_info

from jointnet._threads import BLAS_ENV_VARS, ENV_VAR, blas_thread_limit, blas_threads
from jointnet.errors import InputError


def _blas_threads() -> list[int]:
    return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]


@pytest.fixture
def clean_env(monkeypatch):
    for v in (ENV_VAR, *BLAS_ENV_VARS):
        monkeypatch.delenv(v, raising=False)
    return monkeypatch


def test_default_is_one_thread(clean_env) -> None:
    assert blas_thread_limit() == 1


def test_an_explicit_choice_wins(clean_env) -> None:
    assert blas_thread_limit(3) == 3
    assert blas_thread_limit(0) is None  # leave the pool alone
    clean_env.setenv(ENV_VAR, "2")
    assert blas_thread_limit() == 2
    clean_env.setenv(ENV_VAR, "default")
    assert blas_thread_limit() is None


def test_a_users_blas_variable_is_respected(clean_env) -> None:
    clean_env.setenv("OPENBLAS_NUM_THREADS", "2")
    assert blas_thread_limit() is None
    clean_env.setenv(ENV_VAR, "1")  # jointnet's own variable is more specific
    assert blas_thread_limit() == 1


@pytest.mark.parametrize("raw", ["two", "-1", "1.5"])
def test_a_bad_variable_is_named(clean_env, raw) -> None:
    clean_env.setenv(ENV_VAR, raw)
    with pytest.raises(InputError, match=f"{ENV_VAR}.*got '{raw}'"):
        blas_thread_limit()


def test_a_bad_count_is_named() -> None:
    with pytest.raises(InputError, match="blas_threads.n"):
        blas_thread_limit(-2)


def test_the_limit_is_restored_and_an_outer_one_is_kept(clean_env) -> None:
    before = _blas_threads()
    with blas_threads() as n:
        assert n == 1 and set(_blas_threads()) == {1}
        with blas_threads() as inner:  # an entry point inside keeps the outer limit
            assert inner == 1 and set(_blas_threads()) == {1}
    with blas_threads(2):
        with blas_threads() as inner:  # the caller's explicit count stands
            assert inner == 2 and set(_blas_threads()) == {2}
    with blas_threads(0):
        with blas_threads() as inner:  # "leave the pool alone" stands too
            assert inner is None and _blas_threads() == before
    assert _blas_threads() == before


def test_entry_points_run_limited_and_restore(clean_env, monkeypatch) -> None:
    import importlib

    import frames

    from jointnet.reduction import joint_modes

    jm_module = importlib.import_module("jointnet.reduction.joint_modes")  # not the function

    seen: list[list[int]] = []
    orig = jm_module.small_eig

    def spy(*a, **k):
        seen.append(_blas_threads())
        return orig(*a, **k)

    monkeypatch.setattr(jm_module, "small_eig", spy)
    before = _blas_threads()
    jm = joint_modes(frames.truss_mast(2), 1)
    assert np.all(np.isfinite(jm.f_contact))
    assert seen and all(set(s) == {1} for s in seen)
    assert _blas_threads() == before


def test_a_library_loaded_inside_a_block_is_limited_by_the_next_entry_point(clean_env) -> None:
    # the CLI enters its block before the command imports scipy (and scipy's own
    # OpenBLAS); the entry points inside apply the block's limit again
    import subprocess
    import sys

    code = (
        "import numpy\n"
        "from jointnet._threads import blas_threads\n"
        "from threadpoolctl import threadpool_info\n"
        "with blas_threads():\n"
        "    import scipy.linalg\n"
        "    with blas_threads():\n"
        "        print(sorted({i['num_threads'] for i in threadpool_info()"
        " if i['user_api'] == 'blas'}))\n"
    )
    env = {k: v for k, v in __import__("os").environ.items() if k not in BLAS_ENV_VARS}
    env.pop(ENV_VAR, None)
    root = str(__import__("pathlib").Path(__file__).resolve().parents[1])  # this checkout
    env["PYTHONPATH"] = root
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, cwd=root, capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[1]"
