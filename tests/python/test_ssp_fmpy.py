"""`railsim system --algorithm jacobi` against fmpy.ssp.simulate_ssp on the same .ssp.

The system: a lag rising to 1 mm is the lateral track of two vehicle instances (one
TwoAxleRailVehicle.fmu, front and rear wheelsets), and a second lag filters car1's carbody
displacement. The SSD is schema-valid (fmpy validates it) and carries OMSimulator's
annotation, as the shipped systems do. Both masters must agree to 1e-12 relative.

fmpy.ssp's known quirks are accounted for by `ssp_helpers` (its parameter set is made
from the SSD's own bindings, Booleans included; its first step gets the sources' initial
outputs; its rows are labelled with the steps' start times). One more: a declared input
connector without a connection makes fmpy reuse another connection, so every declared input
here is connected. The track lag starts at y0 = 0.5 mm and car1 binds delayRearInputs =
false, so that both corrections matter: without them the comparison fails.

Every shipped system (target/ssp/*.ssp) is compared the same way, over its first 2 s.
"""

import math
import os
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp

from ssp_helpers import compare, fmpy_parameter_set, railsim_system, simulate_ssp_from_initial_outputs, ssd_document

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = Path(os.environ.get("RAILSIM_FMU", ROOT / "target/fmu/TwoAxleRailVehicle.fmu"))
LAG = Path(os.environ.get("RAILSIM_LAG_FMU", ROOT / "target/fmu/FirstOrderLag.fmu"))
RAILSIM = Path(os.environ.get("RAILSIM_BIN", ROOT / "target/debug/railsim"))

STEP, STOP = 2.0 ** -9, 0.5   # binary fractions: fmpy accumulates its time

# component -> (source, [(connector, kind)], {parameter: (ssv type, value)})
CAR_PORTS = [("track1.y", "input"), ("track2.y", "input"), ("carbody.y", "output"),
             ("carbody.ay", "output"), ("wheelset1.y", "output"), ("Tgamma", "output")]
COMPONENTS = {
    "track": ("resources/FirstOrderLag.fmu", [("y", "output")],
              {"u": ("Real", "0.001"), "T": ("Real", "0.2"), "y0": ("Real", "0.0005")}),
    "car1": ("resources/TwoAxleRailVehicle.fmu", CAR_PORTS,
             {"V": ("Real", "25"), "delayRearInputs": ("Boolean", "false")}),
    "car2": ("resources/TwoAxleRailVehicle.fmu", CAR_PORTS,
             {"lateralLayout": ("Integer", "2"), "delayRearInputs": ("Boolean", "true")}),
    "sensor": ("resources/FirstOrderLag.fmu", [("u", "input"), ("y", "output")],
               {"T": ("Real", "0.05"), "K": ("Real", "2")}),
}
CONNECTIONS = [("track", "y", "car1", "track1.y"), ("track", "y", "car1", "track2.y"),
               ("track", "y", "car2", "track1.y"), ("track", "y", "car2", "track2.y"),
               ("car1", "carbody.y", "sensor", "u")]


def parameter_set(params, prefix=""):
    body = "".join(f'<ssv:Parameter name="{prefix}{n}"><ssv:{t} value="{v}"/></ssv:Parameter>'
                   for n, (t, v) in params.items())
    return f'<ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>{body}</ssv:Parameters></ssv:ParameterSet>'


def system_structure() -> str:
    elements = []
    for name, (source, ports, params) in COMPONENTS.items():
        connectors = "".join(f'<ssd:Connector name="{c}" kind="{k}"><ssc:Real/></ssd:Connector>' for c, k in ports)
        if name == "car2":   # from an .ssv file in the archive
            binding = '<ssd:ParameterBinding source="resources/car2.ssv"/>'
        else:                # inline
            binding = f'<ssd:ParameterBinding><ssd:ParameterValues>{parameter_set(params)}</ssd:ParameterValues></ssd:ParameterBinding>'
        elements.append(f'<ssd:Component name="{name}" type="application/x-fmu-sharedlibrary" source="{source}">'
                        f'<ssd:Connectors>{connectors}</ssd:Connectors>'
                        f'<ssd:ParameterBindings>{binding}</ssd:ParameterBindings></ssd:Component>')
    oms = ('<ssd:Annotations><ssc:Annotation type="org.openmodelica"><oms:Annotations><oms:SimulationInformation>'
           f'<oms:FixedStepMaster description="oms-ma" stepSize="{STEP}" absoluteTolerance="1e-4" relativeTolerance="1e-4"/>'
           '</oms:SimulationInformation></oms:Annotations></ssc:Annotation></ssd:Annotations>')
    return ssd_document("TwoCars", elements, CONNECTIONS, STOP, oms)


@pytest.fixture(scope="module")
def ssp(tmp_path_factory) -> Path:
    for f in (VEHICLE, LAG, RAILSIM):
        if not f.is_file():
            pytest.fail(f"{f} does not exist (scripts/test builds it)", pytrace=False)
    path = tmp_path_factory.mktemp("ssp") / "TwoCars.ssp"
    car2 = '<?xml version="1.0" encoding="UTF-8"?>\n' + parameter_set(COMPONENTS["car2"][2]).replace(
        "<ssv:ParameterSet ", '<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" ', 1)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        z.writestr("SystemStructure.ssd", system_structure())
        z.writestr("resources/car2.ssv", car2)
        z.write(VEHICLE, "resources/TwoAxleRailVehicle.fmu")
        z.write(LAG, "resources/FirstOrderLag.fmu")
    return path


def test_railsim_jacobi_and_fmpy_ssp_agree(ssp, tmp_path):
    header, ours = railsim_system(RAILSIM, ssp, tmp_path / "out", "--algorithm", "jacobi")
    theirs = simulate_ssp_from_initial_outputs(ssp, stop_time=STOP, step_size=STEP, parameter_set=fmpy_parameter_set(ssp))
    assert len(theirs) == round(STOP / STEP)
    compare(header, ours, theirs, STEP)
    # The run did something: the track went from 0.5 mm most of the way to 1 mm, the cars moved.
    assert 0.9e-3 < ours[-1, header.index("track.y")] < 1e-3
    assert abs(ours[-1, header.index("car1.carbody.y")]) > 1e-5


def test_without_the_corrections_fmpy_differs(ssp, tmp_path):
    """The comparison is sensitive to the quirks it corrects: fmpy's own first step (inputs 0)
    and its own Boolean parsing ("false" taken as true) both change the results."""
    header, ours = railsim_system(RAILSIM, ssp, tmp_path / "out", "--algorithm", "jacobi")
    raw_first_step = simulate_ssp(str(ssp), stop_time=STOP, step_size=STEP, parameter_set=fmpy_parameter_set(ssp))
    with pytest.raises(AssertionError):
        compare(header, ours, raw_first_step, STEP)
    naive = read_ssv_from_bindings(ssp)
    raw_booleans = simulate_ssp_from_initial_outputs(ssp, stop_time=STOP, step_size=STEP, parameter_set=naive)
    with pytest.raises(AssertionError, match="car1"):
        compare(header, ours, raw_booleans, STEP)


def read_ssv_from_bindings(ssp: Path):
    """The bindings as one set, Boolean values left as fmpy reads them (strings)."""
    merged = fmpy_parameter_set(ssp)
    for p in merged.parameters:
        if p.type == "Boolean":
            p.value = "true" if p.value else "false"
    return merged


def test_the_bindings_reach_the_fmus(ssp, tmp_path):
    """car1 runs at V = 25 m/s and car2 on Ly2 (from its .ssv), so their responses differ;
    the sensor (T = 0.05 s, K = 2, bound inline) follows the lag's exact recurrence on
    car1's carbody displacement held over each step (Jacobi: its value at the step's start)."""
    header, ours = railsim_system(RAILSIM, ssp, tmp_path / "out", "--algorithm", "jacobi")
    c1, c2 = ours[:, header.index("car1.carbody.ay")], ours[:, header.index("car2.carbody.ay")]
    assert np.max(np.abs(c1 - c2)) > 1e-3 * np.max(np.abs(c1))
    u, y = ours[:, header.index("car1.carbody.y")], ours[:, header.index("sensor.y")]
    decay = math.exp(-STEP / 0.05)
    expected = [0.0]
    for k in range(len(u) - 1):
        expected.append(2 * u[k] + (expected[-1] - 2 * u[k]) * decay)
    np.testing.assert_allclose(y, expected, rtol=1e-12, atol=1e-12 * np.max(np.abs(y)))
    assert np.max(np.abs(y)) > 1e-5


SHIPPED = sorted((ROOT / "target/ssp").glob("*.ssp"))


@pytest.mark.parametrize("shipped", SHIPPED, ids=[p.stem for p in SHIPPED])
def test_shipped_systems_agree_with_fmpy_ssp(shipped, tmp_path):
    """railsim --algorithm jacobi and fmpy.ssp on each shipped system, over its first 2 s
    at its own step."""
    step = default_step(shipped)
    stop = min(2.0, 200 * step)
    header, ours = railsim_system(RAILSIM, shipped, tmp_path / "out", "--algorithm", "jacobi", "--stop", repr(stop))
    theirs = simulate_ssp_from_initial_outputs(shipped, stop_time=stop, step_size=step, parameter_set=fmpy_parameter_set(shipped))
    compare(header, ours, theirs, step)


def default_step(ssp: Path) -> float:
    """The step of the SSD's OMSimulator annotation (which the shipped systems carry)."""
    import xml.etree.ElementTree as ET
    with zipfile.ZipFile(ssp) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    for e in root.iter():
        if e.tag.endswith("}FixedStepMaster") and "stepSize" in e.attrib:
            return float(e.attrib["stepSize"])
    raise AssertionError(f"{ssp}: no oms:FixedStepMaster stepSize")
