"""Geometry sweeps between nodes: the blend of decay inputs, the nodes' weights and error
estimate, and the blended samples against each sample's own path on the bundled mast."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from sweep_models import paper_law_mast

import jointnet
from jointnet.catalogue import write_structure_files
from jointnet.decay.force_law import force_law, frequency_hz
from jointnet.decay.single import SmallClearanceFriction
from jointnet.decay.structure import JointDecayInput, ModeDecayInput, step_decay
from jointnet.errors import InputError
from jointnet.impact.measure import ImpactDrop
from jointnet.sweeps import apply_sample, prepare
from jointnet.sweeps import geometry as geo
from jointnet.sweeps.base import _geometry_base
from jointnet.sweeps.blend import NotBlendable, blend_inputs
from jointnet.sweeps.run import sweep


def _input(eps_ref, k, m, moment=40.0, drop=0.2):
    """Joints ``j0..`` with the contact points ``eps_ref`` (m), the law's slopes ``k``
    (N/m, innermost first; one more than the finite eps_ref) and modal mass ``m`` (kg)."""
    eps_ref = np.asarray(eps_ref, dtype=float)
    joints = []
    for j, e in enumerate(eps_ref):
        fr = SmallClearanceFriction(0.2, 0.02, 70e9, 1e-9, 0.01, moment_per_amplitude=moment)
        tab = ImpactDrop(np.array([1.5, 4.5]), np.array([0.5 * drop, drop]), e) if np.isfinite(
            e) else None
        joints.append(JointDecayInput(f"j{j}", 1e-4, e, friction=fr, impact_drop=tab))
    bps = np.sort(eps_ref[np.isfinite(eps_ref)])
    return ModeDecayInput(force_law(bps, k, m), tuple(joints))


def test_one_weight_gives_the_input_itself():
    a = _input([1e-3, 2e-3], [100.0, 200.0, 400.0], 1.0)
    b = _input([1.2e-3, 1.8e-3], [120.0, 250.0, 500.0], 1.1)
    assert blend_inputs([a, b], [1.0, 0.0]) is a
    with pytest.raises(ValueError, match="summing to 1"):
        blend_inputs([a, b], [0.5, 0.6])


def test_blend_is_the_weighted_mean_field_by_field():
    a = _input([1e-3, 2e-3], [100.0, 200.0, 400.0], 1.0, moment=40.0, drop=0.2)
    b = _input([1.4e-3, 1.8e-3], [120.0, 250.0, 500.0], 2.0, moment=60.0, drop=0.4)
    w = np.array([0.25, 0.75])
    c = blend_inputs([a, b], w)
    # one rounding per product and sum: 1e-14 relative
    np.testing.assert_allclose(c.eps_ref, w @ np.stack([a.eps_ref, b.eps_ref]), rtol=1e-14)
    for ja, jb, jc in zip(a.joints, b.joints, c.joints, strict=True):
        assert jc.friction.moment_per_amplitude == pytest.approx(
            0.25 * ja.friction.moment_per_amplitude + 0.75 * jb.friction.moment_per_amplitude,
            rel=1e-14,
        )
        assert jc.friction.mu == ja.friction.mu  # equal at both nodes: kept as it is
        # the dimensionless tables averaged level by level, scaled by the blended eps_ref
        np.testing.assert_allclose(jc.impact_drop.drop, [0.1 * 0.25 + 0.2 * 0.75,
                                                         0.2 * 0.25 + 0.4 * 0.75], rtol=1e-14)
        assert jc.impact_drop.eps_ref == pytest.approx(jc.eps_ref, rel=1e-15)
    assert c.law.modal_mass == pytest.approx(1.75, rel=1e-15)


def test_blended_law_by_segments():
    # the two nodes release their three joints in different orders
    a = _input([1e-3, 2e-3, 3e-3], [50.0, 100.0, 250.0, 400.0], 1.0)
    b = _input([2.6e-3, 1.5e-3, 1.1e-3], [80.0, 160.0, 300.0, 600.0], 1.5)
    rng = np.random.default_rng(3)
    for w0 in rng.uniform(0, 1, 6):
        w = np.array([w0, 1.0 - w0])
        c = blend_inputs([a, b], w)
        # the kinks are the blended joints' contact points, exactly
        np.testing.assert_array_equal(c.law.breakpoints, np.sort(c.eps_ref))
        m = w0 * 1.0 + (1 - w0) * 1.5
        want = m * (w0 * a.law.stiffness / 1.0 + (1 - w0) * b.law.stiffness / 1.5)
        # the same sums in another order: rounding only
        np.testing.assert_allclose(c.law.stiffness, want, rtol=1e-13)
        assert np.all(np.diff(c.law.stiffness) > 0)  # each closing joint stiffens the mode
    # nodes that release in the same order, close to each other (as neighbouring nodes
    # of a sweep): the blended frequency stays in the nodes' band at every peak
    b = _input([1.1e-3, 2.1e-3, 2.9e-3], [55.0, 110.0, 260.0, 420.0], 1.05)
    peaks = np.geomspace(0.5e-3, 1e-2, 60)
    fa, fb = (np.asarray(frequency_hz(v.law, peaks)) for v in (a, b))
    for w0 in rng.uniform(0, 1, 6):
        fc = np.asarray(frequency_hz(blend_inputs([a, b], [w0, 1.0 - w0]).law, peaks))
        # the kinks move with the joints: at a peak between two nodes' kinks the blend
        # may leave the band a little (measured 0.17 % at most here)
        assert np.all(fc >= 0.995 * np.minimum(fa, fb)) and np.all(fc <= 1.005 * np.maximum(fa, fb))


def test_different_structure_is_not_blended():
    a = _input([1e-3, 2e-3], [100.0, 200.0, 400.0], 1.0)
    b = _input([1e-3, np.inf], [100.0, 400.0], 1.0)
    with pytest.raises(NotBlendable, match="joint j1.eps_ref: finite at one node"):
        blend_inputs([a, b], [0.5, 0.5])
    c = dataclasses.replace(a, joints=(dataclasses.replace(a.joints[0], friction=None),
                                       a.joints[1]))  # fmt: skip
    with pytest.raises(NotBlendable, match="joint j0.friction: SmallClearanceFriction at one"):
        blend_inputs([a, c], [0.5, 0.5])


def test_corner_weights_are_multilinear():
    nodes = geo.GeometryNodes(("a", "b"), (np.array([0.0, 1.0, 3.0]), np.array([2.0, 4.0])),
                              {}, {})  # fmt: skip
    rng = np.random.default_rng(0)
    for x in rng.uniform([0.0, 2.0], [3.0, 4.0], (20, 2)):
        cell, corners = nodes.corners(x)
        pts = np.array([[nodes.grid[0][i], nodes.grid[1][j]] for (i, j), _ in corners])
        w = np.array([wt for _, wt in corners])
        assert w.sum() == pytest.approx(1.0, rel=1e-14) and np.all(w > 0)
        # a multilinear interpolation reproduces any linear function: rounding only
        np.testing.assert_allclose(w @ pts, x, rtol=1e-13)
        assert cell == (int(x[0] >= 1.0), 0)
    with pytest.raises(ValueError, match="outside"):
        nodes.corners(np.array([3.5, 3.0]))


class _Fake:
    """A node of a synthetic structure whose contact point and slopes move as p^2."""

    amplitude, cycles, peak_floor = 5e-3, 400, None

    def __init__(self, p):
        self.inp = _input([1e-3 * (1 + p * p)], [100.0, 400.0 * (1 + 0.5 * p * p)], 1.0)


def _midpoint_error(nodes):
    """The grid's actual output error at its cells' midpoints."""
    g = nodes.grid[0]
    worst = 0.0
    for a_, b_ in zip(g[:-1], g[1:], strict=True):
        x = 0.5 * (a_ + b_)
        got = geo.interpolated_input(nodes, {"sections.s.t": x}, lambda b, _: b.inp)
        worst = max(worst, geo.output_difference(got, _Fake(x).inp, 5e-3, 400))
    return worst


def test_error_estimate_refines_where_the_inputs_curve():
    base = type("B", (), {"raw": {"sections": {"s": {"t": 0.5}}}})()
    calls = []

    def rebuild(values):
        calls.append(values["sections.s.t"])
        return _Fake(values["sections.s.t"])

    key = "sections.s.t"
    nodes = geo.build_nodes(base, {key: (0.0, 1.0)}, 1000, rebuild, rtol=1e-3)
    g = nodes.grid[0]
    assert g[0] == 0.0 and g[-1] == 1.0 and 0.5 in g.tolist()  # the nominal is a node
    # 3 -> 5 -> 9 nodes (the estimate stays above 1e-3), each node built once
    assert g.size == geo.NODES_MAX and len(calls) == g.size
    est = nodes.error[key]
    # halving the intervals at least halves the error: the estimate bounds the refined
    # grid's actual error (measured 0.19 % against an estimate of 0.35 %)
    assert _midpoint_error(nodes) <= est and est > 1e-3
    # a loose tolerance: the one check (five nodes) is enough
    loose = geo.build_nodes(base, {key: (0.0, 1.0)}, 1000, rebuild, rtol=5e-2)
    assert loose.grid[0].size == 5 and _midpoint_error(loose) <= loose.error[key] <= 5e-2
    # as many distinct samples as nodes: the samples' own paths are no dearer
    assert geo.build_nodes(base, {key: (0.0, 1.0)}, 3, rebuild) is None
    assert geo.build_nodes(base, {key: (0.0, 1.0)}, 5, rebuild) is None  # no room to check


@pytest.fixture(scope="module")
def mast(tmp_path_factory):
    # the bundled 6-bay mast with Eq. (28) (impact_law "paper"): no tables to measure, so
    # the prepare per node is short; the blend of measured tables is tested above
    return paper_law_mast(tmp_path_factory.mktemp("mast"))


def test_blended_samples_against_their_own_path(mast, monkeypatch):
    path, model = mast
    monkeypatch.setattr(geo, "NODES_MAX", 5)  # five nodes: the one check, fastest
    base = prepare(model, geometry=True, path=path)
    res = sweep(model, ["sections.longeron.wall=uniform(0.8e-3, 1.2e-3)"], 12, seed=2,
                base=base)  # fmt: skip
    info = res.summary["geometry"]
    nodes = info["nodes"]["sections.longeron.wall"]
    assert info["method"] == "interpolated" and len(nodes) == 5 and info["samples_direct"] == 0
    assert nodes[2] == 1e-3  # the nominal wall of the model file
    assert np.all(np.isfinite(res.samples["t50_s"]))
    # a sample at the nominal wall is the base's own input (jointnet run's): the same
    # numbers, copied from it and not recomputed
    nominal = apply_sample(base, {"sections.longeron.wall": 1e-3})
    np.testing.assert_array_equal(nominal.law.stiffness, base.inp.law.stiffness)
    np.testing.assert_array_equal(nominal.eps_ref, base.inp.eps_ref)
    for wall in (0.93e-3, 1.07e-3):
        vals = {"sections.longeron.wall": wall}
        got = apply_sample(base, vals)
        own = _geometry_base(base, vals).inp
        d_got = step_decay(got, base.amplitude, cycles=base.cycles)
        d_own = step_decay(own, base.amplitude, cycles=base.cycles)
        # the deterministic inputs: with five nodes over +-20 % the contact and first
        # frequencies are within the sweep's estimate (and 0.5 %: measured 0.03 % at
        # most over 100 samples of this mast with the measured law)
        bound = max(info["error_estimate"]["sections.longeron.wall"], 1e-3)
        assert got.f_contact_hz == pytest.approx(own.f_contact_hz, rel=min(bound, 5e-3))
        assert d_got.freq_hz[0] == pytest.approx(d_own.freq_hz[0], rel=min(bound, 5e-3))
        # and the wall matters more than that: 7 % thinner or thicker moves the contact
        # frequency by 1.9 %
        assert abs(own.f_contact_hz / base.inp.f_contact_hz - 1.0) > 1e-2
    # on Dask workers: the nodes prepared on the driver, scattered with the base, the
    # blends computed on the workers; identical by construction (no tolerance: it would
    # hide a chunking or ordering bug)
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cl, distributed.Client(cl) as c:
        par = sweep(model, ["sections.longeron.wall=uniform(0.8e-3, 1.2e-3)"], 12, seed=2,
                    base=base, client=c)  # fmt: skip
    assert par.summary["geometry"] == info
    for k in ("t50_s", "t10_s", "f_first_hz", "f_last_hz", "energy_J"):
        np.testing.assert_array_equal(par.samples[k], res.samples[k], err_msg=k)


def test_sweep_geometry_example(tmp_path):
    import runpy

    ex = runpy.run_path(str(Path(__file__).resolve().parents[1] / "examples" / "sweep_geometry.py"))
    # eight samples: three nodes and the check's two (nine would be more than the samples)
    got = ex["main"]([str(tmp_path), "8", "--check", "1"])
    geo_info = got["summary"]["geometry"]
    assert geo_info["method"] == "interpolated"
    assert len(geo_info["nodes"]["sections.longeron.wall"]) == 5
    assert (tmp_path / "summary.json").is_file() and (tmp_path / "tornado.png").is_file()
    # the first sample's first frequency on its own path: within the blend's estimate
    # (the deterministic inputs; t50 and t10 also carry the measured tables' scatter)
    est = geo_info["error_estimate"]["sections.longeron.wall"]
    assert got["differences"]["f_first_hz"] <= max(2.0 * est, 2e-3)


@pytest.fixture(scope="module")
def mast2(tmp_path_factory):
    d = tmp_path_factory.mktemp("mast2")
    path = write_structure_files("mast", d, options={"bays": 2})["model"]
    return path, jointnet.load(path)


def test_builder_option_rebuilds_through_the_builder(mast2, tmp_path):
    path, model = mast2
    text = Path(path).read_text()
    assert "[builder]" in text and "bay_length = 0.5" in text
    # the user's own edit of the file (a batten hinge's clearance) must survive a rebuild
    i = text.index("[joints.batten_l1_c0_a]")
    j = text.index("clearance = ", i)
    k = text.index("\n", j)
    edited = Path(path).with_name("edited.toml")
    edited.write_text(text[:j] + "clearance = 3e-05" + text[k:])
    m = jointnet.load(edited)
    base = prepare(m, geometry=True)
    inp = apply_sample(base, {"builder.bay_length": 0.55})
    # the independent path: the builder writes the 0.55 m mast, the edit made by hand
    f2 = write_structure_files("mast", tmp_path / "b", options={"bays": 2, "bay_length": 0.55})
    t2 = Path(f2["model"]).read_text()
    i2 = t2.index("[joints.batten_l1_c0_a]")
    j2 = t2.index("clearance = ", i2)
    k2 = t2.index("\n", j2)
    Path(f2["model"]).write_text(t2[:j2] + "clearance = 3e-05" + t2[k2:])
    own = prepare(jointnet.load(f2["model"])).inp
    # the same files through the same reduction: to the eigensolver's rounding
    np.testing.assert_allclose(inp.law.stiffness, own.law.stiffness, rtol=1e-9)
    np.testing.assert_allclose(inp.eps_ref, own.eps_ref, rtol=1e-9)
    jt = inp.joints[inp.names.index(next(n for n in inp.names if n.startswith("batten_l1_c0_a")))]
    assert jt.eps == pytest.approx(3e-5, rel=1e-15)  # the edit carried over
    # and 10 % longer bays soften the mast (the contact slope falls by 17 %)
    assert float(inp.law.stiffness[-1]) < 0.9 * float(base.inp.law.stiffness[-1])


@pytest.mark.parametrize(
    "spec, words",
    [
        ("builder.bays=[2, 3]", "not a geometry option of the 'mast' builder"),
        ("builder.bay_lenght=uniform(0.4, 0.6)", "did you mean 'builder.bay_length'"),
        ("builder.bay_length=uniform(-0.1, 0.6)", "outside the range"),
        ("builder=uniform(0.4, 0.6)", "expected builder.OPTION"),
    ],
)
def test_bad_builder_options_one_line(mast2, spec, words):
    from jointnet.sweeps.run import design

    _, model = mast2
    with pytest.raises(InputError) as exc:
        design(model, [spec], 4)
    assert words in str(exc.value) and "\n" not in str(exc.value)


def test_builder_option_needs_a_builder_table(mast2, tmp_path):
    from jointnet.sweeps.run import design

    path, _ = mast2
    text = Path(path).read_text()
    plain = Path(path).with_name("plain.toml")
    plain.write_text(text[: text.index("# How this file was built")])
    with pytest.raises(InputError, match=r"no \[builder\] table"):
        design(jointnet.load(plain), ["builder.bay_length=uniform(0.4, 0.6)"], 4)


def test_sweep_table_geometry_setting(mast2, tmp_path):
    from jointnet.cli import main
    from jointnet.io.model_file import read_model_file

    path, _ = mast2
    text = Path(path).read_text().replace("[analysis]\n", '[analysis]\nimpact_law = "paper"\n')
    swept = tmp_path / "swept.toml"
    swept.write_text(text.replace("[builder]", '[sweep]\nn = 6\ngeometry = "direct"\n[sweep.vary]\n'
                                  '"sections.longeron.wall" = "uniform(0.9e-3, 1.1e-3)"\n\n'
                                  "[builder]"))  # fmt: skip
    (tmp_path / "mast.msh").write_bytes(Path(path).with_name("mast.msh").read_bytes())
    out = tmp_path / "o"
    assert main(["sweep", str(swept), "-o", str(out), "--no-plot", "--no-progress"]) == 0
    import json

    summ = json.loads((out / "summary.json").read_text())
    # six distinct walls: "auto" would blend them (five nodes); the file asks for each own path
    assert summ["geometry"] == {"method": "direct", "distinct_geometries": 6}
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace("[builder]", '[sweep]\ngeometry = "blend"\n\n[builder]'))
    with pytest.raises(InputError, match="sweep.geometry: must be auto or direct"):
        read_model_file(bad)
