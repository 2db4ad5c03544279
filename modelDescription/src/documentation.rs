//! The model's part of `documentation/index.html`; the export shell adds the
//! variable list generated from the table.

const BODY: &str = r#"
<h2>The model</h2>
<p>The two-axle, six-degree-of-freedom lateral vehicle of the paper "Using an
Inerter-Based Suspension to Improve Both Passenger Comfort and Track Wear in Railway Vehicles", as resolved in the project's model specification (with the source, not in this FMU). Coordinates
<code>q = [y1, &psi;1, y2, &psi;2, yv, &psi;v]</code>: lateral displacement and yaw of wheelset 1 (front),
wheelset 2 (rear) and the carbody. Each wheelset has two axleboxes, each with a lateral network
(<code>lateralLayout</code> Ly1&ndash;Ly6) and a longitudinal network on the yaw deflection
(<code>longitudinalLayout</code> 1: Kx || csx, 2: Hall-Bush Kx || (ksx&ndash;csx)).</p>
<table>
<tr><th>layout</th><th>admittance per axlebox</th></tr>
<tr><td>Ly1</td><td>Ky/s + csy</td></tr>
<tr><td>Ly2</td><td>Ky/s + csy + bsyp s</td></tr>
<tr><td>Ly3</td><td>Ky/s + (s/ksy + 1/csy)<sup>-1</sup></td></tr>
<tr><td>Ly4</td><td>Ly3 + bsyp s</td></tr>
<tr><td>Ly5</td><td>Ky/s + (s/ksy + 1/csy + 1/(bsy s))<sup>-1</sup></td></tr>
<tr><td>Ly6</td><td>Ly5 + bsyp s</td></tr>
</table>
<p>Series elements <code>ksy</code>, <code>bsy</code>, <code>ksx</code> are rigid at <code>1e30</code> (their
<code>max</code> and start value, the default): the network is then built without them, so Ly3 with ksy = 1e30 is
exactly Ly1, Ly5 with bsy = 1e30 exactly Ly3, Lx2 with ksx = 1e30 exactly Lx1. Rigid is a finite number, not
<code>INF</code>, because importers refuse non-finite values (OMSimulator logs "getReal returned &plusmn;inf"); 1e30 is
far beyond any real suspension, and every value below it is an elastic element. A zero element in a series branch
opens it (0 is no "rigid": a zero series stiffness disconnects). <code>criticalSpeed</code> is the search's ceiling, 150 m/s, when the
vehicle is stable throughout the search (stable up to at least 150 m/s; finite for the same reason), so
<code>V &lt; criticalSpeed</code> reads "stable" for every speed searched.
With default values every layout is the default vehicle (Ly1, Lx1, Table 1).</p>
<p>Contact: linear Kalker creep with <code>f11 = E C11 ab</code>, <code>f22 = E C22 ab</code>,
<code>f23 = E C23 ab<sup>3/2</sup></code>, <code>ab = [1.5 (1 - nu<sup>2</sup>) N r0 / E]<sup>2/3</sup></code>,
all scaled by <code>creepFactor</code>; contact angle parameter <code>epsilon = Ac (lambda - lambda0)</code>
and contact-angle stiffness <code>G = (2 epsilon / lwy)(N - f23 / r0)</code>.</p>

<h2>Conventions and signs</h2>
<ul>
<li>All values are SI. <code>+y</code> points to the <b>outside</b> of a curve of positive curvature;
yaw is positive when it turns the nose toward <code>+y</code>. The <b>left</b> wheel is on the +y side
(the outer rail for positive curvature).</li>
<li>Inputs per wheelset: lateral track displacement, curvature 1/R, cant angle. The rear wheelset sees
the front's track <code>Td = 2 lwx / V</code> later: either the master delays <code>track1.*</code> into
<code>track2.*</code>, or set <code>delayRearInputs = true</code> and the FMU does it (the history is part
of the FMU state; before the start the track is taken as it was at the start). The <code>track2.*</code>
inputs are then ignored: leave them unconnected. fmpy's <code>simulate_fmu</code> warns about them
("missing input track2.y" and the like) when its input signal has no such columns; the warning is harmless.</li>
<li>Creep forces are those of the rail on the wheel: <code>Fx = f11 vx</code>, <code>Fy = -(f22 vy + f23 vz)</code>;
<code>Tgamma = f11 vx<sup>2</sup> + vy (f22 vy + f23 vz)</code>. The right wheel has <code>-vx</code>.</li>
<li>The gravitational (contact-angle) stiffness term <code>+G (y - yt)</code> keeps the paper's sign, which is
destabilising; physically it restores. Flip the sign of <code>Ac</code> to get the restoring form.</li>
<li>Curvature acts on the yaw equations only through the static <code>Kx</code> (the paper's B_c), the body-chord
offset is neglected, and the track displacement acts through the wheel&ndash;rail displacement in every contact term.</li>
</ul>

<h2>Ports for co-simulation</h2>
<p>Inputs for actuators, couplers and other FMUs, all 0 by default (the vehicle is then exactly the paper's, bit for bit),
exact under zero- and first-order hold like the track inputs (<code>fmi2SetRealInputDerivatives</code> works for them too)
and never delayed by <code>delayRearInputs</code>. With <code>s1 = +1</code>, <code>s2 = -1</code> and
<code>Lc = carbodyHalfLength</code>:</p>
<table>
<tr><th>input</th><th>acts</th></tr>
<tr><td><code>actuator1.force</code>, <code>actuator2.force</code> [N]</td><td>lateral actuator <code>i</code> in parallel with wheelset
<code>i</code>'s lateral suspension: <code>+F</code> on wheelset <code>i</code> (in +y), <code>-F</code> on the carbody at <code>x = si lwx</code></td></tr>
<tr><td><code>actuator1.torque</code>, <code>actuator2.torque</code> [N.m]</td><td>yaw actuator between wheelset <code>i</code> and the carbody:
<code>+T</code> on the wheelset (positive yaw), <code>-T</code> on the carbody</td></tr>
<tr><td><code>carbody.front.force</code>, <code>carbody.rear.force</code> [N]</td><td>lateral force (+y) on the carbody at <code>x = +Lc</code> and <code>x = -Lc</code> (couplers)</td></tr>
<tr><td><code>carbody.force</code> [N], <code>carbody.moment</code> [N.m]</td><td>lateral force (+y) and yaw moment (positive toward +y) at the carbody centre (wind)</td></tr>
</table>
<pre>
mw y1''  += Fa1            Iw psi1'' += Ta1        (wheelset 2 likewise)
mv yv''  += -Fa1 - Fa2 + Ff + Fr + Fe
Iv psiv'' += -lwx Fa1 + lwx Fa2 - Ta1 - Ta2 + Lc (Ff - Fr) + Me
</pre>
<p>Outputs for controllers and couplers: <code>suspension<i>i</i>.deflection = yv + si lwx psiv - yi</code> (carbody relative to
wheelset) and its rate; <code>carbody.front.y = yv + Lc psiv</code>, <code>carbody.rear.y = yv - Lc psiv</code> and their velocities.
The force inputs act on the accelerations at once: <code>carbody.ay</code> (and, with a parallel inerter <code>bsyp</code>, the
suspension forces) depend on them directly, as ModelStructure lists. <code>wheelset<i>i</i>.suspensionForce</code> is the passive
network's force only, without the actuator's.</p>

<h2>Numerics</h2>
<p>The model is linear: <code>dx/dt = A x + B u</code> with 12 to 18 states (by layout). Each <code>fmi2DoStep</code> advances it
<b>exactly</b> with the matrix exponential: inputs held over the step (zero-order hold), or linear when the master
gives first derivatives with <code>fmi2SetRealInputDerivatives</code> (first-order hold; the derivatives apply to the next
step only). Results do not depend on how an interval is split into steps. <code>carbody.ayRms</code> integrates
<code>ay<sup>2</sup></code> exactly over every step (Van Loan). At <code>fmi2ExitInitializationMode</code> an unstable vehicle
(largest real eigenvalue &gt; 0) is reported as a warning with the critical speed; it simulates on.
A step whose states or outputs would leave the finite numbers (an unstable vehicle over a long step) is refused with
<code>fmi2Error</code> and changes nothing, and so is a step of more than 2<sup>100</sup> times the vehicle's fastest
time scale (the default vehicle: longer than about 1.5e27 s), which no exact step can span.</p>

<h2>Co-Simulation or Model Exchange</h2>
<p>The FMU has both interfaces, with the same model identifier. <b>Co-Simulation</b> steps exactly (above), can delay the
rear inputs itself and is the choice for a master that only exchanges values at communication points. In
<b>Model Exchange</b> the master's solver integrates <code>dx/dt = A x + B u</code>, event-free (no event indicators, no time
events), which Simulink's FMU Import block, Dymola and OpenModelica prefer when the vehicle is part of a larger continuous
system. Its 19 continuous states <code>state.*</code> are the full set of every layout: <code>y1 psi1 y2 psi2 yv psiv</code>,
their rates <code>dy1 &hellip; dpsiv</code>, the series-branch states <code>lateral1.F lateral1.w lateral2.F lateral2.w yaw1.F yaw2.F</code>
and <code>ayIntegral</code> (the integral of <code>carbody.ay<sup>2</sup></code>; <code>carbody.ayRms = sqrt(ayIntegral / t)</code>). A branch
state the layout does not have (the default vehicle has none) stays 0 with derivative 0; what a solver sets there is ignored.
The states start at rest at <code>fmi2ExitInitializationMode</code>.
In Model Exchange the rear wheelset's delay is the master's: <code>delayRearInputs = true</code> is refused; connect
<code>track2.*</code> to <code>track1.*</code> delayed by <code>Td = 2 lwx / V</code> (0.2903 s at the default 31 m/s and
<code>lwx</code> = 4.5 m).</p>
<p>Directional derivatives (<code>fmi2GetDirectionalDerivative</code>) are exact, from the model's matrices: of the state
derivatives and the outputs with respect to the states and inputs (Model Exchange), and of the outputs with respect to the
inputs (Co-Simulation). The wear numbers are quadratic, so theirs depend on the point; that of <code>carbody.ayRms</code>
with respect to <code>state.ayIntegral</code> is read as 0 while the integral is 0.</p>
<p><b>fmpy</b>: <code>simulate_fmu(fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-8, input=signal)</code>
with <code>signal</code> holding <code>track1.*</code> and the delayed <code>track2.*</code> columns. fmpy applies the inputs at its
output points only (held in between): give the signal at those points, or as steps (each time twice) so that CVode
restarts at each; for exact results with ramps use Co-Simulation with input derivatives.
<b>Simulink</b> (FMU Import block): Co-Simulation with <code>delayRearInputs = true</code> needs only <code>track1.*</code>;
for Model Exchange feed <code>track2.*</code> through a Transport Delay block of <code>Td</code> from the <code>track1.*</code> signals.</p>
<p>Stability: the default vehicle is stable up to its critical speed, 51.07 m/s (<code>criticalSpeed</code>); a vehicle stable
throughout the search reads 150 m/s, the search's ceiling.</p>

<h2>The FMI 3.0 edition</h2>
<p>The same model and variable table are also packaged as an FMI 3.0 FMU (<code>scripts/build-fmu</code> builds both editions):
Co-Simulation and Model Exchange, the same variable names, units, value references and start values, Real as
<code>Float64</code>, Integer as <code>Int32</code>, Boolean as <code>Boolean</code>, and the independent variable <code>time</code> at the
value reference after the table's last. Its instantiation token is this GUID: an FMU state serialised by one edition
restores in the other. Its Co-Simulation results equal the FMI 2.0 edition's bit for bit for the same steps and inputs.
The function names on this page are FMI 2.0's; the FMI 3.0 edition has their <code>fmi3</code> counterparts, with these differences:
FMI 3.0 has no input derivatives, so each <code>fmi3DoStep</code> holds the inputs over the step (ZOH); first-order hold
(FOH, <code>fmi2SetRealInputDerivatives</code>) is the FMI 2.0 edition's; in FMI 3.0 ramps need smaller steps, or Model Exchange.
It has no Event Mode in Co-Simulation (<code>hasEventMode = false</code>: instantiate with <code>eventModeUsed = false</code>; a
Co-Simulation instance is in Step Mode after <code>fmi3ExitInitializationMode</code>), no clocks and no Configuration Mode.
Directional and adjoint derivatives (<code>fmi3GetDirectionalDerivative</code>, <code>fmi3GetAdjointDerivative</code>) are exact,
the adjoint the transposed product of the same matrices. The rear delay is as above: the FMU's in Co-Simulation, the
master's in Model Exchange.</p>
<p><b>fmpy</b> (0.3.32) reads either edition: <code>simulate_fmu(fmi3_fmu, input=signal)</code> for Co-Simulation,
<code>simulate_fmu(fmi3_fmu, fmi_type="ModelExchange", solver="CVode", relative_tolerance=1e-8, input=signal)</code> for Model
Exchange; step by step with <code>fmpy.fmi3.FMU3Slave</code>: <code>instantiate()</code>,
<code>enterInitializationMode(startTime=0.0)</code>, <code>setFloat64(vrs, values)</code>, <code>exitInitializationMode()</code>, then
<code>doStep(t, h)</code> and <code>getFloat64(vrs)</code> per step.</p>

<h2>Known deviations from the paper</h2>
<ul>
<li>The paper's misprints are resolved as in the project's model specification: the yaw creep damping is negative (A2), the rear strut's body-yaw
coupling is <code>-2 s L lwx &psi;v</code>, Eq. 6 reads <code>y_w2</code> and <code>mv V<sup>2</sup>/2</code>, the curving moment is
<code>2 (f11 lwy<sup>2</sup> &plusmn; Kx lwx lx<sup>2</sup>)/R</code>, the contact-angle term is <code>(2 epsilon/lwy)(N - f23/r0)</code> with
<code>f23</code> from <code>ab<sup>3/2</sup></code>, the track input terms divide by <code>Iw</code> in the yaw rows, and the series inerter of Ly5/Ly6 is <code>bsy</code>.</li>
<li>J5 (Eq. 19) is computed as an RMS (with 1/T), as the paper's values are.</li>
<li>The paper's Track110/Track160 records are not public: the harness synthesises stand-ins from published spectra.</li>
</ul>

<h2>Citation</h2>
<p>Cite the paper above for the model and this FMU (<code>TwoAxleRailVehicle</code>, generated by model-description
VERSION) for the implementation.</p>
"#;

/// The model's own part of the page (the export shell adds the variable list).
pub fn body() -> String {
    BODY.replace("VERSION", env!("CARGO_PKG_VERSION"))
}
