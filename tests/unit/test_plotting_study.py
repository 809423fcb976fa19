"""The study figures: built without pyplot, written as PNG, and drawing what they claim.

The Pareto front drawn is checked against a brute-force dominance test written here; the bars
and quantile lines against the numbers given.
"""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from matplotlib.collections import PathCollection
from matplotlib.figure import Figure

import gearpump
from gearpump.errors import DomainError
from gearpump.numerics.sensitivity import MorrisIndices, SobolIndices, quantile_summary
from gearpump.plotting import save_figure
from gearpump.plotting.study import histogram_figure, pareto_figure, sensitivity_figure

SOBOL = SobolIndices(("a", "b", "c"), np.array([0.31, 0.44, 0.0]), np.array([0.03, 0.02, 0.01]),
                     np.array([0.56, 0.44, 0.24]), np.array([0.04, 0.02, 0.01]),
                     np.array([[0, 0.0, 0.24], [0.0, 0, 0.0], [0.24, 0.0, 0]]), np.full((3, 3), 0.02))
MORRIS = MorrisIndices(("a", "b", "c"), np.array([10.0, 2.0, 0.0]), np.array([0.5, 0.3, 0.0]),
                       np.array([0.1, 1.5, 0.0]), np.array([10.0, -2.0, 0.0]))


def dominated(values, senses):
    """Brute force: trial i is dominated when another is no worse in every objective and
    better in one."""
    signed = values * np.array([1.0 if s == "minimise" else -1.0 for s in senses])
    out = np.zeros(len(values), dtype=bool)
    for i, row in enumerate(signed):
        out[i] = np.any(np.all(signed <= row, axis=1) & np.any(signed < row, axis=1))
    return out


SCRIPT = r"""
import sys
import numpy as np
from gearpump.numerics.sensitivity import MorrisIndices
from gearpump.plotting.study import histogram_figure, pareto_figure, sensitivity_figure
v = np.random.default_rng(0).random((20, 2))
figs = [histogram_figure({"y": v[:, 0]}), pareto_figure(v, ["minimise", "maximise"], ["p", "q"],
        np.zeros(20, bool)), sensitivity_figure(MorrisIndices(("a",), *[np.ones(1)] * 4), "y")]
for f in figs:
    f.canvas.draw()
print("matplotlib.pyplot" in sys.modules, {type(f).__name__ for f in figs})
"""


def test_figures_need_no_pyplot():
    env = {**os.environ, "PYTHONPATH": str(Path(gearpump.__file__).parents[1])}
    done = subprocess.run([sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split() == ["False", "{'Figure'}"]


def test_histogram_draws_each_output_with_its_quantiles(tmp_path):
    rng = np.random.default_rng(1)
    samples = {"eta_v": rng.normal(0.9, 0.01, 300), "peak": np.r_[rng.normal(2e7, 1e6, 200), np.nan],
               "ripple": rng.lognormal(0, 0.3, 100)}
    given = {"eta_v": {"q05": 0.88, "q50": 0.9, "q95": 0.92}}
    fig = histogram_figure(samples, units={"eta_v": "-", "peak": "Pa"}, quantiles=given, bins=20)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == 3
    assert [ax.get_xlabel() for ax in axes] == ["eta_v [-]", "peak [Pa]", "ripple"]
    lines = [[line.get_xdata()[0] for line in ax.get_lines()] for ax in axes]
    assert lines[0] == [0.88, 0.9, 0.92]                        # the given quantiles
    computed = quantile_summary(samples["peak"], (0.05, 0.5, 0.95))
    assert lines[1] == [computed["q05"], computed["q50"], computed["q95"]]
    assert sum(p.get_height() for p in axes[1].patches) == 200   # the NaN is left out
    assert "failed 1" in axes[1].get_title()
    path = save_figure(fig, tmp_path / "histograms.png")
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 5000


def test_histogram_grid_hides_the_spare_panels():
    fig = histogram_figure({f"y{i}": np.arange(10.0) + i for i in range(4)})
    assert len(fig.axes) == 6 and sum(ax.get_visible() for ax in fig.axes) == 4


def test_sobol_bars_are_the_indices(tmp_path):
    fig = sensitivity_figure(SOBOL, "eta_v")
    ax = fig.axes[0]
    heights = [p.get_height() for p in ax.patches]
    assert heights == list(SOBOL.first) + list(SOBOL.total)
    assert [t.get_text() for t in ax.get_xticklabels()] == ["a", "b", "c"]
    assert ax.get_ylabel() == "Sobol' index [-]"
    np.testing.assert_array_equal(fig.axes[1].images[0].get_array(), SOBOL.second)
    assert save_figure(fig, tmp_path / "sobol.png").stat().st_size > 5000


def test_morris_bars_and_scatter_are_the_statistics():
    fig = sensitivity_figure(MORRIS, "peak", unit="Pa")
    bars, scatter = fig.axes[0], fig.axes[1]
    assert [p.get_height() for p in bars.patches] == list(MORRIS.mu_star)
    points = next(c for c in scatter.collections if isinstance(c, PathCollection)).get_offsets()
    np.testing.assert_array_equal(np.asarray(points), np.c_[MORRIS.mu_star, MORRIS.sigma])
    assert scatter.get_xlabel() == "μ* [Pa]"


def test_two_objective_pareto_figure_draws_the_front(tmp_path):
    rng = np.random.default_rng(3)
    x = rng.random(60)
    values = np.c_[x, np.sqrt(x) + 0.15 * rng.random(60)]      # eta_v rises with the peak
    senses = ["minimise", "maximise"]
    front = ~dominated(values, senses)
    assert 2 <= front.sum() < 60
    fig = pareto_figure(values, senses, ["peak", "eta_v"], front, best=int(np.flatnonzero(front)[0]),
                        units={"peak": "Pa"})
    ax = fig.axes[0]
    scatters = [np.asarray(c.get_offsets()) for c in ax.collections if isinstance(c, PathCollection)]
    assert [len(s) for s in scatters] == [60, int(front.sum())]
    np.testing.assert_array_equal(scatters[1], values[front])
    step = ax.get_lines()[0]
    x, y = step.get_xdata(), step.get_ydata()
    order = np.argsort(values[front, 0])
    np.testing.assert_array_equal(x, values[front][order, 0])     # joined along x, best first
    np.testing.assert_array_equal(y, values[front][order, 1])
    assert np.all(np.diff(y) > 0)          # min x / max y: the front rises with x
    assert ax.get_xlabel() == "peak [Pa] (minimise)"
    assert save_figure(fig, tmp_path / "pareto.png").stat().st_size > 5000


def test_maximised_first_objective_orders_the_front_from_the_right():
    values = np.array([[1.0, 1.0], [2.0, 0.5], [3.0, 0.2], [2.5, 2.0]])
    senses = ["maximise", "minimise"]
    front = ~dominated(values, senses)
    fig = pareto_figure(values, senses, ["q", "r"], front)
    x = fig.axes[0].get_lines()[0].get_xdata()
    assert list(x) == sorted(values[front, 0], reverse=True)


def test_one_objective_shows_the_running_best():
    values = np.array([[5.0], [3.0], [4.0], [np.nan], [1.0], [2.0]])
    front = np.array([False, False, False, False, True, False])
    fig = pareto_figure(values, ["minimise"], ["peak"], front, best=4)
    running = next(line for line in fig.axes[0].get_lines() if line.get_label() == "running best")
    assert list(running.get_ydata()) == [5.0, 3.0, 3.0, 1.0, 1.0]
    assert list(running.get_xdata()) == [0, 1, 2, 4, 5]


def test_three_objectives_give_a_scatter_matrix():
    values = np.random.default_rng(2).random((30, 3))
    senses = ["minimise"] * 3
    fig = pareto_figure(values, senses, ["a", "b", "c"], ~dominated(values, senses), best=0)
    assert len(fig.axes) == 9
    assert isinstance(fig, Figure)


@pytest.mark.parametrize("field,kwargs", [
    ("senses", {"senses": ["minimise", "lowest"]}),
    ("names", {"names": ["a"]}),
    ("front", {"front": np.ones(5)}),
    ("best", {"best": 7}),
    ("values", {"values": np.empty((0, 2))}),
])
def test_pareto_refusals_name_their_argument(field, kwargs):
    args = {"values": np.ones((5, 2)), "senses": ["minimise", "maximise"], "names": ["a", "b"],
            "front": np.ones(5, bool)} | kwargs
    with pytest.raises(DomainError) as caught:
        pareto_figure(**args)
    assert caught.value.field == field


def test_other_refusals_name_their_argument():
    with pytest.raises(DomainError) as caught:
        histogram_figure({})
    assert caught.value.field == "samples"
    with pytest.raises(DomainError) as caught:
        sensitivity_figure({"S1": [0.3]}, "y")
    assert caught.value.field == "indices"
