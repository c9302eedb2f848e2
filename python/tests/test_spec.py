"""The sweep file: how samples are drawn and written out as full cases, and what is refused."""

import tomllib

import pytest

from lubejoint_sweep import SweepError, load

BASE = """
[bearing]
model = "dynamic"
D = 0.02
L = 0.004
c = 2e-05

[mechanism]
crank_speed_0 = 250.0

[run]
revolutions = 0.25
"""


def sweep_file(tmp_path, body, base=BASE):
    (tmp_path / "base.toml").write_text(base)
    path = tmp_path / "sweep.toml"
    path.write_text('base = "base.toml"\n' + body)
    return path


def test_grid_is_the_product_in_row_major_order_and_cases_are_base_plus_values(tmp_path):
    sweep = load(sweep_file(tmp_path, """
[vary]
"bearing.c" = [1e-05, 3e-05]
"mechanism.crank_speed_0" = [150.0, 200.0, 250.0]
"""))
    cases = sweep.cases()
    # 2 x 3 grid, the last key varying fastest (itertools.product order).
    assert [tuple(c.values.values()) for c in cases] == [
        (1e-05, 150.0), (1e-05, 200.0), (1e-05, 250.0),
        (3e-05, 150.0), (3e-05, 200.0), (3e-05, 250.0),
    ]
    assert len({c.case_id for c in cases}) == 6
    parsed = tomllib.loads(cases[4].toml_text)
    assert parsed["bearing"]["c"] == 3e-05
    assert parsed["mechanism"]["crank_speed_0"] == 200.0
    # Everything not varied is the base's.
    assert parsed["bearing"]["L"] == 0.004 and parsed["run"]["revolutions"] == 0.25
    assert sweep.timeout_s == 600.0


def test_list_zips_the_values(tmp_path):
    sweep = load(sweep_file(tmp_path, """
sample = "list"
[vary]
"bearing.c" = [1e-05, 2e-05, 3e-05]
"bearing.L" = [0.004, 0.01, 0.02]
"""))
    assert [tuple(c.values.values()) for c in sweep.cases()] == [
        (1e-05, 0.004), (2e-05, 0.01), (3e-05, 0.02),
    ]


def test_latin_hypercube_puts_one_sample_in_each_stratum_of_each_range(tmp_path):
    sweep = load(sweep_file(tmp_path, """
sample = "lhs"
samples = 8
seed = 3
[vary]
"bearing.c" = [1e-05, 3e-05]
"mechanism.crank_speed_0" = [100.0, 300.0]
"""))
    points = sweep.points()
    assert len(points) == 8
    # The defining property of a Latin hypercube (McKay, Beckman & Conover 1979): each of the
    # n equal strata of every range holds exactly one sample.
    for key, (lo, hi) in sweep.vary.items():
        strata = sorted(int((p[key] - lo) / (hi - lo) * 8) for p in points)
        assert strata == list(range(8)), key
    assert load(sweep.path).points() == points  # the seed makes it reproducible


def test_a_key_missing_from_the_base_is_added_to_its_table(tmp_path):
    sweep = load(sweep_file(tmp_path, '[vary]\n"bearing.accuracy" = [0.01]\n'))
    assert tomllib.loads(sweep.cases()[0].toml_text)["bearing"]["accuracy"] == 0.01


@pytest.mark.parametrize("body, words", [
    ('sample = "random"\n[vary]\n"bearing.c" = [1e-5]\n', ['sample = \'random\'', "grid, list, lhs"]),
    ('[vary]\n', ["[vary]"]),
    ('[vary]\n"bearing.c" = []\n', ['"bearing.c"', "non-empty list"]),
    ('timeout_s = -1\n[vary]\n"bearing.c" = [1e-5]\n', ["timeout_s = -1", "> 0"]),
    ('sample = "list"\n[vary]\n"bearing.c" = [1e-5, 2e-5]\n"bearing.L" = [0.01]\n',
     ["one length", "'bearing.c': 2", "'bearing.L': 1"]),
    ('sample = "lhs"\nsamples = 4\n[vary]\n"bearing.c" = [3e-5, 1e-5]\n',
     ['"bearing.c" = [3e-05, 1e-05]', "lo < hi"]),
    ('sample = "lhs"\n[vary]\n"bearing.c" = [1e-5, 3e-5]\n', ["samples", "None"]),
    ('seed = 1\n[vary]\n"bearing.c" = [1e-5]\n', ["seed = 1", '"lhs" only']),
    ('[vary]\n"bearing.D.x" = [1]\n', ['"bearing.D"', "not a table"]),
    ('typo = 1\n[vary]\n"bearing.c" = [1e-5]\n', ["typo", "accepted"]),
])
def test_bad_sweep_files_are_refused_naming_the_field_and_value(tmp_path, body, words):
    with pytest.raises(SweepError) as error:
        load(sweep_file(tmp_path, body)).cases()
    for word in words:
        assert word in str(error.value)


def test_a_missing_base_case_is_named(tmp_path):
    path = tmp_path / "sweep.toml"
    path.write_text('base = "nowhere.toml"\n[vary]\n"bearing.c" = [1e-5]\n')
    with pytest.raises(SweepError, match="nowhere.toml.*does not exist"):
        load(path)
