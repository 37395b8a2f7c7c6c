"""The report modules draw on their own ``Figure`` objects: no backend switch, no pyplot.

Every plot has a ``*_figure`` function returning a ``matplotlib.figure.Figure`` (checked
here by its axes and lines, not by pixels) and a ``plot_*`` writer.
"""

import dataclasses
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from matplotlib.figure import Figure

import jointnet
from jointnet.errors import InputError

_SRC = Path(jointnet.__file__).parent
#: lines that switch the backend or bring in pyplot's global figure registry
_GLOBAL = r"matplotlib\.use\(|import matplotlib\.pyplot|from matplotlib import pyplot"


def test_no_backend_switch_in_the_library():
    hits = [
        f"{p.relative_to(_SRC)}:{i}"
        for p in sorted(_SRC.rglob("*.py"))
        for i, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
        if re.search(_GLOBAL, line)
    ]
    assert hits == []


def test_plotting_leaves_backend_and_pyplot_alone(tmp_path):
    # in a fresh interpreter with a chosen (non-Agg) backend: after importing every
    # plotting module and drawing, the backend is the same and pyplot was never imported
    code = f"""
import sys, matplotlib
matplotlib.use("svg")
import numpy as np
import jointnet.calibration.plots, jointnet.report.compare_plots, jointnet.report.decay_plots
import jointnet.report.structure_plots, jointnet.report.sweep_plots
from jointnet.report.joint_plots import plot_floating_frequency, plot_frequency_drop
from jointnet.report.plots import mode_shapes_figure
mode_shapes_figure(np.eye(3), np.array([[0, 1], [1, 2]]), np.ones((3, 6, 1)), np.ones(1))
plot_floating_frequency(r"{tmp_path / 'a.png'}", np.array([3.0, 2.5, 2.0]),
                        np.array([1e-3, 1e-4]))
plot_frequency_drop(r"{tmp_path / 'b.png'}", ["j1", "j2"], np.array([5.0, 1.0]))
print(matplotlib.get_backend(), "matplotlib.pyplot" in sys.modules)
"""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["svg", "False"]
    assert (tmp_path / "a.png").stat().st_size > 0
    assert (tmp_path / "b.png").stat().st_size > 0


# --- every plot as a Figure: the *_figure functions and their plot_* writers -------------


def _labels(ax) -> list[str]:
    return [ln.get_label() for ln in ax.get_lines()]


@pytest.fixture(scope="module")
def inputs():
    """Small real inputs of every plot: configuration 2 (prediction, 5 simulated cycles,
    an 8-sample sweep), configuration 1's single-joint run, a made-up calibration."""
    from jointnet.calibration import CalibrationResult, SweepPoint
    from jointnet.calibration.measure import BASELINE
    from jointnet.catalogue import write_structure_files
    from jointnet.decay.prediction import predict_mode
    from jointnet.io import load
    from jointnet.laws import PAPER_IMPACT
    from jointnet.laws.impact import ImpactAmplitudeTable
    from jointnet.paper import Config1, config1_case
    from jointnet.sim.penalty import simulate
    from jointnet.sim.two_cantilever import TwoCantilever
    from jointnet.sweeps import sweep
    from jointnet.validation import run_case

    with tempfile.TemporaryDirectory() as d:
        model = load(write_structure_files("paper-config2", d, force=True)["model"])
    run = run_case(config1_case(Config1()))
    pts = []
    for name, key, vals in (("mass", "m2", (1.0, 2.0, 4.0)), ("frequency", "f2", (12.0, 20.0)),
                            ("clearance", "eps", (5e-4, 1e-3, 2e-3))):  # fmt: skip
        for v in vals:
            s = TwoCantilever(**{**BASELINE, key: v})
            pts.append(SweepPoint(name, s, 1e-2 * v, 0.99, 10))
    cal = CalibrationResult(PAPER_IMPACT, tuple(pts), np.zeros(len(pts)), np.zeros(len(pts)),
                            0.02, 0.4)  # fmt: skip
    grid = np.array([0.1, 0.5, 0.9]), np.array([0.3, 0.6, 0.95]), np.array([0.1, 1.0, 10.0])
    g = np.broadcast_to(np.array([0.5, 1.0, 1.5]), (3, 3, 3)).copy()
    shapes = np.zeros((3, 6, 2))
    shapes[:, 2, 0], shapes[:, 1, 1] = [0.0, 0.5, 1.0], [0.0, 1.0, 0.0]
    return {
        "res": predict_mode(model, 1, cycles=200, impact_law="paper"),
        "history": simulate(model, cycles=5),
        "sweep": sweep(model, ["joints.*.e=uniform(0.1, 0.5)"], 8, seed=1),
        "run": run,
        "ref": dataclasses.replace(run.pred, label="reference"),
        "calibration": cal,
        "table": ImpactAmplitudeTable(*grid, g, g / 4),
        "mesh": (np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]]), np.array([[0, 1], [1, 2]]),
                 shapes, np.array([1.0, 2.0])),  # fmt: skip
    }


def _all_figures(inp) -> dict[str, Figure]:
    """Every figure function of the package once, by a name for the messages."""
    from jointnet.calibration import plots as cal
    from jointnet.report import compare_plots as cp
    from jointnet.report import decay_plots as dp
    from jointnet.report import joint_plots as jp
    from jointnet.report import structure_plots as sp
    from jointnet.report import sweep_plots as swp
    from jointnet.report.plots import mode_shapes_figure

    run, ref, res = inp["run"], inp["ref"], inp["res"]
    figs = {
        "mode_shapes": mode_shapes_figure(*inp["mesh"], titles=["bending", "sway"]),
        "history": cp.history_figure(inp["history"]),
        "compare": cp.compare_figure(inp["history"], res.decay),
        "frequency_drop": jp.frequency_drop_figure(
            ["a", "b", "c"], np.array([5.0, 1.0, 100.0]), mechanism=np.array([0, 0, 1], bool),
            switch_amplitude=np.array([1e-3, 1e-4, np.nan]),
        ),  # fmt: skip
        "floating_frequency": jp.floating_frequency_figure(
            np.array([3.0, 2.5, 2.0]), np.array([1e-3, 1e-4])
        ),
        "amplitude_table": cal.amplitude_table_figure(inp["table"]),
    }
    for name, f in dp.decay_figures(run.pred, [ref], xi_mechanism=run.decay.xi_mechanism,
                                    xi=run.decay.xi, title="config 1").items():  # fmt: skip
        figs[f"single_{name}"] = f
    for name in ("envelope", "log_decrement", "frequency", "contact_timeline", "loss_share"):
        figs[f"structure_{name}"] = getattr(sp, f"{name}_figure")(res)
    for name, f in swp.sweep_figures(inp["sweep"]).items():
        figs[f"sweep_{name}"] = f
    for name, f in cal.calibration_sweep_figures(inp["calibration"]).items():
        figs[f"calibration_{name}"] = f
    return figs


def test_figure_functions_leave_the_backend_and_pyplot_figures_alone(inputs):
    import matplotlib.pyplot as plt  # the test's own pyplot: its figure list must not grow

    backend, before = matplotlib.get_backend(), plt.get_fignums()
    figs = _all_figures(inputs)
    assert matplotlib.get_backend() == backend
    assert plt.get_fignums() == before
    assert len(figs) == 21  # 6 single plots, 3 + 5 + 4 + 3 in the per-run groups
    for name, fig in figs.items():
        assert isinstance(fig, Figure), name
        assert fig.axes, name


def test_single_joint_figures_draw_prediction_references_and_mechanisms(inputs):
    from jointnet.report import decay_plots as dp

    run, ref = inputs["run"], inputs["ref"]
    figs = dp.decay_figures(run.pred, [ref], xi_mechanism=run.decay.xi_mechanism,
                            xi=run.decay.xi, title="config 1")  # fmt: skip
    assert list(figs) == ["log_decrement", "frequency", "envelope"]
    (ax,) = figs["log_decrement"].axes
    assert ax.get_title() == "config 1: log decrement"
    labels = _labels(ax)
    assert labels[0] == f"{run.pred.label}: total" and labels[-1] == "reference"
    # one dashed share per mechanism that dissipates (configuration 1: friction, gravity,
    # structural damping)
    shares = [ln for ln in ax.get_lines() if ln.get_linestyle() == "--"]
    assert {ln.get_label() for ln in shares} <= set(run.decay.xi_mechanism) and shares
    # the drawn total is the prediction's decrement against its peak in mm: the same
    # product, so equal to rounding (1e-12)
    np.testing.assert_allclose(ax.get_lines()[0].get_xdata(),
                               np.asarray(run.pred.delta_peak) * 1e3, rtol=1e-12)  # fmt: skip
    (ax,) = figs["frequency"].axes
    assert _labels(ax) == [run.pred.label, "reference"]
    (ax,) = figs["envelope"].axes
    assert _labels(ax) == ["reference: displacement", "reference: peaks",
                           f"{run.pred.label}: implied displacement",
                           f"{run.pred.label}: envelope"]  # fmt: skip
    assert dp.envelope_figure(run.pred).axes[0].get_title() == "free decay"


def test_structure_figures(inputs):
    from jointnet.report import structure_plots as sp

    res = inputs["res"]
    d = res.decay
    (ax,) = sp.envelope_figure(res).axes
    # the implied displacement, +W and -W, and the eps_ref line(s)
    assert len(ax.get_lines()) >= 3 and ax.get_title().startswith(f"mode {d.mode}: free decay")
    (ax,) = sp.log_decrement_figure(res).axes
    assert _labels(ax) == ["ln(W0/W1) (exact)", "1 - W1/W0 (the paper's Eq. 36)"]
    (ax,) = sp.frequency_figure(res).axes
    assert _labels(ax)[0].startswith("all joints in contact")
    (ax,) = sp.contact_timeline_figure(res, max_columns=50).axes
    (img,) = ax.get_images()
    assert img.get_array().shape == (len(d.joint_names), min(50, 4 * d.n_cycles))
    (ax,) = sp.loss_share_figure(res, top=1).axes
    assert len(ax.get_yticklabels()) <= 1


def test_simulation_and_comparison_figures(inputs):
    from jointnet.report import compare_plots as cp

    h, d = inputs["history"], inputs["res"].decay
    fig = cp.history_figure(h, title="five cycles")
    assert len(fig.axes) == 4 and fig.get_suptitle() == "five cycles"
    assert _labels(fig.axes[0]) == ["reference DOF", "peaks"]
    fig = cp.compare_figure(h, d)
    assert [_labels(ax) for ax in fig.axes[:3]] == [["simulation", "prediction"]] * 3
    # the predicted envelope starts at the start peak (a copy: equal to rounding, 1e-12)
    np.testing.assert_allclose(fig.axes[0].get_lines()[1].get_ydata()[0], d.peak0, rtol=1e-12)


def test_joint_study_figures():
    from jointnet.report import joint_plots as jp

    fig = jp.frequency_drop_figure(["a", "b", "c"], np.array([5.0, 1.0, 100.0]), max_bars=2,
                                   switch_amplitude=np.array([1e-3, 1e-4, 1e-5]))  # fmt: skip
    ax, ax2 = fig.axes  # the bars and the switching amplitudes on a twin axis
    assert len(ax.patches) == 2 and ax.get_title() == " (first 2 of 3)"
    assert len(ax2.get_lines()[0].get_xdata()) == 2
    assert len(jp.floating_frequency_figure(np.array([3.0, 2.0])).axes) == 1


def test_sweep_figures(inputs):
    from jointnet.report import sweep_plots as swp

    figs = swp.sweep_figures(inputs["sweep"])
    assert list(figs) == ["histograms", "tornado", "envelope_band", "switch_first"]
    assert len(figs["histograms"].axes) == 3 and len(figs["switch_first"].axes) == 2
    (ax,) = figs["tornado"].axes
    n_par = min(15, len(inputs["sweep"].summary["spearman"]))
    assert len(ax.patches) == 2 * n_par  # a t50 and a t10 bar per parameter
    (ax,) = figs["envelope_band"].axes
    assert _labels(ax) == ["median"]


def test_calibration_figures(inputs):
    from jointnet.calibration import plots as cal

    figs = cal.calibration_sweep_figures(inputs["calibration"])
    assert list(figs) == ["mass", "frequency", "clearance"]  # no restitution point given
    (ax,) = figs["mass"].axes
    assert _labels(ax) == ["simulation", "fitted Eq. (28)", "paper Eq. (28)"]
    # the simulated C in mm/s, ordered by mass ratio (m2 = 4, 2, 1 kg): a scaling by 1e3
    # only, so agreement to rounding (1e-12)
    np.testing.assert_allclose(ax.get_lines()[0].get_ydata(), [40.0, 20.0, 10.0], rtol=1e-12)
    with pytest.raises(InputError, match="restitution"):
        cal.calibration_sweep_figure(inputs["calibration"], "restitution")
    with pytest.raises(InputError, match="must be one of"):
        cal.calibration_sweep_figure(inputs["calibration"], "stiffness")
    ax_g, ax_h = cal.amplitude_table_figure(inputs["table"]).axes
    assert len(ax_g.get_lines()) == 6 and len(ax_h.get_lines()) == 5  # + the K s^(-1/3) limit


def test_writers_save_the_figure_atomically(inputs, tmp_path):
    from jointnet.report import structure_plots as sp
    from jointnet.report.plots import plot_mode_shapes

    p = sp.plot_envelope(tmp_path / "env.png", inputs["res"])
    q = plot_mode_shapes(tmp_path / "modes.png", *inputs["mesh"], max_modes=1)
    assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and q.stat().st_size > 0
    assert sorted(f.name for f in tmp_path.iterdir()) == ["env.png", "modes.png"]


def test_the_figures_example_runs(tmp_path):
    # examples/figures_in_python.py (docs/plots.md) on 60 cycles: three figures, the
    # one drawn on carries the added t50 line, all three written
    import runpy

    path = Path(__file__).resolve().parents[1] / "examples" / "figures_in_python.py"
    out = runpy.run_path(str(path))["main"](tmp_path, cycles=60)
    assert sorted(out["figures"]) == ["envelope", "frequency", "log_decrement"]
    assert all(isinstance(f, Figure) for f in out["figures"].values())
    # configuration 2 halves its 20 mm start peak in about 3.5 s (docs/examples), within
    # the 60 cycles of about 0.11 s
    assert 1.0 < out["t50_s"] < 6.0
    ax = out["figures"]["envelope"].axes[0]
    assert f"t50 = {out['t50_s']:.3g} s" in _labels(ax)
    for name in out["figures"]:
        assert (tmp_path / f"{name}.png").stat().st_size > 0


def test_the_old_keyword_warns_at_the_callers_line(inputs, tmp_path):
    # xi_by_mechanism= (deprecated) still works through the writers and the figures, and
    # the warning names this file, not the module that passes the keyword on
    from jointnet._deprecated import RenamedWarning
    from jointnet.report import decay_plots as dp

    run = inputs["run"]
    kw = {"xi_by_mechanism": run.decay.xi_mechanism, "xi": run.decay.xi}
    for call in (lambda: dp.plot_decay(tmp_path, run.pred, **kw),
                 lambda: dp.log_decrement_figure(run.pred, **kw)):  # fmt: skip
        with pytest.warns(RenamedWarning) as rec:
            call()
        assert [w.filename for w in rec] == [__file__]
