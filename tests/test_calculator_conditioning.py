"""How well the throw determines the speed, in every surface of the calculator: ``pedthrow
speed`` (text and ``--json``, ``--throw-uncertainty``), the report's result table, the
window's result rows, and the draws of a range the throw does not determine
(docs/model.md, 'What the throw determines'; docs/calculator.md).

* generated cases in each unit system: the JSON's conditioning is the core's
  :func:`pedthrow.speed_conditioning` converted with the exact unit factors written out here
  (3.6, 0.44704, 0.3048; 1e-14 relative allows the two roundings of a product of exact
  factors, a wrong factor is off by 9 % or more); the text line prints those numbers at the
  precision it shows and a band whose two ends differ;
* the threshold from the paper's equations, not from the core: launched from the road
  (h = 0) at theta = phi = 0, Eq 5 gives no flight (t_R = 0, R = 0 by Eq 4) and Eqs 8-10 a
  slide s_p = (k v)^2 / (2 g f_p) with k = alpha m_c / (m_c + m_p) (Eqs 2-3), so
  ds_p/dv_c0 = k^2 v / (g f_p): the speed where that is 1/CONDITIONING_LIMIT, 1 % either
  side, is answered above and refused below, naming the inputs the core names;
* generated cases on both sides of the threshold (launches from near the road, throws
  near the minimum throw): the calculator answers exactly where the core does, with
  dv/ds_p at most the limit, and refuses naming the options of the core's parameters;
* ranges count the draws given no speed as the core does (text, JSON, sample file), and the
  distribution figure leaves them out.
"""

from __future__ import annotations

import json
import math
import re
import shutil
import subprocess

import numpy as np
import pedthrow as pt
import pytest
from calculator_run import run
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from pedthrow.domain import CONDITIONING_RULE
from pedthrow.units import from_si, to_si

SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.filter_too_much])

# the unit systems of the command line: --units and --length-units
SYSTEMS = [("m/s", None), ("km/h", None), ("mph", None), ("mph", "m"), ("km/h", "ft")]
SPEED_FACTOR = {"m/s": 1.0, "km/h": 1.0 / 3.6, "mph": 0.44704}  # m/s per unit, exact
LENGTH_FACTOR = {"m": 1.0, "ft": 0.3048}  # m per unit, exact
DEFAULT_LENGTH = {"m/s": "m", "km/h": "m", "mph": "ft"}

# the command line's names of the core's inputs (docs/calculator.md)
OPTIONS = {"s_p": "THROW", "theta": "--theta", "phi": "--phi", "h": "--h", "f_p": "--f-p",
           "mu": "--mu", "alpha": "--alpha", "m_c": "--m-c", "m_p": "--m-p", "x_L": "--x-L",
           "g": "--g", "throw_uncertainty": "--throw-uncertainty"}
LENGTHS = ("h", "x_L")


def blamed(err: str) -> set[str]:
    return set(err.split(": error: ", 1)[1].split(": ", 1)[0].split("/"))


def units_args(speed: str, length: str | None) -> list[str]:
    return ["--units", speed] + ([] if length is None else ["--length-units", length])


def typed_case(params: dict, length: str) -> tuple[list[str], dict]:
    """The options for ``params`` (SI) typed in ``length``, and the SI values the command
    reads back from them (what the core is then called with)."""
    args, si = [], {}
    for name, value in params.items():
        if value is None:
            continue
        if name in LENGTHS:
            text = repr(from_si(value, length))
            si[name] = to_si(float(text), length)
        else:
            text = repr(float(value))
            si[name] = float(text)
        args += [OPTIONS[name], text]
    return args, si


def shown_as(shown: str, value: float) -> bool:
    """``shown`` is ``value`` at the precision printed."""
    decimals = len(shown.split(".")[1]) if "." in shown else 0
    return shown == f"{value:.{decimals}f}"


LINE = re.compile(r"dv/ds_p (\S+) \((\S+)\)/(\S+): ±(\S+) (\S+) of throw moves the speed to "
                  r"(\S+) … (\S+) (\S+)")

cases = st.fixed_dictionaries({
    "theta": st.floats(-60.0, 60.0),
    "phi": st.one_of(st.just(0.0), st.floats(-8.0, 8.0)),
    "h": st.one_of(st.sampled_from([0.0, 1e-4, 1e-3]), st.floats(0.0, 5.0,
                                                                  allow_subnormal=False)),
    "f_p": st.floats(0.5, 1.2),
    "mu": st.one_of(st.none(), st.floats(0.0, 2.0)),
    "alpha": st.floats(0.5, 2.0),
    "x_L": st.one_of(st.none(), st.floats(0.0, 2.0, allow_subnormal=False)),
})  # no subnormal lengths: typed in ft they would lose digits (refused by pedthrow.units)


# -- pedthrow speed: the JSON is the core's, the text shows it ---------------------------------
@SETTINGS
@given(params=cases, v=st.floats(0.2, 60.0), system=st.sampled_from(SYSTEMS),
       u=st.one_of(st.none(), st.floats(0.01, 3.0)), collision=st.sampled_from(["wrap",
                                                                               "forward"]))
def test_speed_json_and_text_are_the_cores_conditioning_in_the_users_units(
        capsys, params, v, system, u, collision):
    speed_unit, length_override = system
    length = length_override or DEFAULT_LENGTH[speed_unit]
    with np.errstate(all="ignore"):
        try:
            s_si = float(pt.throw_distance(v, collision=collision, **params))
        except pt.DomainError:
            return  # not a case of the model (the core's own tests)
    throw = repr(from_si(s_si, length))
    options, given = typed_case(params, length)
    args = ["speed", throw, "--collision", collision, *options,
            *units_args(speed_unit, length_override)]
    u_si = pt.THROW_UNCERTAINTY
    if u is not None:
        args += ["--throw-uncertainty", repr(u)]
        u_si = to_si(u, length)
    try:
        with np.errstate(all="ignore"):
            c = pt.speed_conditioning(to_si(float(throw), length), collision=collision,
                                      throw_uncertainty=u_si, **given)
    except pt.DomainError as exc:
        status, out, err = run([*args, "--json"], capsys)
        band = exc.parameter == "throw_uncertainty"
        if band and u is None:  # the speed stands; the default band has no upper speed
            assert status == 0, err
            assert json.loads(out)["conditioning"]["dv_ds"] is None
            return
        event("refused")
        assert status == 2 and out == "" and err.count("\n") == 1, err
        assert blamed(err) == {OPTIONS[n] for n in exc.parameters}, (exc.parameters, err)
        return
    event("answered")
    status, out, err = run([*args, "--json"], capsys)
    assert status == 0, err
    data = json.loads(out)
    d = data["conditioning"]
    S, L = SPEED_FACTOR[speed_unit], LENGTH_FACTOR[length]
    assert data["vehicle_speed"] == pytest.approx(c.v_c0 / S, rel=1e-14)
    assert d["dv_ds"] == pytest.approx(c.dv_ds * L / S, rel=1e-14)
    assert d["speed_change"] == pytest.approx(c.speed_change / S, rel=1e-14)
    assert d["speed_low"] == pytest.approx(c.speed_low / S, rel=1e-14, abs=0.0)
    assert d["speed_high"] == pytest.approx(c.speed_high / S, rel=1e-14)
    assert d["throw_uncertainty"] == pytest.approx(c.throw_uncertainty / L, rel=1e-14)
    assert (d["dv_ds_unit"], d["speed_unit"], d["throw_uncertainty_unit"]) == (
        f"({speed_unit})/{length}", speed_unit, length)
    assert d["dv_ds"] <= d["limit"] == pytest.approx(pt.CONDITIONING_LIMIT * L / S, rel=1e-14)
    # the text: one line with the same numbers at the precision it prints them
    status, out, err = run(args, capsys)
    assert status == 0, err
    match = LINE.search(out)
    assert match, out
    dv, su, lu, shown_u, u_unit, low, high, unit = match.groups()
    assert (su, lu, u_unit, unit) == (speed_unit, length, length, speed_unit)
    assert dv == f"{d['dv_ds']:.3g}" and shown_u == f"{d['throw_uncertainty']:.6g}"
    assert shown_as(low, d["speed_low"]) and shown_as(high, d["speed_high"])
    assert float(low) < float(high)  # the printed band shows its width


def test_the_readme_example_states_its_conditioning(capsys):
    # README: 18.78 m, adult wrap presets: 15.45 m/s; +-0.1 m of throw, the exact inverse
    # at 18.68 m and 18.88 m (pedthrow.speed_conditioning's own example: 15.4037, 15.4927)
    status, out, err = run(["speed", "18.78"], capsys)
    assert status == 0, err
    assert ("dv/ds_p 0.445 (m/s)/m: ±0.1 m of throw moves the speed to 15.40 … 15.49 m/s"
            in out)
    status, out, err = run(["speed", "61.6", "--units", "mph"], capsys)
    assert "±0.328084 ft of throw" in out  # the default 0.1 m, in the user's unit


# -- the threshold, from Eqs 2-10 with no flight -------------------------------------------------
def _flat_case_speed(dv_ds: float) -> float:
    """The speed of the forward preset from the road (h = 0, theta = phi = 0, x_L = 0) at
    which dv_c0/ds_p is ``dv_ds``: s_p = (k v)^2 / (2 g f_p), ds_p/dv_c0 = k^2 v / (g f_p)."""
    k = 1.0 * 1125.0 / (1125.0 + 30.0)  # alpha m_c / (m_c + m_p), Table 1 (forward)
    return 9.81 * 0.74 / (k * k * dv_ds)


@pytest.mark.parametrize("system", SYSTEMS)
@pytest.mark.parametrize("side", [0.99, 1.01])
def test_the_threshold_of_the_paper_equations_either_side(capsys, system, side):
    speed_unit, length_override = system
    length = length_override or DEFAULT_LENGTH[speed_unit]
    k = 1125.0 / 1155.0
    v = _flat_case_speed(pt.CONDITIONING_LIMIT) * side
    s_p = (k * v) ** 2 / (2 * 9.81 * 0.74)  # Eq 10 with Eq 9 at no flight
    args = ["speed", repr(from_si(s_p, length)), "--collision", "forward", "--h", "0",
            *units_args(speed_unit, length_override), "--json"]
    status, out, err = run(args, capsys)
    if side > 1:  # dv/ds_p 1 % below the limit: answered, with that dv/ds_p
        assert status == 0, err
        d = json.loads(out)["conditioning"]
        S, L = SPEED_FACTOR[speed_unit], LENGTH_FACTOR[length]
        # the speed of the throw typed in the user's unit: 1e-9 covers the Newton iteration
        assert d["dv_ds"] == pytest.approx(pt.CONDITIONING_LIMIT / side * L / S, rel=1e-9)
    else:  # 1 % above: refused, naming the options of the inputs the core names
        assert status == 2 and out == "" and err.count("\n") == 1, err
        with pytest.raises(pt.DomainError) as info:
            pt.vehicle_speed(to_si(float(args[1]), length), collision="forward", h=0.0)
        assert info.value.valid == CONDITIONING_RULE
        assert "THROW" in blamed(err) == {OPTIONS[n] for n in info.value.parameters}, err
        assert "1 cm of throw moves the speed by more than 1 m/s" in err
        if (speed_unit, length) != ("m/s", "m"):
            limit = pt.CONDITIONING_LIMIT * LENGTH_FACTOR[length] / SPEED_FACTOR[speed_unit]
            assert f"{limit:.4g} ({speed_unit})/{length}" in err


@settings(max_examples=80, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(collision=st.sampled_from(["wrap", "forward"]),
       h=st.one_of(st.sampled_from([0.0, 1e-6, 1e-5, 1e-4, 3e-4, 5e-4, 6e-4, 1e-3]),
                   st.floats(0.0, 2e-3, allow_subnormal=False)),
       above=st.one_of(st.sampled_from([0.0, 1e-7, 1e-5, 1e-4, 1e-3, 1e-2]),
                       st.floats(0.0, 0.05)),
       theta=st.floats(-30.0, 30.0), phi=st.floats(-5.0, 5.0),
       system=st.sampled_from(SYSTEMS))
def test_near_the_road_the_calculator_answers_exactly_where_the_core_does(
        capsys, collision, h, above, theta, phi, system):
    speed_unit, length_override = system
    length = length_override or DEFAULT_LENGTH[speed_unit]
    options, given = typed_case({"h": h, "theta": theta, "phi": phi}, length)
    throw = repr(from_si(pt.minimum_throw(collision=collision, **given) + above, length))
    args = ["speed", throw, "--collision", collision, *options,
            *units_args(speed_unit, length_override), "--json"]
    status, out, err = run(args, capsys)
    try:
        with np.errstate(all="ignore"):
            pt.vehicle_speed(to_si(float(throw), length), collision=collision, **given)
    except pt.DomainError as exc:
        assert status == 2 and out == "" and err.count("\n") == 1, err
        if exc.valid == CONDITIONING_RULE:
            event("refused for conditioning")
            assert blamed(err) == {OPTIONS[n] for n in exc.parameters}, (exc.parameters, err)
        return
    event("answered")
    assert status == 0, err
    d = json.loads(out)["conditioning"]
    assert d["dv_ds"] is None or d["dv_ds"] <= d["limit"]


def test_a_band_beyond_the_fastest_throw(capsys):
    top = pt.throw_distance(pt.V_MAX)
    # the default band: the speed stands, the band is n/a with its reason
    status, out, err = run(["speed", repr(top - 0.05), "--json"], capsys)
    assert status == 0, err
    d = json.loads(out)["conditioning"]
    assert d["dv_ds"] is None and d["speed_high"] is None and "150 m/s" in d["reason"]
    status, out, err = run(["speed", repr(top - 0.05)], capsys)
    assert "dv/ds_p: no band for ±0.1 m of throw" in out
    # a band asked for: refused, naming the option and the throw
    status, out, err = run(["speed", repr(top - 0.05), "--throw-uncertainty", "0.1"], capsys)
    assert status == 2 and blamed(err) == {"--throw-uncertainty", "THROW"}, err


@pytest.mark.parametrize("typed, words", [("0", "0 < value <= 10000 m"),
                                          ("-1", "0 < value <= 10000 m"),
                                          ("1,5", "comma"), ("nan", "finite")])
def test_a_bad_throw_uncertainty_names_its_option(capsys, typed, words):
    for command in (["speed", "18.78"], ["report", "18.78", "-o", "unused.pdf"]):
        status, out, err = run([*command, "--throw-uncertainty", typed], capsys)
        assert status == 2 and out == "" and err.count("\n") == 1, err
        assert blamed(err) == {"--throw-uncertainty"} and words in err, err


# -- ranges: draws given no speed ------------------------------------------------------------------
@settings(max_examples=10, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(top=st.floats(0.5, 10.0), seed=st.integers(0, 2**16))
def test_a_range_counts_the_draws_the_throw_does_not_determine(capsys, tmp_path, top, seed):
    # Forward projection from the road (h = 0): a throw within a few tenths of a millimetre
    # of the drop does not determine the speed; a uniform throw from 0 lands there now and
    # then. The count is the core's, the sample file has those draws as nan.
    n = 20_000
    spread = f"throw=U(0, {top!r})"
    args = ["range", repr(top / 2), "--collision", "forward", "--h", "0", "--spread", spread,
            "--samples", str(n), "--seed", str(seed)]
    try:
        core = pt.speed_range(pt.Uniform(0.0, top), collision="forward", h=0.0, n=n,
                              seed=seed)
    except pt.DomainError as exc:  # more than 0.1 % of the draws: refused
        assert exc.valid == CONDITIONING_RULE
        status, out, err = run(args, capsys)
        assert status == 2 and "--spread throw" in blamed(err), err
        return
    event("some draws without a speed" if core.ill_conditioned else "none")
    sample = tmp_path / "draws.csv"
    status, out, err = run([*args, "--json", "--sample-out", str(sample)], capsys)
    assert status == 0, err
    data = json.loads(out)
    assert data["ill_conditioned"] == core.ill_conditioned
    assert data["median"] == core.median and data["sd"] == core.sd
    speeds = np.loadtxt(sample, delimiter=",", skiprows=1)[:, 0]
    assert np.isnan(speeds).sum() == core.ill_conditioned
    status, out, err = run(args, capsys)
    counted = f"draws given no speed: {core.ill_conditioned:,} of {n:,}"
    assert (counted in out) == (core.ill_conditioned > 0)


def test_the_distribution_figure_leaves_out_the_draws_without_a_speed():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from pedthrow_calc import figure
    from pedthrow_calc.case import Units

    speeds = np.r_[np.linspace(10.0, 20.0, 999), np.nan]
    fig, ax = plt.subplots()
    figure.draw_distribution(ax, speeds, [("50th percentile", 15.0)], Units())
    curve = fig.axes[1].lines[0]  # the cumulative fraction on the second scale
    assert np.isfinite(curve.get_xdata()).all()
    assert curve.get_xdata()[0] == 10.0 and curve.get_xdata()[-1] == 20.0
    plt.close(fig)


# -- the report and the window -------------------------------------------------------------------
def _pdf_text(path) -> str:
    tool = shutil.which("pdftotext")
    if tool is None:
        pytest.skip("pdftotext (poppler-utils) is not installed: scripts/setup installs it")
    return subprocess.run([tool, "-layout", str(path), "-"], capture_output=True, text=True,
                          check=True, timeout=60).stdout


@pytest.mark.parametrize("words", [["18.78", "--units", "km/h"],
                                   ["61.6", "--units", "mph", "--throw-uncertainty", "1"]])
def test_the_report_states_the_conditioning_of_the_speed(capsys, tmp_path, words):
    path = tmp_path / "case.pdf"
    status, out, err = run(["report", *words, "-o", str(path), "--samples", "2000"], capsys)
    assert status == 0, err
    text = _pdf_text(path)
    status, out, err = run(["speed", *words, "--json"], capsys)
    d = json.loads(out)["conditioning"]
    match = re.search(r"dv/ds_p, the speed change per unit of throw\s+(\S+) \((\S+)\)/(\S+)",
                      text)
    assert match and match.group(1) == f"{d['dv_ds']:.3g}", text
    assert match.group(2, 3) == (d["speed_unit"], d["throw_uncertainty_unit"])
    match = re.search(r"speeds for the throw ± (\S+) (\S+)\s+(\S+) … (\S+) (\S+)", text)
    assert match, text
    assert match.group(1) == f"{d['throw_uncertainty']:.6g}"
    assert shown_as(match.group(3), d["speed_low"]) and shown_as(match.group(4),
                                                                 d["speed_high"])


def test_the_window_shows_the_conditioning_of_the_speed(capsys):
    from pedthrow_calc.form import CalculatorForm

    form = CalculatorForm(units="km/h")
    form.set("throw", "18.78")
    result = form.evaluate()
    label, value, note = next(r for r in result.rows if r[0] == "conditioning dv/ds_p")
    status, out, err = run(["speed", "18.78", "--units", "km/h", "--json"], capsys)
    d = json.loads(out)["conditioning"]
    assert value == f"{d['dv_ds']:.3g} (km/h)/m"
    low, high = re.search(r"±0\.1 m of throw moves the speed to (\S+) … (\S+) km/h",
                          note).groups()
    assert shown_as(low, d["speed_low"]) and shown_as(high, d["speed_high"])
    assert math.isclose(float(high) - float(low), 0.3, abs_tol=0.11)  # 55.45 - 55.77 km/h
