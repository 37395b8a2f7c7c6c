"""Tolerance sweeps: specs, the lockstep stepper against step_decay, serial vs Dask, CLI."""

import dataclasses
import json
import runpy
import sys
from pathlib import Path

import numpy as np
import pytest
from sweep_models import paper_law_mast

import jointnet
from jointnet.catalogue import write_structure_files
from jointnet.cli import main
from jointnet.decay.slack import offset_consistent
from jointnet.errors import InputError
from jointnet.sweeps import apply_batch, apply_sample, prepare
from jointnet.sweeps.base import law_from_states
from jointnet.sweeps.run import design, sweep
from jointnet.sweeps.spec import parse_distribution, parse_variation
from jointnet.sweeps.stepper import batch_from_inputs, lockstep_ok, step_each, step_many

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def mast(tmp_path_factory):
    # the bundled mast with Eq. (28) (impact_law "paper"): the lockstep path of every kind
    # of sample; the measured law's sweeps are tested on the 2-bay mast below
    path, model = paper_law_mast(tmp_path_factory.mktemp("mast"))
    return path, model, prepare(model, clearance=True)


@pytest.fixture(scope="module")
def mast2_measured(tmp_path_factory):
    # the default law (drops measured on each joint's sides) on a small looped truss, with
    # measured tables at three restitutions over the range the tests draw
    d = tmp_path_factory.mktemp("mast2")
    path = write_structure_files("mast", d, options={"bays": 2, "elements_per_member": 1})["model"]
    model = jointnet.load(path)
    return model, prepare(model, restitution=(0.1, 0.5))


def test_distributions_ppf():
    u = np.linspace(0, 0.999, 7)
    assert np.all(np.diff(parse_distribution("uniform(1, 2)").ppf(u)) > 0)
    vals = parse_distribution("[1e-3, 3e-3, 5e-3]").ppf(u)
    assert set(vals.tolist()) == {1e-3, 3e-3, 5e-3}
    x = parse_distribution("normal(0.2, 0.05)").ppf(np.array([1e-9, 0.5]), 0.0, np.inf)
    assert x[0] >= 0.0  # truncated to mu's range
    # the truncation at 0 moves the median by sd * 2.5 Phi(-4) / phi(0) ~ 4e-6 (relative 2e-5)
    assert x[1] == pytest.approx(0.2, rel=1e-4)


@pytest.mark.parametrize(
    "text, words",
    [
        ("joints.*.mu=uniform(-0.1, 0.3)", "outside the range"),
        ("joints.*.clearance=normal(1e-5, 1e-5)", "outside the range"),
        ("joints.*.mue=uniform(0.1, 0.3)", "did you mean 'joints.*.mu'"),
        ("analysis.amplitud=[1e-3]", "did you mean 'analysis.amplitude'"),
        ("joints.*.e=unifrom(0, 1)", "did you mean 'uniform'"),
        ("joints.*.e=uniform(0.5, 0.1)", "lo < hi"),
        ("joints.*.e", "PATH=DISTRIBUTION"),
    ],
)
def test_bad_specs_one_line(text, words):
    with pytest.raises(InputError) as exc:
        parse_variation(text)
    assert words in str(exc.value) and "\n" not in str(exc.value)


def test_unknown_joint_and_bad_n(mast):
    _, model, _ = mast
    with pytest.raises(InputError, match="did you mean"):
        design(model, ["joints.kne_b0_c0.e=uniform(0, 1)"], 4)
    with pytest.raises(InputError, match="positive integer"):
        design(model, ["joints.*.e=uniform(0, 1)"], 0)


def test_design_reproducible_and_per_type(mast):
    _, model, _ = mast
    a = design(model, ["joints.knee.e=uniform(0, 1)"], 16, seed=3)
    b = design(model, ["joints.knee.e=uniform(0, 1)"], 16, seed=3)
    np.testing.assert_array_equal(a.values, b.values)  # same seed, same draws (no arithmetic)
    assert a.values.shape == (16, 24)  # 24 knee joints, one draw each
    t = design(model, ["joints.*.e=uniform(0, 1)"], 16, seed=3, per="type")
    assert len(t.columns) == len(model.joint_types)


def _assert_lockstep_matches_scalar(base, cols, n, cycles, grid):
    """Step the samples ``cols`` in lockstep and one by one, and compare every output.

    The lockstep and the scalar stepper solve the same equations in a different order
    (vectorised Newton vs quadratic, sums in another order): measured agreement 1e-13,
    1e-9 leaves room for another BLAS / CPU. Returns the batch and the per-sample inputs.
    """
    batch = apply_batch(base, cols, n)
    inps = [apply_sample(base, {k: float(v[i]) for k, v in cols.items()}) for i in range(n)]
    a = step_many(batch, cycles=cycles, peak_floor=None, grid=grid)
    b = step_each(inps, cols["analysis.amplitude"], cycles=cycles, peak_floor=None, grid=grid)
    for f in ("t50", "t10", "f_first", "f_last", "peak_end", "switch_t", "e_impact", "energy",
              "envelope"):  # fmt: skip
        np.testing.assert_allclose(getattr(a, f), getattr(b, f), rtol=1e-9, atol=1e-18,
                                   equal_nan=True, err_msg=f)  # fmt: skip
    np.testing.assert_array_equal(a.n_cycles, b.n_cycles)
    return batch, inps


def test_apply_batch_matches_apply_sample_and_lockstep_matches_step_decay(mast):
    _, model, base = mast
    rng = np.random.default_rng(0)
    n = 6
    cols = {f"joints.{nm}.e": rng.uniform(0, 0.6, n) for nm in base.names}
    cols["analysis.amplitude"] = rng.choice([2e-3, 5e-3], n)
    cols["analysis.delta_sl"] = rng.uniform(0.0, 0.02, n)
    batch, inps = _assert_lockstep_matches_scalar(base, cols, n, 300, np.linspace(0, 0.5, 20))
    ref = batch_from_inputs(inps, cols["analysis.amplitude"])
    # the same Eq. (28) evaluated through the vectorised twin: rounding only (1e-12)
    np.testing.assert_allclose(batch.cref, ref.cref, rtol=1e-12, atol=0)
    np.testing.assert_allclose(batch.xi_sl, ref.xi_sl, rtol=1e-12, atol=0)


def test_clearance_sample_law_matches_decay_input(mast):
    _, model, base = mast
    # the nominal clearances through the clearance path give the nominal law (the states
    # are recomputed on the same basis: identical solves, rounding only)
    vals = {f"joints.{nm}.clearance": base.inp.joints[j].eps for j, nm in enumerate(base.names)}
    inp = apply_sample(base, vals)
    np.testing.assert_allclose(inp.law.stiffness, base.inp.law.stiffness, rtol=1e-9)
    np.testing.assert_allclose(inp.law.breakpoints, base.inp.law.breakpoints, rtol=1e-12)
    ns = base._states[next(iter(base._states))]
    law = law_from_states(ns, float(base.jm.m_star_contact))
    np.testing.assert_allclose(law.stiffness, base.inp.law.stiffness, rtol=1e-12)
    # doubling every clearance doubles every eps_ref (linear), same release order
    vals2 = {k: 2 * v for k, v in vals.items()}
    inp2 = apply_sample(base, vals2)
    np.testing.assert_allclose(inp2.eps_ref, 2 * base.inp.eps_ref, rtol=1e-12)


def test_projection_reused_across_orders(mast):
    from jointnet.reduction.nested import nested_states

    _, _, base = mast
    jm = base.jm
    eps = jm.eps_ref * np.random.default_rng(4).uniform(0.5, 2.0, jm.eps_ref.size)
    j2 = dataclasses.replace(jm, eps_ref=eps)
    a = nested_states(j2, eigensolver="dense")
    b = nested_states(j2, eigensolver="dense", projected=base.projected)
    # the precomputed blocks are the same products, permuted: measured bit-identical;
    # 1e-12 allows a BLAS that blocks the products by position
    np.testing.assert_allclose(b.freq_hz, a.freq_hz, rtol=1e-12)
    np.testing.assert_array_equal(b.order, a.order)
    # the sample's law, solved by the base's sample solver, against the warm solver (as
    # jointnet run): frequencies measured 1.4e-9 apart on the mast, 1e-7 for another BLAS
    assert base.eigensolver in ("warm", "dense")
    vals = {f"joints.{nm}.clearance": base.inp.joints[j].eps * eps[list(jm.names).index(nm)]
            / jm.eps_ref[list(jm.names).index(nm)] for j, nm in enumerate(base.names)}  # fmt: skip
    inp = apply_sample(base, vals)
    w = nested_states(j2, eigensolver="warm")
    law = law_from_states(w, float(jm.m_star_contact))
    assert inp.slack_scale == 1.0  # the default: the joints' own eps_ref
    np.testing.assert_allclose(inp.law.breakpoints, law.breakpoints, rtol=1e-12)
    np.testing.assert_allclose(inp.law.stiffness, law.stiffness, rtol=1e-7)
    # a base whose law is scaled to the contact branch's offset (decay_input with
    # slack_offset=True): each sample is rescaled to its own joints' offset, which
    # scales with the clearances; alpha = S / S_law carries the two solvers' slopes'
    # 1e-7 into the breakpoints
    law0, a0 = offset_consistent(base.inp.law, sum(jt.slack_ref for jt in base.inp.joints))
    scaled = dataclasses.replace(base, inp=dataclasses.replace(base.inp, law=law0,
                                                               slack_scale=a0))  # fmt: skip
    inp_s = apply_sample(scaled, vals)
    law_s, alpha = offset_consistent(law, sum(jt.slack_ref for jt in inp_s.joints))
    assert a0 != 1.0 and alpha != 1.0
    assert inp_s.slack_scale == pytest.approx(alpha, rel=1e-7)
    np.testing.assert_allclose(inp_s.law.breakpoints, law_s.breakpoints, rtol=1e-7)
    np.testing.assert_allclose([jt.slack_ref for jt in inp_s.joints],
                               [jt.slack_ref for jt in inp.joints], rtol=1e-15)  # fmt: skip


def test_sample_solver_rule():
    from jointnet.sweeps.base import WARM_ITERATIONS_MAX, _sample_solver

    assert _sample_solver({"warm_iterations": [1, 1, 2]}) == "warm"
    assert _sample_solver({"warm_iterations": [3, 4, 3]}) == "dense"
    assert _sample_solver({"warm_iterations": []}) == "warm"  # all states dense anyway
    assert 2 < WARM_ITERATIONS_MAX < 3.2  # between the antenna's 2.1 and the mast's 3.2


def test_serial_equals_dask(mast):
    distributed = pytest.importorskip("dask.distributed")
    _, model, base = mast
    vs = ["joints.*.e=uniform(0.3, 0.8)", "analysis.amplitude=[3e-3, 5e-3]"]
    # clearance samples too: their own nested states on the workers (6 samples, 2 chunks)
    vc = ["joints.knee.clearance=uniform(15e-6, 35e-6)"]
    serial = sweep(model, vs, 40, seed=2, base=base)
    serial_c = sweep(model, vc, 6, seed=2, base=base)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cl, distributed.Client(cl) as c:
        par = sweep(model, vs, 40, seed=2, client=c, base=base)
        par_c = sweep(model, vc, 6, seed=2, client=c, base=base)
    assert np.unique(serial.samples["t50_s"]).size > 2  # restitution matters in this range
    # identical by construction: the same chunks through the same function; a tolerance
    # would hide a chunking or ordering bug
    for a, b in ((serial, par), (serial_c, par_c)):
        for k in ("t50_s", "t10_s", "f_last_hz", "last_contact_s", "energy_J"):
            np.testing.assert_array_equal(a.samples[k], b.samples[k], err_msg=k)
        np.testing.assert_array_equal(a.joints["switch_t_s"], b.joints["switch_t_s"])


def test_cli_sweep_and_model_table(mast, tmp_path):
    path, _, _ = mast
    text = Path(path).read_text() + (
        '\n[sweep]\nn = 8\nseed = 1\nsampler = "lhs"\n'
        '[sweep.vary]\n"joints.*.e" = "uniform(0.1, 0.3)"\n"analysis.amplitude" = [3e-3, 5e-3]\n'
    )
    model = Path(path).with_name("swept.toml")
    model.write_text(text)
    out = tmp_path / "o"
    assert main(["sweep", str(model), "-o", str(out), "--csv", "--no-plot", "--no-progress"]) == 0
    assert (out / "samples.csv").is_file() and (out / "joints.csv").is_file()
    import csv

    with open(out / "samples.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    with open(out / "joints.csv", newline="") as fh:
        jrows = list(csv.DictReader(fh))
    # jointnet._csv's cells: floats in full (repr), NaN empty
    assert len(rows) == 8 and len(jrows) == 8 * len(mast[2].names)
    assert all(float(r["t50_s"]) > 0 and r["t50_s"] == repr(float(r["t50_s"])) for r in rows)
    assert {r["analysis.amplitude"] for r in rows} <= {"0.003", "0.005"}
    assert all(c == "" or float(c) >= 0 for c in (r["switch_t_s"] for r in jrows))
    summ = json.loads((out / "summary.json").read_text())
    assert summ["n"] == 8 and summ["sampler"] == "lhs"
    assert abs(sum(summ["p_last_to_rattle"].values()) - 1.0) < 1e-12  # fractions of 8


def test_cli_bad_spec_exit_2(mast, tmp_path, capsys):
    path, _, _ = mast
    code = main(["sweep", str(path), "-o", str(tmp_path), "--vary", "joints.*.mu=uniform(-1, 1)"])
    assert code == 2
    err = capsys.readouterr().err
    assert "outside the range" in err and err.count("\n") == 1


def test_example_script(tmp_path, monkeypatch):
    monkeypatch.setattr(sys, "argv", ["sweep_mast.py", str(tmp_path), "16"])
    runpy.run_path(str(ROOT / "examples" / "sweep_mast.py"), run_name="__main__")
    assert (tmp_path / "summary.json").is_file() and (tmp_path / "tornado.png").is_file()


@pytest.mark.parametrize(
    "text, words",
    [
        ("sections.longeronn.wall=uniform(0.8e-3, 1.2e-3)", "did you mean 'longeron'"),
        ("sections.longeron.wal=uniform(0.8e-3, 1.2e-3)", "did you mean 'sections.longeron.wall'"),
        ("sections.longeron.wall=uniform(0, 1e-3)", "outside the range (0, inf) of wall"),
        ("materials.al.nu=uniform(0.3, 0.6)", "outside the range (-1, 0.5) of nu"),
        ("joints.*.e=uniform(0.5, 1.5)", "outside the range [0, 1] of e"),
        ("joints.knee.clearance=[1e-5, -1e-5]", "outside the range (0, inf) of clearance"),
        ("geometry.longeron.wall=[1e-3]", "unknown parameter table 'geometry'"),
    ],
)
def test_bad_paths_and_ranges_against_the_model(mast, text, words):
    _, model, _ = mast
    with pytest.raises(InputError) as exc:
        design(model, [text], 4)
    assert words in str(exc.value) and "\n" not in str(exc.value)


@pytest.mark.parametrize("n", ["0", "-3"])
def test_cli_n_not_positive_exit_2(mast, tmp_path, capsys, n):
    path, _, _ = mast
    code = main(["sweep", str(path), "-o", str(tmp_path), "-n", n, "--vary",
                 "joints.*.e=uniform(0.1, 0.3)"])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2 and "-n" in err and "must be > 0" in err and err.count("\n") == 1


def test_cli_model_table_error_names_the_file(mast, tmp_path, capsys):
    path, _, _ = mast
    model = Path(path).with_name("bad_sweep.toml")
    model.write_text(Path(path).read_text()
                     + '\n[sweep]\n[sweep.vary]\n"joints.kne_b0_c0.e" = "uniform(0.1, 0.3)"\n')
    code = main(["sweep", str(model), "-o", str(tmp_path / "o"), "-n", "4", "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2 and str(model) in err and "did you mean" in err and err.count("\n") == 1


def test_restitution_of_measured_joints_blends_the_grid_tables(mast, mast2_measured):
    from jointnet.impact.law import blend_drops

    model, base = mast2_measured
    measured = [j for j, jt in enumerate(base.inp.joints) if jt.impact_drop is not None]
    assert measured and base.e_grid is not None and base.e_grid.size == 3
    j = measured[0]
    name = base.names[j]
    # at a grid value: that value's measured table
    for g, tab in zip(base.e_grid, base.e_tables[j], strict=True):
        inp = apply_sample(base, {f"joints.{name}.e": float(g)})
        np.testing.assert_allclose(inp.joints[j].impact_drop.drop, np.interp(
            inp.joints[j].impact_drop.rho, tab.rho, tab.drop), rtol=1e-12)  # fmt: skip
    inp = apply_sample(base, {f"joints.{name}.e": 0.2})
    want = blend_drops(base.e_tables[j], base.e_grid, 0.2)
    np.testing.assert_allclose(inp.joints[j].impact_drop.drop, want.drop, rtol=1e-12)
    # a base prepared without the restitution range says so, in one line
    _, _, b = mast
    jt = b.inp.joints[0]
    from jointnet.impact.measure import ImpactDrop

    drop = ImpactDrop(np.array([1.5, 10.0]), np.array([0.1, 0.3]), jt.eps_ref)
    j0 = dataclasses.replace(jt, impact_drop=drop)
    bb = dataclasses.replace(b, inp=dataclasses.replace(b.inp, joints=(j0, *b.inp.joints[1:])))
    with pytest.raises(InputError) as exc:
        apply_sample(bb, {f"joints.{j0.name}.e": 0.3})
    assert "restitution=" in str(exc.value) and "\n" not in str(exc.value)


def test_lockstep_with_measured_tables_matches_step_decay(mast2_measured):
    model, base = mast2_measured
    assert base.inp._tab.index.size > 0  # the default law measured the looped joints
    rng = np.random.default_rng(5)
    n = 5
    cols = {f"joints.{nm}.mu": rng.uniform(0.1, 0.4, n) for nm in base.names}
    cols.update({f"joints.{nm}.e": rng.uniform(0.1, 0.5, n) for nm in base.names})
    cols["analysis.amplitude"] = rng.choice([2e-3, 5e-3], n)
    cols["analysis.delta_sl"] = rng.uniform(0.0, 0.02, n)
    grid = np.linspace(0, 0.3, 20)
    batch, inps = _assert_lockstep_matches_scalar(base, cols, n, 400, grid)
    assert batch.tab_grid is not None  # the restitutions blend the grid tables
    # samples that stop at different cycles (the lockstep's gathers of the moving ones)
    a = step_many(batch, cycles=400, peak_floor=1e-3, grid=grid)
    b = step_each(inps, cols["analysis.amplitude"], cycles=400, peak_floor=1e-3, grid=grid)
    assert np.unique(b.n_cycles).size > 1
    np.testing.assert_array_equal(a.n_cycles, b.n_cycles)
    for f in ("t50", "peak_end", "e_impact", "energy", "envelope"):
        # the same equations in another order (as the Eq. 28 lockstep test): 1e-9
        np.testing.assert_allclose(getattr(a, f), getattr(b, f), rtol=1e-9, atol=1e-18,
                                   equal_nan=True, err_msg=f)  # fmt: skip
    # a restitution sample of a measured joint has its own table (the scalar stepper's
    # inputs differ), and a sweep of it runs on the lockstep path
    e_inp = apply_sample(base, {f"joints.{base.names[0]}.e": 0.45})
    if base.inp.joints[0].impact_drop is not None:
        assert not lockstep_ok([base.inp, e_inp])
    res = sweep(model, ["joints.*.e=uniform(0.1, 0.5)"], 6, seed=1, base=base)
    assert np.all(np.isfinite(res.samples["t50_s"]))
    # a start peak above what the base's tables cover is refused, in one line
    big = 2.0 * base.peak_max
    with pytest.raises(InputError) as exc:
        sweep(model, [f"analysis.amplitude=[{base.amplitude!r}, {big!r}]"], 2, base=base)
    assert "peak_max" in str(exc.value) and "\n" not in str(exc.value)


def test_segments_equal_the_blended_tables(mast2_measured):
    # the lockstep's per-sample segments (restitution weights fixed per sample) against the
    # grid tables evaluated one by one and blended with the same weights
    from jointnet.sweeps.base import _restitution_tables
    from jointnet.sweeps.stepper import _Segments

    _, base = mast2_measured
    rng = np.random.default_rng(3)
    n = 7
    e = {j: rng.uniform(0.1, 0.5, n) for j in range(base.inp.n_joints)
         if base.inp.joints[j].impact_drop is not None}  # fmt: skip
    sets, wts = _restitution_tables(base, e, n)
    seg = _Segments.of(sets, wts)
    hi = 4.0 * float(np.max(sets[0].eps_ref * sets[0].rho[:, -1]))
    for w in (rng.uniform(0.0, hi, n), np.full(n, 1e-9), np.full(n, 10.0 * hi)):
        k = seg.start(w)
        d0, b, w0, _ = seg.pick(k, np.arange(n)[:, None], np.arange(k.shape[1])[None, :])
        got = d0 + b * (w[:, None] - w0)
        want = sum(wts[:, :, g] * tb(w) for g, tb in enumerate(sets))
        # the same linear interpolation in another form: rounding only
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-20)


def test_geometry_sample_matches_the_edited_model_file(mast, tmp_path):
    path, model, _ = mast
    from jointnet.reduction import joint_modes

    base = prepare(model, geometry=True, path=path)
    inp = apply_sample(base, {"sections.longeron.wall": 1.2e-3})
    text = Path(path).read_text()
    assert text.count("wall = 0.001") >= 1
    edited = Path(path).with_name("thick.toml")
    i = text.index("[sections.longeron]")
    j = text.index("wall = 0.001", i)
    edited.write_text(text[:j] + "wall = 0.0012" + text[j + len("wall = 0.001"):])
    jm = joint_modes(jointnet.load(edited), base.mode)
    # the same FE model through the same reduction (the states by the base's sample
    # solver, agreeing with the warm one to ~1e-9 in frequency): 1e-9 on the contact
    # frequency, which both compute by the same eigensolve
    # the contact segment's slope is m*_c (2 pi f_c)^2 (docs/force-law.md)
    k_c = float(jm.m_star_contact * (2 * np.pi * jm.f_contact) ** 2)
    assert float(inp.law.stiffness[-1]) == pytest.approx(k_c, rel=1e-9)
    # and the wall matters: 20 % thicker moves the contact slope by more than 1e-3
    assert abs(float(inp.law.stiffness[-1]) / float(base.inp.law.stiffness[-1]) - 1) > 1e-3
    # a list of two walls over six samples rebuilds two models (cached by their values)
    res = sweep(model, ["sections.longeron.wall=[0.9e-3, 1.1e-3]"], 6, seed=0, base=base)
    assert len(base._models) == 3 and np.all(np.isfinite(res.samples["t50_s"]))


def test_sweep_study_example(tmp_path, monkeypatch):
    monkeypatch.setattr(sys, "argv", ["sweep_study.py", str(tmp_path), "2"])
    runpy.run_path(str(ROOT / "examples" / "sweep_study.py"), run_name="__main__")
    for name in ("mast", "antenna"):
        summ = json.loads((tmp_path / name / "summary.json").read_text())
        assert summ["n"] == 2 and summ["kind"] == "clearance"
        assert (tmp_path / name / "switch_first.png").is_file()
        assert summ["mode_switch"]  # per joint: switch amplitude and last-contact time


def test_spearman_columns_match_scipy():
    from scipy.stats import spearmanr

    from jointnet.sweeps.tables import _spearman_columns

    rng = np.random.default_rng(0)
    X = rng.random((300, 4))
    X[:, 2] = 1.0  # a constant column: undefined
    X[:, 3] = np.round(4 * X[:, 3])  # ties
    y = X[:, 0] + 0.3 * rng.random(300)
    y[::7] = np.nan  # a sample that did not reach t50
    r = _spearman_columns(X, y)
    ok = np.isfinite(y)
    assert r[2] is None
    for c in (0, 1, 3):
        # the same ranks and Pearson formula, summed in another order: rounding (1e-12)
        assert r[c] == pytest.approx(spearmanr(X[ok, c], y[ok]).statistic, abs=1e-12)


def test_ranks_match_scipy_rankdata():
    from scipy.stats import rankdata

    from jointnet.sweeps.tables import _ranks

    rng = np.random.default_rng(1)
    X = np.column_stack([rng.random(50), np.round(3 * rng.random(50)), np.ones(50)])
    # average ranks are halves of integers: exact in floating point
    np.testing.assert_array_equal(_ranks(X), rankdata(X, axis=0))


def test_design_correlation_max_flags_confounded_columns(mast):
    from jointnet.sweeps.tables import _design_correlation_max, _ranks

    rng = np.random.default_rng(2)
    x = rng.random(256)
    assert _design_correlation_max(_ranks(np.column_stack([x, x, rng.random(256)]))) == (
        pytest.approx(1.0, abs=1e-12))  # two copies of one column: rounding only
    # independent columns: |r| ~ 1/sqrt(n) = 0.06 per pair; 0.3 is beyond 4 sd for 3 pairs
    assert _design_correlation_max(_ranks(rng.random((256, 3)))) < 0.3
    _, model, base = mast
    res = sweep(model, ["joints.knee.e=uniform(0.3, 0.8)"], 8, seed=0, base=base,
                sampler="lhs")  # fmt: skip
    assert 0.0 < res.summary["design_correlation_max"] <= 1.0


def test_mode_switch_tables_consistent(mast):
    _, model, base = mast
    res = sweep(model, ["joints.*.e=uniform(0.3, 0.8)", "analysis.amplitude=[3e-3, 5e-3]"],
                16, seed=3, base=base)  # fmt: skip
    J = len(res.joint_names)
    t = res.joints["switch_t_s"].reshape(16, J)
    amp = res.joints["switch_amplitude_m"].reshape(16, J)
    eps = res.joints["eps_ref_m"].reshape(16, J)
    for s in range(16):
        hit = np.isfinite(t[s])
        assert hit.any()
        # a joint stops contact when the falling peak passes its contact point: exactly
        # its eps_ref, and a larger eps_ref is passed no later
        np.testing.assert_array_equal(amp[s, hit], eps[s, hit])
        order = np.argsort(-eps[s, hit], kind="stable")
        assert np.all(np.diff(t[s, hit][order]) >= 0.0)
    ms = res.summary["mode_switch"]
    first = max(res.summary["p_first_to_switch"], key=res.summary["p_first_to_switch"].get)
    # the joint that most often switches first has the largest median switch amplitude
    med = {k: v["switch_amplitude_m"]["p50"] for k, v in ms.items()}
    assert med[first] == max(med.values())
    assert abs(sum(res.summary["p_first_to_switch"].values()) - 1.0) < 1e-12  # fractions of 16
