"""Running an .ssp through railsim and through fmpy.ssp so that their results compare.

fmpy.ssp.simulate_ssp (fmpy 0.3.32) differs from railsim's Jacobi master in ways that have
nothing to do with the numbers, and these helpers take them out of the comparison:
- it ignores the SSD's parameter bindings: `fmpy_parameter_set` turns them into the one
  parameter set fmpy applies (root-system bindings after the components', as the standard
  orders them), with Boolean values as 0.0/1.0 (fmpy sets a Boolean with `value != 0.0`, so
  the string "false" would become true);
- its connectors start at 0.0, so on the first step every connected input is 0 whatever its
  source's initial output: `simulate_ssp_from_initial_outputs` gives the first step the
  sources' initial outputs, each input set from its source until they agree (one sweep per
  component, so that outputs feeding through from inputs are up to date), as railsim does
  in Initialization Mode;
- it labels a step's results with the step's START time and has no t = 0 row: its row i is
  railsim's row i + 1 (`compare`);
- it cannot set String parameters (TrackLine's `track`): `simulate_ssp_from_initial_outputs`
  sets them with fmi2SetString.
"""

import csv
import subprocess
from pathlib import Path

import numpy as np
import fmpy.ssp.simulation as fmpy_sim
from fmpy.ssp.ssd import ParameterSet, read_ssd, get_connections


NS = ('xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
      'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
      'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
      'xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"')


def ssd_document(name: str, elements: list[str], links, stop: float, annotations: str = "") -> str:
    """A SystemStructure.ssd of `elements` (ssd:Component texts) joined by
    `links` (start element, connector, end element, connector), stopping at `stop`."""
    connections = "".join(f'<ssd:Connection startElement="{a}" startConnector="{b}" endElement="{c}" endConnector="{d}"/>'
                          for a, b, c, d in links)
    return (f'<?xml version="1.0" encoding="UTF-8"?>\n<ssd:SystemStructureDescription {NS} version="1.0" name="{name}">'
            f'<ssd:System name="{name}"><ssd:Elements>{"".join(elements)}</ssd:Elements>'
            f'<ssd:Connections>{connections}</ssd:Connections>{annotations}</ssd:System>'
            f'<ssd:DefaultExperiment startTime="0" stopTime="{stop}"/></ssd:SystemStructureDescription>\n')


def railsim_system(railsim: Path, ssp: Path, out: Path, *args: str):
    """`railsim system` on `ssp`: the CSV header and rows."""
    r = subprocess.run([str(railsim), "system", str(ssp), "--out", str(out), "--no-plots", *args],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    (csv_file,) = [p for p in out.glob("*.csv")]
    with open(csv_file) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array(rows[1:], dtype=float)


def fmpy_parameter_set(ssp: Path) -> ParameterSet:
    """The SSD's bindings as one set with `<component>.<variable>` names."""
    ssd = read_ssd(str(ssp))
    merged = ParameterSet(name="bindings")

    def add(binding, prefix):
        for values in binding.parameterValues:
            for p in values.parameters:
                if p.type == "Boolean":
                    p.value = 1.0 if p.value.strip() in ("true", "1") else 0.0
                p.name = prefix + (binding.prefix or "") + p.name
                merged.parameters.append(p)

    for element in ssd.system.elements:
        for binding in getattr(element, "parameterBindings", []):
            add(binding, element.name + ".")
    for binding in ssd.system.parameterBindings:
        add(binding, "")
    return merged


def simulate_ssp_from_initial_outputs(ssp: Path, **kwargs):
    """fmpy.ssp.simulate_ssp, its first step given the sources' initial outputs."""
    ssd = read_ssd(str(ssp))
    fmpy_sim.add_path(ssd.system)
    # input path -> (source component, source connector), top level
    sources = {end.path: (start.parent.name, start.name) for start, end in get_connections(ssd.system)}
    components, initial, started = {}, None, set()
    original_instantiate, original_do_step = fmpy_sim.instantiate_fmu, fmpy_sim.do_step

    def instantiate(component, *args, **kw):
        original_instantiate(component, *args, **kw)
        components[component.name] = component

    def do_step(component, time, step_size):
        nonlocal initial
        if initial is None:   # before any component has stepped
            initial = {}
            for _ in components:
                for c in components.values():
                    for connector in c.connectors:
                        if connector.kind == "input" and connector.path in sources:
                            src, port = sources[connector.path]
                            initial[connector.path] = fmpy_sim.get_value(components[src], port)
                            fmpy_sim.set_value(c, connector.name, initial[connector.path])
        if component.name not in started:
            started.add(component.name)
            for connector in component.connectors:
                if connector.path in initial:
                    connector.value = initial[connector.path]
        original_do_step(component, time, step_size)

    original_set_value = fmpy_sim.set_value

    def set_value(component, name, value):
        variable = component.variables[name]
        if variable.type == "String":
            component.fmu.setString([variable.valueReference], [str(value)])
        else:
            original_set_value(component, name, value)

    fmpy_sim.instantiate_fmu, fmpy_sim.do_step, fmpy_sim.set_value = instantiate, do_step, set_value
    try:
        return fmpy_sim.simulate_ssp(str(ssp), **kwargs)
    finally:
        fmpy_sim.instantiate_fmu, fmpy_sim.do_step, fmpy_sim.set_value = original_instantiate, original_do_step, original_set_value


def compare(header, ours, theirs, step, rtol=1e-12):
    """Every fmpy column against railsim's, row i against row i + 1; returns the worst
    relative difference (relative to each column's largest magnitude)."""
    n = len(theirs)
    assert ours.shape[0] == n + 1, (ours.shape, n)
    np.testing.assert_allclose(ours[1:, 0], theirs["time"] + step, rtol=0, atol=1e-12 * max(1.0, ours[-1, 0]))
    names = [c for c in theirs.dtype.names if c != "time"]
    assert sorted(names) == sorted(header[1:]), (names, header)
    worst = 0.0
    for name in names:
        a, b = ours[1:, header.index(name)], theirs[name].astype(float)
        scale = max(float(np.max(np.abs(b))), 1e-300)
        diff = float(np.max(np.abs(a - b))) / scale
        assert diff <= rtol, f"{name}: relative difference {diff:.3g}"
        worst = max(worst, diff)
    return worst
