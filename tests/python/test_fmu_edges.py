"""The rough edges other importers hit (issue 12, item 4), for every FMU of
the workspace: each parameter's declared min and max are accepted and the
next double outside is refused; no start value and no fmi2GetReal result is
non-finite (OMSimulator logs "getReal returned +-inf"); messages are plain
words, without Rust's debug formatting (Some(...), None)."""

import math
import re

import pytest

import fmu_helpers as fh
import reference_model as rm
from fmu_helpers import ERROR, OK, WARNING

ALL_FMUS = ["TwoAxleRailVehicle", "SkyhookController", "Coupler", "TrackLine"]
DEBUG_FORMATTING = re.compile(r"\bSome\(|\bNone\b|\bOk\(|\bErr\(")


@pytest.fixture(params=ALL_FMUS)
def every_fmu(request, fmu_files):
    return fmu_files(request.param)


def bounded(f):
    """(variable, bound name, bound, just outside) of every declared parameter bound."""
    out = []
    for v in f.md.modelVariables:
        if v.causality != "parameter" or v.type not in ("Real", "Integer"):
            continue
        for which, toward in (("min", -math.inf), ("max", math.inf)):
            text = getattr(v, which)
            if text is None:
                continue
            bound = float(text)
            outside = bound + (1 if toward > 0 else -1) if v.type == "Integer" else math.nextafter(bound, toward)
            out.append((v, which, bound, outside))
    return out


def set_one(inst, v, value):
    if v.type == "Integer":
        return inst.set_integer([v.name], [int(value)])
    return inst.set_real([v.name], [value])


def assert_plain(messages):
    bad = [m for m in messages if DEBUG_FORMATTING.search(m)]
    assert not bad, f"Rust debug formatting in messages: {bad}"


def test_declared_bounds_are_accepted_and_just_outside_refused(every_fmu):
    cases = bounded(every_fmu)
    assert cases, "no parameter declares a bound"
    for v, which, bound, outside in cases:
        inst = fh.Instance(every_fmu)
        try:
            assert inst.setup() == OK
            assert set_one(inst, v, bound) <= WARNING, f"{v.name} = {which} {bound!r} refused: {inst.errors()}"
            assert inst.enter_init() == OK, inst.errors()
            st, got = (inst.get_integer if v.type == "Integer" else inst.get_real)([v.name])
            assert st == OK and got[0] == bound, (v.name, got)
        finally:
            inst.free()
        inst = fh.Instance(every_fmu)
        try:
            assert inst.setup() == OK
            assert set_one(inst, v, outside) == ERROR, f"{v.name} = {outside!r}, just outside its {which} {bound!r}, accepted"
            assert_plain(inst.errors())
        finally:
            inst.free()


def test_no_start_value_is_non_finite(every_fmu):
    starts = {v.name: v.start for v in every_fmu.md.modelVariables if v.type == "Real" and v.start is not None}
    assert starts
    bad = {n: s for n, s in starts.items() if not math.isfinite(float(s))}
    assert not bad, f"non-finite start values: {bad}"


def test_no_get_real_result_is_non_finite(every_fmu):
    reals = [v.name for v in every_fmu.md.modelVariables if v.type == "Real"]
    inst = fh.Instance(every_fmu)
    try:
        seen = {}
        assert inst.setup() == OK
        assert inst.enter_init() == OK
        seen["initialisation"] = inst.reals(reals)
        assert inst.exit_init() <= WARNING, inst.errors()
        for k in range(5):
            assert inst.do_step(1e-3) <= WARNING, inst.errors()
        seen["stepping"] = inst.reals(reals)
        for when, values in seen.items():
            bad = {n: x for n, x in zip(reals, values) if not math.isfinite(x)}
            assert not bad, f"fmi2GetReal non-finite ({when}): {bad}"
    finally:
        inst.free()


def test_a_wrong_guid_is_quoted_in_plain_words(every_fmu):
    name = "edges-wrong-guid"
    wrong = "{00000000-0000-0000-0000-000000000000}"
    with pytest.raises(Exception):
        fh.Instance(every_fmu, name=name, guid=wrong)
    text = "\n".join(m for (_, _, m) in fh.LOGS.get(name))
    assert f'"{wrong}"' in text and every_fmu.md.guid in text, text
    assert_plain([text])


def test_the_vehicle_encodes_rigid_series_elements_as_their_finite_max(fmu_files):
    """ksy, bsy, ksx start at their max (1e30, rigid): the default vehicle. Ly6
    and Lx2 with them rigid are Ly1/Lx1 bit for bit, as with +inf before."""
    f = fmu_files("TwoAxleRailVehicle")
    for name in ("ksy", "bsy", "ksx"):
        v = f.vars[name]
        assert float(v.start) == float(v.max) == 1e30, (name, v.start, v.max)
    outs = [v.name for v in f.md.modelVariables if v.causality == "output"]

    def run(params):
        inst = fh.Instance(f)
        try:
            assert inst.initialize(params, inputs={"track1.y": 1e-3, "track2.y": -1e-3}) <= WARNING, inst.errors()
            for _ in range(50):
                assert inst.do_step(1e-3) == OK, inst.errors()
            return inst.reals(outs)
        finally:
            inst.free()

    default = run({})
    assert (run({"lateralLayout": 6, "longitudinalLayout": 2, "bsyp": 0.0}) == default).all()
    # Just below the bound the element is elastic: another model (a check that the bound is what is rigid).
    softer = run({"lateralLayout": 3, "ksy": 1e5})
    assert not (softer == default).all()


def test_critical_speed_is_finite_when_none_is_found(fmu_files):
    """A vehicle stable throughout the search (no conicity: no hunting, and
    the reference model finds no crossing up to 150 m/s either) reports the
    search's ceiling, criticalSpeed = 150 (stable up to at least 150 m/s), not
    +inf and not 0: `V < criticalSpeed` reads "stable"; the default vehicle
    its crossing, as the reference model finds it."""
    f = fmu_files("TwoAxleRailVehicle")
    assert rm.critical_speed({"lambda": 0.0}, dv=2.0) == math.inf
    for params, expected in (({"lambda": 0.0}, 150.0), ({}, rm.critical_speed({}))):
        inst = fh.Instance(f)
        try:
            assert inst.initialize(params) == OK, inst.errors()
            (v,) = inst.reals(["criticalSpeed"])
            assert v == pytest.approx(expected, rel=1e-6), (params, v)
            assert (inst.reals(["V"])[0] < v) == (params == {"lambda": 0.0} or 31.0 < expected)
        finally:
            inst.free()
