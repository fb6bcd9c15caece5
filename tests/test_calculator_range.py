"""``pedthrow range`` and ``pedthrow fit``: every number is the core's
(:func:`pedthrow.speed_range`, :func:`pedthrow.sensitivity`, :func:`pedthrow.fit_test_data`),
in the user's units; bad input exits 2 with one line on stderr naming the option.

The JSON results are compared with the core *exactly* (``==``): the CLI makes the same core
call with the same seed on the same floats (the unit factors of pedthrow.units are exact and a
spread in m, kg, deg or a ratio is passed unscaled), and JSON round-trips a float exactly.
Where a value is converted (ft, mph, km/h) the comparison is to 1e-12 relative: one
multiplication by an exact factor, rounded once.
"""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pedthrow as pt
import pytest
from calculator_run import run
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from pedthrow.units import from_si, to_si
from pedthrow_calc import cli
from pedthrow_calc.case import DEFAULT_SAMPLES, DEFAULT_SEED

FIG6 = dict(pt.FIG6_SPREADS)


def run_json(args, capsys):
    status, out, err = run([*args, "--json"], capsys)
    assert status == 0, err
    return json.loads(out)


# ------------------------------------------------------------------ range


def test_range_fig6_json_equals_the_core(capsys):
    # Fig 6's spreads (f_p ~ N(0.80, 0.20), theta ~ N(4.21, 0.80)), the default samples and
    # the documented fixed seed: the same floats as the core's own call.
    data = run_json(["range", "18.78", "--preset", "fig6"], capsys)
    r = pt.speed_range(18.78, **FIG6, n=DEFAULT_SAMPLES, seed=DEFAULT_SEED)
    assert (data["samples"], data["seed"]) == (100_000, 1)
    for key in ("low", "median", "high", "mean", "sd", "deterministic"):
        name = "deterministic_speed" if key == "deterministic" else key
        assert data[name] == getattr(r, key), key
    assert [p["speed"] for p in data["percentiles"]] == list(r.speeds)
    assert [p["percentile"] for p in data["percentiles"]] == [5.0, 50.0, 95.0]
    assert data["truncated"] == dict(r.truncated) == {"f_p": 1}  # README: 1 draw redrawn
    assert data["spreads"] == {"f_p": "N(0.8, 0.2) (fig6 preset)",
                               "theta": "N(4.21, 0.8) deg (fig6 preset)"}


def test_range_text_shows_the_readme_figures_and_the_seed(capsys):
    # README, "Speed ranges and fitting": Fig 6 spreads, 18.78 m -> 46.6 / 58.4 / 66.9 km/h.
    status, out, err = run(["range", "18.78", "--preset", "fig6", "--units", "km/h"], capsys)
    assert status == 0 and err == ""
    assert "46.6 km/h - 58.4 km/h - 66.9 km/h" in out
    assert "seed 1" in out and "100,000 draws" in out
    assert "redrawn into a parameter's domain: f_p 1" in out


def test_range_same_seed_same_numbers_other_seed_other_numbers(capsys):
    a = run_json(["range", "18.78", "--preset", "fig6", "--samples", "2000"], capsys)
    b = run_json(["range", "18.78", "--preset", "fig6", "--samples", "2000"], capsys)
    c = run_json(["range", "18.78", "--preset", "fig6", "--samples", "2000", "--seed", "7"],
                 capsys)
    assert a["low"] == b["low"] and a["seed"] == 1
    assert c["low"] != a["low"] and c["seed"] == 7
    r = pt.speed_range(18.78, **FIG6, n=2000, seed=7)
    assert c["low"] == r.low


def test_range_sd_spreads_around_the_given_values_and_the_throw(capsys):
    # An sd alone: a normal around the option given (f_p 0.74) and around THROW.
    data = run_json(["range", "18.78", "--f-p", "0.74", "--spread", "f_p=0.05",
                     "--spread", "throw=0.5", "--spread", "theta=±1", "--samples", "5000"],
                    capsys)
    r = pt.speed_range(pt.Normal(18.78, 0.5), f_p=pt.Normal(0.74, 0.05),
                       theta=pt.Normal(5.9, 1.0), n=5000, seed=1)
    assert (data["low"], data["median"], data["high"]) == (r.low, r.median, r.high)
    assert data["deterministic_speed"] == pt.vehicle_speed(18.78)  # = pedthrow speed 18.78


def test_range_whole_distributions(capsys):
    data = run_json(["range", "18.78", "--spread", "f_p=U(0.7, 0.8)",
                     "--spread", "h=TN(1.0, 0.1, 0.8, 1.2)", "--samples", "5000"], capsys)
    r = pt.speed_range(18.78, f_p=pt.Uniform(0.7, 0.8),
                       h=pt.TruncatedNormal(1.0, 0.1, 0.8, 1.2), n=5000, seed=1)
    assert (data["low"], data["median"], data["high"]) == (r.low, r.median, r.high)
    assert data["parameters"]["f_p"] == 0.75  # the spread's centre, shown as the value


def test_range_in_mph_and_feet_converts_spreads_to_si(capsys):
    # --units mph: throw and h in ft; an sd of 0.2 ft around the preset h = 1.0 m.
    data = run_json(["range", "61.6", "--units", "mph", "--spread", "h=0.2",
                     "--spread", "throw=N(61.6, 2)", "--samples", "5000"], capsys)
    r = pt.speed_range(pt.Normal(to_si(61.6, "ft"), to_si(2.0, "ft")),
                       h=pt.Normal(1.0, to_si(0.2, "ft")), n=5000, seed=1)
    for key in ("low", "median", "high"):
        assert data[key] == pytest.approx(from_si(getattr(r, key), "mph"), rel=1e-12)
    assert data["spreads"]["throw"] == "N(61.6, 2) ft"
    assert data["units"]["length"] == "ft"


def test_range_km_h(capsys):
    data = run_json(["range", "18.78", "--preset", "fig6", "--units", "km/h",
                     "--samples", "3000"], capsys)
    r = pt.speed_range(18.78, **FIG6, n=3000, seed=1)
    assert data["low"] == from_si(r.low, "km/h")


def test_range_percentiles(capsys):
    data = run_json(["range", "18.78", "--preset", "fig6", "--samples", "4000",
                     "--percentiles", "2.5,50,97.5"], capsys)
    r = pt.speed_range(18.78, **FIG6, n=4000, seed=1, percentiles=(2.5, 50, 97.5))
    assert (data["low"], data["high"]) == (r.low, r.high)
    assert [p["percentile"] for p in data["percentiles"]] == [2.5, 50.0, 97.5]


def test_range_preset_does_not_override_a_given_value(capsys):
    # --f-p given: fig6 spreads theta only (as the add-in's SPEED_RANGE does).
    data = run_json(["range", "18.78", "--preset", "fig6", "--f-p", "0.74", "--samples",
                     "3000"], capsys)
    assert set(data["spreads"]) == {"theta"}
    r = pt.speed_range(18.78, f_p=0.74, theta=FIG6["theta"], n=3000, seed=1)
    assert data["median"] == r.median


def test_range_preset_names_are_the_cores():
    assert cli._spread_presets() == tuple(pt.SPREAD_PRESETS)


def test_range_sensitivity_equals_the_core(capsys):
    data = run_json(["range", "18.78", "--preset", "fig6", "--samples", "3000",
                     "--sensitivity"], capsys)
    s = pt.sensitivity(18.78, **FIG6, levels=(5.0, 95.0))
    rows = {row["parameter"]: row for row in data["sensitivity"]["rows"]}
    assert set(rows) == {"throw" if r.parameter == "s_p" else r.parameter for r in s.rows}
    f_p = s.row("f_p")
    assert rows["f_p"]["derivative"] == f_p.derivative
    assert rows["f_p"]["elasticity"] == f_p.elasticity
    assert (rows["f_p"]["speed_low"], rows["f_p"]["speed_high"]) == (f_p.speed_low,
                                                                     f_p.speed_high)
    assert rows["throw"]["derivative"] == s.row("s_p").derivative
    assert rows["h"]["low"] is None  # a fixed parameter has no low/high (NaN -> null)


def test_range_sensitivity_in_user_units(capsys):
    # dv/dh in mph per ft = (m/s per m) * (mph per m/s) * (m per ft).
    data = run_json(["range", "61.6", "--units", "mph", "--spread", "h=0.2", "--samples",
                     "1000", "--sensitivity"], capsys)
    s = pt.sensitivity(to_si(61.6, "ft"), h=pt.Normal(1.0, to_si(0.2, "ft")))
    row = {r["parameter"]: r for r in data["sensitivity"]["rows"]}["h"]
    expected = from_si(s.row("h").derivative, "mph") * 0.3048
    assert row["derivative"] == pytest.approx(expected, rel=1e-12)
    assert row["value"] == pytest.approx(1.0 / 0.3048, rel=1e-12)


def test_range_text_sensitivity_table(capsys):
    status, out, _ = run(["range", "18.78", "--preset", "fig6", "--units", "km/h",
                          "--samples", "1000", "--sensitivity"], capsys)
    assert status == 0
    assert "Sensitivity, one parameter at a time" in out and "elasticity" in out
    assert "46.6 km/h - 66.9 km/h" in out  # f_p at its 5th/95th percentile (Fig 6)


def test_range_sample_out_is_the_cores_sample(capsys, tmp_path):
    target = tmp_path / "draws.csv"
    data = run_json(["range", "18.78", "--preset", "fig6", "--spread", "throw=0.3",
                     "--samples", "500", "--sample-out", str(target)], capsys)
    assert data["sample_file"] == str(target)
    r = pt.speed_range(pt.Normal(18.78, 0.3), **FIG6, n=500, seed=1, sample=True)
    with target.open() as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["speed [m/s]", "throw [m]", "theta [deg]", "f_p"]
    values = np.array(rows[1:], dtype=float)
    assert values.shape == (500, 4)
    assert np.array_equal(values[:, 0], r.sample)  # %.17g round-trips every double
    assert np.array_equal(values[:, 3], r.draws["f_p"])


BAD_RANGE = [
    # (args, words the one line must contain)
    (["range", "18.78", "--spread", "h=N(1, 0.5)"],
     ["--spread h", "0 <= h <= 5 m", "TruncatedNormal"]),
    (["range", "18.78", "--spread", "f_p=U(-0.1, 1)"], ["--spread f_p", "f_p > 0"]),
    (["range", "18.78", "--spread", "theta=U(-100, 10)"], ["--spread theta", "-60 <= theta <= 60"]),
    (["range", "18.78", "--spread", "foo=0.1"], ["--spread", "'foo'", "theta, phi, h"]),
    (["range", "18.78", "--spread", "g=0.1"], ["--spread", "'g'"]),
    (["range", "18.78", "--spread", "f_p"], ["--spread", "NAME=SPREAD"]),
    (["range", "18.78", "--spread", "f_p=-0.1"], ["--spread f_p", "sd >= 0"]),
    (["range", "18.78", "--spread", "f_p=N(0.8)"], ["--spread f_p", "2 numbers"]),
    (["range", "18.78", "--spread", "f_p=abc"], ["--spread f_p", "sd >= 0", "'abc'"]),
    (["range", "18.78", "--spread", "f_p=0.1", "--spread", "f_p=0.2"], ["twice"]),
    (["range", "18.78", "--spread", "f_p=N(0.8, 0.1)", "--f-p", "0.74"],
     ["--spread f_p", "centred on 0.8", "--f-p is 0.74"]),
    (["range", "18.78", "--spread", "throw=U(10, 20)"], ["--spread throw", "THROW is 18.78 m"]),
    (["range", "18.78", "--spread", "x_L=0.2"], ["--spread x_L", "Fig 3", "--x-L"]),
    (["range", "18.78", "--x-L-bilinear", "0.5", "1.5", "5", "20", "--spread", "x_L=U(0, 1)"],
     ["--spread x_L", "not both"]),
    (["range", "1", "--units", "mph", "--preset", "fig6"], ["THROW:", "minimum throw",
                                                             "1.64 ft"]),
    (["range", "18.78"], ["--spread", "no spread given", "--preset fig6"]),
    (["range", "18.78", "--preset", "fig7"], ["--preset", "invalid choice"]),
    (["range", "18.78", "--preset", "fig6", "--samples", "10"], ["--samples", "100"]),
    (["range", "18.78", "--preset", "fig6", "--samples", "1e5"], ["--samples", "whole"]),
    (["range", "18.78", "--preset", "fig6", "--seed", "-1"], ["--seed", "whole number"]),
    (["range", "18.78", "--preset", "fig6", "--percentiles", "5,x"], ["--percentiles"]),
    (["range", "18.78", "--preset", "fig6", "--percentiles", "5,101"], ["--percentiles",
                                                                       "[0, 100]"]),
    (["range", "18.78", "--preset", "fig6", "--percentiles", "0,100", "--sensitivity"],
     ["--percentiles", "quantile"]),
    (["range", "0.2", "--preset", "fig6"], ["THROW:", "minimum throw"]),
    (["range", "0.6", "--spread", "throw=U(0.1, 1.1)"], ["THROW/--spread", "minimum throw"]),
    (["range", "18.78", "--phi", "30", "--spread", "phi=5"], ["--f-p/--phi", "tan|phi|"]),
    (["range", "18.78", "--theta", "95", "--preset", "fig6"], ["--theta", "-60 <= value <= 60"]),
    (["range", "abc", "--preset", "fig6"], ["THROW", "'abc'"]),
]


@pytest.mark.parametrize("args, words", BAD_RANGE, ids=[" ".join(b[0]) for b in BAD_RANGE])
def test_range_bad_input_exits_2_with_one_line(capsys, args, words):
    status, out, err = run(args, capsys)
    assert status == 2
    assert out == ""
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert err.startswith("pedthrow")
    assert "Traceback" not in err
    for word in words:
        assert word in err, (word, err)


# ------------------------------------------------------------------ fit

SPEEDS = np.linspace(6.0, 20.0, 8)
NOISE = np.array([0.3, -0.2, 0.5, -0.4, 0.1, 0.0, -0.3, 0.2])
THROWS = pt.throw_distance(SPEEDS, f_p=0.75, theta=10.0) + NOISE


def write_csv(path, speeds, throws, header="speed,throw", delimiter=",", extra=True):
    lines = ["# staged tests, speeds and throws", header if delimiter == "," else
             header.replace(",", delimiter)]
    for i, (v, s) in enumerate(zip(speeds, throws, strict=True)):
        lines.append(f"{float(v)!r}{delimiter}{float(s)!r}")
        if extra and i == 2:
            lines += ["", "   ", "# a comment"]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_fit_json_equals_the_core(capsys, tmp_path):
    data_file = write_csv(tmp_path / "tests.csv", SPEEDS, THROWS)
    data = run_json(["fit", str(data_file)], capsys)
    expected = pt.fit_test_data(SPEEDS, THROWS)
    summary = {k: (None if isinstance(v, float) and math.isnan(v) else v)
               for k, v in expected.summary().items()}
    assert data["summary"] == summary
    assert data["n"] == 8
    params = {p["name"]: p for p in data["model"]["parameters"]}
    assert params["f_p"]["at_bound"] is True and params["f_p"]["value"] == 0.8
    assert params["theta"]["standard_error"] == expected.model.standard_error("theta")
    assert data["model"]["notes"] == list(expected.model.notes)
    assert any("at its bound" in n for n in data["model"]["notes"])
    assert data["reconstruction"]["eq24"]["f_p"] == expected.reconstruction.drag_factor.f_p
    assert data["index"]["f_eq"] == expected.index.f_eq
    assert data["model"]["residuals"]["values"] == list(expected.model.residuals)


def test_fit_text_names_the_equations(capsys, tmp_path):
    data_file = write_csv(tmp_path / "tests.csv", SPEEDS, THROWS)
    status, out, err = run(["fit", str(data_file)], capsys)
    assert status == 0 and err == ""
    for words in ("Eq 22", "Eq 23", "Eq 24", "Eq 13", "AT BOUND", "f_eq", "residuals: mean"):
        assert words in out, words


def test_fit_in_km_h_and_feet(capsys, tmp_path):
    # The same tests written in km/h and ft: the same fit, converted.
    data_file = write_csv(tmp_path / "t.csv", SPEEDS * 3.6, THROWS / 0.3048,
                          header="speed [km/h],throw [ft]")
    data = run_json(["fit", str(data_file), "--units", "km/h", "--length-units", "ft"],
                    capsys)
    expected = pt.fit_test_data(from_si(to_si(SPEEDS * 3.6, "km/h"), "m/s"),
                                to_si(THROWS / 0.3048, "ft")).summary()
    s = data["summary"]
    # the same SI data, so the same fit to the last bit, then converted once for display
    assert s["theta"] == expected["theta"]
    assert s["B"] == from_si(expected["B"], "ft")
    assert s["mean_reconstruction"] == from_si(expected["mean_reconstruction"], "km/h")
    # A of Eq 17 in km/h per sqrt(ft): v = A sqrt(s - B); the factor 3.6 sqrt(0.3048) may be
    # applied in either order, a rounding each: 2 ulps
    assert s["A"] == pytest.approx(expected["A"] * 3.6 * math.sqrt(0.3048), rel=4.5e-16)
    assert data["summary_units"]["A"] == "km/h/sqrt(ft)"


def test_fit_reads_excel_semicolon_csv_with_decimal_commas(capsys, tmp_path):
    lines = ["speed;throw"] + [f"{v:.4f};{s:.4f}".replace(".", ",")
                               for v, s in zip(SPEEDS, THROWS, strict=True)]
    path = tmp_path / "excel.csv"
    path.write_text("\ufeff" + "\n".join(lines) + "\n", encoding="utf-8")  # with Excel's BOM
    data = run_json(["fit", str(path)], capsys)
    expected = pt.fit_test_data(np.round(SPEEDS, 4), np.round(THROWS, 4)).summary()
    assert data["summary"]["f_eq"] == pytest.approx(expected["f_eq"], rel=1e-12)


def test_fit_columns_in_any_order_with_other_columns(capsys, tmp_path):
    path = tmp_path / "t.csv"
    rows = ["test,throw,note,speed"] + [f"{i},{float(s)!r},x,{float(v)!r}" for i, (v, s) in
                                        enumerate(zip(SPEEDS, THROWS, strict=True))]
    path.write_text("\n".join(rows) + "\n")
    data = run_json(["fit", str(path)], capsys)
    assert data["summary"]["f_eq"] == pt.fit_test_data(SPEEDS, THROWS).summary()["f_eq"]


def test_fit_forward_options_bounds_and_fit(capsys, tmp_path):
    v = np.linspace(3.0, 12.0, 6)
    s = pt.throw_distance(v, collision="forward", f_p=0.75, alpha=1.2)
    data_file = write_csv(tmp_path / "child.csv", v, s)
    data = run_json(["fit", str(data_file), "--collision", "forward"], capsys)
    params = {p["name"]: p["value"] for p in data["model"]["parameters"]}
    assert params["alpha"] == pytest.approx(1.2, rel=1e-6)  # fitted back (noise-free data)
    data = run_json(["fit", str(data_file), "--collision", "forward", "--bounds",
                     "f_p=0.6:0.9", "--B-bounds", "0:inf"], capsys)
    expected = pt.fit_test_data(v, s, collision="forward", bounds={"f_p": (0.6, 0.9)},
                                B_bounds=(0.0, math.inf))
    assert data["summary"]["f_p"] == expected.summary()["f_p"]
    data = run_json(["fit", str(write_csv(tmp_path / "a.csv", SPEEDS, THROWS)), "--fit",
                     "theta", "--f-p", "0.75"], capsys)
    expected = pt.fit_test_data(SPEEDS, THROWS, fit=("theta",), f_p=0.75)
    assert data["summary"]["theta"] == expected.summary()["theta"]


def test_fit_png(capsys, tmp_path):
    data_file = write_csv(tmp_path / "tests.csv", SPEEDS, THROWS)
    target = tmp_path / "fit.png"
    status, out, err = run(["fit", str(data_file), "--png", str(target)], capsys)
    assert status == 0, err
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _bad_files(tmp_path):
    files = {
        "one": "speed,throw\n10,15\n",
        "nan": "speed,throw\n10,15\n12,nan\n14,20\n",
        "text": "speed,throw\n10,15\n\n12,abc\n",
        "inf": "speed,throw\n10,15\ninf,12\n",
        "negative": "speed,throw\n10,15\n-1,3\n",
        "short": "speed,throw\n10,15\n12\n",
        "header": "v,s\n10,15\n",
        "twice": "speed,speed,throw\n1,1,1\n",
        "unit": "speed [mph],throw\n10,15\n",
        "empty": "",
        "nodata": "# nothing\nspeed,throw\n\n",
    }
    paths = {}
    for name, text in files.items():
        paths[name] = tmp_path / f"{name}.csv"
        paths[name].write_text(text)
    paths["binary"] = tmp_path / "binary.csv"
    paths["binary"].write_bytes(b"\xff\xfe\x00speed")
    return paths


BAD_FIT = [
    ("one", [], ["one.csv", "fewer data points (1) than fitted parameters (2"]),
    ("nan", [], ["nan.csv line 3", "throw", "'nan'"]),
    ("text", [], ["text.csv line 4", "throw", "'abc'"]),
    ("inf", [], ["inf.csv line 3", "speed", "'inf'"]),
    ("negative", [], ["line 3", "speed", "0 <= value"]),
    ("short", [], ["short.csv line 3", "fields"]),
    ("header", [], ["header.csv line 1", "speed", "throw"]),
    ("twice", [], ["line 1", "twice"]),
    ("unit", ["--units", "km/h"], ["line 1", "mph", "--units", "km/h"]),
    ("empty", [], ["empty.csv", "is empty"]),
    ("nodata", [], ["nodata.csv", "no data rows"]),
    ("binary", [], ["binary.csv", "UTF-8"]),
    ("good", ["--f-p", "0.7"], ["--f-p", "fitted"]),
    ("good", ["--bounds", "h=0:1"], ["--bounds", "not fitted"]),
    ("good", ["--bounds", "f_p=0:1"], ["--bounds", "f_p > 0"]),
    ("good", ["--bounds", "f_p=0.9:0.8"], ["--bounds f_p", "LOW < HIGH"]),
    ("good", ["--bounds", "f_p0.7"], ["--bounds", "NAME=LOW:HIGH"]),
    ("good", ["--bounds", "g=1:2"], ["--bounds", "NAME=LOW:HIGH"]),
    ("good", ["--fit", "f_p,foo"], ["--fit", "distinct"]),
    ("good", ["--B-bounds", "3"], ["--B-bounds", "LOW:HIGH"]),
    ("good", ["--phi", "40"], ["--f-p/--phi", "tan|phi|"]),
    ("good", ["--h", "-1"], ["--h", "0 <= value <= 5 m"]),
    ("missing", [], ["missing.csv"]),
]


@pytest.mark.parametrize("name, extra, words", BAD_FIT,
                         ids=[f"{b[0]} {' '.join(b[1])}" for b in BAD_FIT])
def test_fit_bad_input_exits_2_with_one_line(capsys, tmp_path, name, extra, words):
    paths = _bad_files(tmp_path)
    paths["good"] = write_csv(tmp_path / "good.csv", SPEEDS, THROWS)
    path = paths.get(name, tmp_path / f"{name}.csv")
    status, out, err = run(["fit", str(path), *extra], capsys)
    assert status == 2
    assert out == ""
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert "Traceback" not in err
    for word in words:
        assert word in err, (word, err)


# ------------------------------------------------------------------ help and fuzzing


@pytest.mark.parametrize("command", ["range", "fit"])
def test_help_has_examples(capsys, command):
    status, out, _ = run([command, "--help"], capsys)
    assert status == 0
    examples = out.split("examples:")[1]
    assert examples.count(f"pedthrow {command}") >= 3
    assert "--json" in out


def test_top_level_help_lists_range_and_fit(capsys):
    _, out, _ = run(["--help"], capsys)
    assert "pedthrow range" in out and "pedthrow fit" in out


_SPREAD_TEXT = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.text(max_size=10),
    st.builds(lambda f, a, b: f"{f}({a}, {b})", st.sampled_from(["N", "U", "TN", "x"]),
              st.floats(-5, 50).map(lambda x: f"{x:.3g}"),
              st.floats(-1, 5).map(lambda x: f"{x:.3g}")),
    st.sampled_from(["", "±0.1", "+-0.1", "N(0.8,0.2)", "TN(5,1,0,10)", "U(0.7,0.8)",
                     "N(1,2,3)", "0", "1e999", "-0"]),
)


@settings(max_examples=150, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(
    throw=st.sampled_from(["18.78", "5", "0.3", "40", "x"]),
    spreads=st.lists(st.tuples(st.sampled_from(["throw", "theta", "phi", "h", "f_p", "mu",
                                                "alpha", "m_c", "m_p", "x_L", "s_p", "q"]),
                               _SPREAD_TEXT), max_size=3),
    percentiles=st.sampled_from(["5,50,95", "50", "0,100", "", "1,2,x", "-5"]),
    samples=st.sampled_from(["100", "500", "99", "abc"]),
    units=st.sampled_from(["m/s", "km/h", "mph"]),
    sensitivity=st.booleans(),
)
def test_range_any_input_answers_or_exits_2_with_one_line(capsys, throw, spreads,
                                                          percentiles, samples, units,
                                                          sensitivity):
    args = ["range", throw, "--units", units, "--percentiles", percentiles,
            "--samples", samples, "--json"]
    for name, text in spreads:
        args += ["--spread", f"{name}={text}"]
    if sensitivity:
        args.append("--sensitivity")
    status, out, err = run(args, capsys)
    if status == 0:
        data = json.loads(out)
        assert math.isfinite(data["low"]) and data["low"] <= data["median"] <= data["high"]
        assert err == ""
    else:
        assert status == 2 and out == ""
        assert err.count("\n") == 1 and err.startswith("pedthrow"), err
        assert "Traceback" not in err


_CELL = st.one_of(st.floats(allow_nan=True, allow_infinity=True).map(repr),
                  st.floats(0, 40).map(lambda x: f"{x:.3f}"), st.text(max_size=5))


@settings(max_examples=100, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(rows=st.lists(st.tuples(_CELL, _CELL), min_size=0, max_size=6),
       header=st.sampled_from(["speed,throw", "throw,speed", "speed [m/s],throw [m]",
                               "speed", "a,b", ""]))
def test_fit_any_csv_answers_or_exits_2_with_one_line(capsys, tmp_path_factory, rows, header):
    path = tmp_path_factory.mktemp("fuzz") / "data.csv"
    text = header + "\n" + "\n".join(",".join(c.replace(",", " ") for c in row)
                                     for row in rows)
    path.write_text(text, encoding="utf-8")
    status, out, err = run(["fit", str(path), "--json"], capsys)
    if status == 0:
        assert json.loads(out)["n"] >= 2 and err == ""
    else:
        assert status == 2 and out == ""
        assert err.count("\n") == 1 and "Traceback" not in err, err
