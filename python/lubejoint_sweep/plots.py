"""A figure per pair of varied keys and per metric.

Grid sweeps: a map of the metric over the pair (one panel per combination of the other varied
keys, up to MAX_PANELS; beyond that one map of the minimum over them) with a colour bar.
Other samples: a scatter of the cases over the pair, coloured by the metric.
"""

from __future__ import annotations

import itertools
import math
import re
from pathlib import Path

MAX_PANELS = 16


def _label(value) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def _file_name(metric: str, a: str, b: str) -> str:
    clean = lambda s: re.sub(r"[^A-Za-z0-9]+", "_", s).strip("_")  # noqa: E731
    return f"{clean(metric)}__{clean(a)}__{clean(b)}.png"


def _metric(row: dict, metric: str) -> float:
    value = row.get(metric) if row.get("status") == "ok" else None
    return float(value) if isinstance(value, (int, float)) else math.nan


def _varied(sweep) -> list[str]:
    """The keys that take more than one value: one held fixed (e.g. the model of a sweep of
    one model) makes a map one cell wide, it is a label, not an axis."""
    keys = []
    for key in sweep.keys:
        if sweep.sample == "lhs" or len({repr(v) for v in sweep.vary[key]}) > 1:
            keys.append(key)
    return keys


def write(directory: Path, rows: list[dict], sweep) -> list[Path]:
    keys = _varied(sweep)
    if len(keys) < 2 or not rows:
        return []
    import matplotlib

    matplotlib.use("Agg")
    directory.mkdir(parents=True, exist_ok=True)
    written = []
    for metric in sweep.metrics:
        for a, b in itertools.combinations(keys, 2):
            if sweep.sample == "grid":
                figure = _grid_figure(rows, sweep, metric, a, b)
            else:
                figure = _scatter_figure(rows, metric, a, b)
            path = directory / _file_name(metric, a, b)
            figure.savefig(path, dpi=90)
            import matplotlib.pyplot as plt

            plt.close(figure)
            written.append(path)
    return written


def _grid_figure(rows, sweep, metric, a, b):
    import matplotlib.pyplot as plt
    import numpy as np

    others = [k for k in sweep.keys if k not in (a, b)]
    xs, ys = sweep.vary[a], sweep.vary[b]
    combos = list(itertools.product(*(sweep.vary[k] for k in others)))
    reduce_others = len(combos) > MAX_PANELS
    panels = [None] if reduce_others else combos

    def cell(x, y, combo):
        found = []
        for row in rows:
            v = row.get("values", {})
            if v.get(a) != x or v.get(b) != y:
                continue
            if combo is not None and any(v.get(k) != c for k, c in zip(others, combo)):
                continue
            found.append(_metric(row, metric))
        finite = [f for f in found if not math.isnan(f)]
        return min(finite) if finite else math.nan

    grids = [
        np.array([[cell(x, y, combo) for x in xs] for y in ys]) for combo in panels
    ]
    finite = np.concatenate([g[np.isfinite(g)] for g in grids])
    vmin, vmax = (finite.min(), finite.max()) if finite.size else (0.0, 1.0)
    ncols = min(len(panels), 4)
    nrows = math.ceil(len(panels) / ncols)
    figure, axes = plt.subplots(
        nrows, ncols, figsize=(3.0 * ncols + 0.8, 2.6 * nrows + 0.4), squeeze=False,
        constrained_layout=True,
    )
    mesh = None
    for index, (grid, combo) in enumerate(zip(grids, panels)):
        ax = axes[index // ncols][index % ncols]
        mesh = ax.pcolormesh(
            np.arange(len(xs) + 1) - 0.5, np.arange(len(ys) + 1) - 0.5,
            np.ma.masked_invalid(grid), vmin=vmin, vmax=vmax, cmap="viridis",
        )
        ax.set_facecolor("0.85")  # cells without an ok case
        for (j, i), value in np.ndenumerate(grid):
            text = "—" if math.isnan(value) else f"{value:.3g}"
            ax.text(i, j, text, ha="center", va="center", fontsize=7, color="w" if
                    not math.isnan(value) and value < (vmin + vmax) / 2 else "k")
        ax.set_xticks(range(len(xs)), [_label(x) for x in xs], fontsize=7)
        ax.set_yticks(range(len(ys)), [_label(y) for y in ys], fontsize=7)
        ax.set_xlabel(a, fontsize=8)
        ax.set_ylabel(b, fontsize=8)
        if combo is None:
            ax.set_title(f"min over {', '.join(others)}", fontsize=8)
        elif others:
            ax.set_title(", ".join(f"{k} = {_label(c)}" for k, c in zip(others, combo)),
                         fontsize=8)
    for index in range(len(panels), nrows * ncols):
        axes[index // ncols][index % ncols].set_visible(False)
    figure.colorbar(mesh, ax=axes, label=metric, shrink=0.9)
    return figure


def _scatter_figure(rows, metric, a, b):
    import matplotlib.pyplot as plt

    def axis(key):
        values = [row.get("values", {}).get(key) for row in rows]
        if all(isinstance(v, (int, float)) for v in values):
            return values, None
        levels = sorted({str(v) for v in values})
        return [levels.index(str(v)) for v in values], levels

    x, x_levels = axis(a)
    y, y_levels = axis(b)
    colour = [_metric(row, metric) for row in rows]
    figure, ax = plt.subplots(figsize=(4.2, 3.4), constrained_layout=True)
    ok = [i for i, c in enumerate(colour) if not math.isnan(c)]
    bad = [i for i, c in enumerate(colour) if math.isnan(c)]
    points = ax.scatter([x[i] for i in ok], [y[i] for i in ok], c=[colour[i] for i in ok],
                        cmap="viridis", s=28)
    if bad:
        ax.scatter([x[i] for i in bad], [y[i] for i in bad], marker="x", color="0.4", s=28,
                   label="not ok")
        ax.legend(fontsize=7)
    if x_levels:
        ax.set_xticks(range(len(x_levels)), x_levels)
    if y_levels:
        ax.set_yticks(range(len(y_levels)), y_levels)
    ax.set_xlabel(a, fontsize=8)
    ax.set_ylabel(b, fontsize=8)
    if ok:
        figure.colorbar(points, ax=ax, label=metric)
    return figure
