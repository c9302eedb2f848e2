"""The sweep file: a base case plus what varies, and the full case each sample makes.

A sweep file (TOML)::

    base = "pin.toml"            # a cosim case file, relative to this file
    sample = "grid"              # "grid" (default) | "list" | "lhs"
    timeout_s = 600              # per case
    samples = 20                 # lhs only
    seed = 1                     # lhs only
    [vary]                       # keyed like the case file
    "bearing.c" = [10e-6, 20e-6] # grid/list: the values; lhs: [lo, hi]
    [plot]
    metrics = ["min_h_min"]      # the summary columns drawn over each pair of varied keys

Every case is written out in full (base + its varied values) so that it can be rerun alone
with ``cosim run --case`` and does not depend on command-line flags.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

import tomli_w

SAMPLES = ("grid", "list", "lhs")
DEFAULT_TIMEOUT_S = 600.0


class SweepError(ValueError):
    """A sweep file that cannot be run; the message names the field and the value."""


@dataclass(frozen=True)
class Case:
    """One sample of the sweep: its id, the varied values and the full case file text."""

    case_id: str
    values: dict
    toml_text: str

    @property
    def sha256(self) -> str:
        return hashlib.sha256(self.toml_text.encode()).hexdigest()


@dataclass
class Sweep:
    path: Path
    base_path: Path
    base: dict
    vary: dict
    sample: str = "grid"
    timeout_s: float = DEFAULT_TIMEOUT_S
    samples: int | None = None
    seed: int | None = None
    metrics: list = field(default_factory=lambda: ["min_h_min"])

    @property
    def keys(self) -> list[str]:
        return list(self.vary)

    def points(self) -> list[dict]:
        """The varied values of every case, in a fixed order."""
        if self.sample == "grid":
            combos = itertools.product(*self.vary.values())
            return [dict(zip(self.keys, combo)) for combo in combos]
        if self.sample == "list":
            n = len(next(iter(self.vary.values())))
            return [{k: v[i] for k, v in self.vary.items()} for i in range(n)]
        return self._latin_hypercube()

    def _latin_hypercube(self) -> list[dict]:
        from scipy.stats import qmc

        sampler = qmc.LatinHypercube(d=len(self.vary), seed=self.seed)
        unit = sampler.random(n=self.samples)
        lo = [r[0] for r in self.vary.values()]
        hi = [r[1] for r in self.vary.values()]
        scaled = qmc.scale(unit, lo, hi)
        return [
            {k: float(row[j]) for j, k in enumerate(self.keys)} for row in scaled
        ]

    def cases(self) -> list[Case]:
        points = self.points()
        width = max(4, len(str(len(points) - 1)))
        cases = []
        for i, values in enumerate(points):
            document = copy.deepcopy(self.base)
            for key, value in values.items():
                set_dotted(document, key, value)
            cases.append(Case(f"case{i:0{width}d}", values, tomli_w.dumps(document)))
        return cases


def set_dotted(document: dict, key: str, value) -> None:
    """Sets ``document["a"]["b"] = value`` for the key ``"a.b"``, creating missing tables."""
    *tables, leaf = key.split(".")
    node = document
    for depth, name in enumerate(tables):
        child = node.setdefault(name, {})
        if not isinstance(child, dict):
            where = ".".join(tables[: depth + 1])
            raise SweepError(
                f'[vary] "{key}": "{where}" is a value in the base case, not a table'
            )
        node = child
    node[leaf] = value


def _scalar(value) -> bool:
    return isinstance(value, (bool, int, float, str))


def _number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _read_toml(path: Path, what: str) -> dict:
    try:
        return tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise SweepError(f"{what} {path} does not exist") from None
    except tomllib.TOMLDecodeError as e:
        raise SweepError(f"{what} {path} is not valid TOML: {e}") from None


def load(path: str | Path) -> Sweep:
    """Reads and checks a sweep file; raises SweepError naming what is wrong."""
    path = Path(path)
    document = _read_toml(path, "sweep file")

    known = {"base", "sample", "timeout_s", "samples", "seed", "vary", "plot"}
    unknown = sorted(set(document) - known)
    if unknown:
        raise SweepError(
            f"{path}: unknown field(s) {', '.join(unknown)}; accepted: {', '.join(sorted(known))}"
        )

    base_name = document.get("base")
    if not isinstance(base_name, str):
        raise SweepError(f'{path}: "base" must name the base case file, got {base_name!r}')
    base_path = (path.parent / base_name).resolve()
    base = _read_toml(base_path, f'{path}: base case "{base_name}":')

    sample = document.get("sample", "grid")
    if sample not in SAMPLES:
        raise SweepError(f'{path}: sample = {sample!r}; accepted: {", ".join(SAMPLES)}')

    timeout_s = document.get("timeout_s", DEFAULT_TIMEOUT_S)
    if not _number(timeout_s) or not (timeout_s > 0 and math.isfinite(timeout_s)):
        raise SweepError(f"{path}: timeout_s = {timeout_s!r}; accepted: a finite number > 0")

    vary = document.get("vary")
    if not isinstance(vary, dict) or not vary:
        raise SweepError(f"{path}: a [vary] table with at least one key is required")
    for key, values in vary.items():
        if not isinstance(values, list) or not values:
            raise SweepError(f'[vary] "{key}" = {values!r}; accepted: a non-empty list')
        if not all(_scalar(v) for v in values):
            raise SweepError(f'[vary] "{key}" = {values!r}; accepted: numbers, strings or booleans')

    samples = document.get("samples")
    seed = document.get("seed")
    if sample == "list":
        lengths = {key: len(values) for key, values in vary.items()}
        if len(set(lengths.values())) != 1:
            raise SweepError(
                f'{path}: sample = "list" needs lists of one length, got {lengths}'
            )
    if sample == "lhs":
        if not isinstance(samples, int) or isinstance(samples, bool) or samples < 1:
            raise SweepError(f'{path}: sample = "lhs" needs samples = an integer >= 1, got {samples!r}')
        if seed is not None and (not isinstance(seed, int) or isinstance(seed, bool) or seed < 0):
            raise SweepError(f"{path}: seed = {seed!r}; accepted: an integer >= 0")
        for key, bounds in vary.items():
            ok = (
                len(bounds) == 2
                and all(_number(b) and math.isfinite(b) for b in bounds)
                and bounds[0] < bounds[1]
            )
            if not ok:
                raise SweepError(
                    f'[vary] "{key}" = {bounds!r}; sample = "lhs" accepts [lo, hi] with lo < hi'
                )
    elif samples is not None or seed is not None:
        raise SweepError(
            f'{path}: samples = {samples!r}, seed = {seed!r} with sample = "{sample}": '
            'they apply to sample = "lhs" only'
        )

    plot = document.get("plot", {})
    metrics = plot.get("metrics", ["min_h_min"]) if isinstance(plot, dict) else None
    if not isinstance(metrics, list) or not all(isinstance(m, str) for m in metrics):
        raise SweepError(f"{path}: [plot] metrics = {metrics!r}; accepted: a list of column names")

    return Sweep(
        path=path.resolve(),
        base_path=base_path,
        base=base,
        vary=vary,
        sample=sample,
        timeout_s=float(timeout_s),
        samples=samples,
        seed=seed,
        metrics=metrics,
    )
