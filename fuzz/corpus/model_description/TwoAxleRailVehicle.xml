<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="TwoAxleRailVehicle" guid="{8474b771-5cf4-9391-e6fa-2ae4a52d2704}" description="Two-axle, six-degree-of-freedom lateral railway vehicle with inerter-based primary suspensions (Ly1-Ly6, Lx1/Lx2 Hall-Bush), linear Kalker creep, wear number T-gamma and running RMS carbody acceleration" version="0.1.0" generationTool="fmi2-export 0.1.0" license="MIT OR Apache-2.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="TwoAxleRailVehicle" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="TwoAxleRailVehicle" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N/s">
      <BaseUnit kg="1" m="1" s="-3"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="km/h" factor="3.6"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m2/s3">
      <BaseUnit m="2" s="-3"/>
    </Unit>
    <Unit name="m2/s4">
      <BaseUnit m="2" s="-4"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusWarning" description="Warnings: suspicious values, unstable models"/>
    <Category name="logStatusError" description="Errors: refused calls, bad values, illegal call sequences"/>
    <Category name="logCalls" description="Every FMI function call with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="30.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="track1.y" valueReference="0" description="Lateral track displacement under wheelset 1 (front)" causality="input" variability="continuous">
      <Real start="0.0" unit="m"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="track1.curvature" valueReference="1" description="Track curvature 1/R, positive with +y to the outside of the curve under wheelset 1 (front)" causality="input" variability="continuous">
      <Real start="0.0" unit="1/m"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="track1.cant" valueReference="2" description="Track cant angle under wheelset 1 (front)" causality="input" variability="continuous">
      <Real start="0.0" unit="rad"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="track2.y" valueReference="3" description="Lateral track displacement under wheelset 2 (rear); ignored when delayRearInputs" causality="input" variability="continuous">
      <Real start="0.0" unit="m"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="track2.curvature" valueReference="4" description="Track curvature 1/R, positive with +y to the outside of the curve under wheelset 2 (rear); ignored when delayRearInputs" causality="input" variability="continuous">
      <Real start="0.0" unit="1/m"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="track2.cant" valueReference="5" description="Track cant angle under wheelset 2 (rear); ignored when delayRearInputs" causality="input" variability="continuous">
      <Real start="0.0" unit="rad"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="lateralLayout" valueReference="6" description="Lateral primary suspension layout Ly1..Ly6" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="1" max="6"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="longitudinalLayout" valueReference="7" description="Longitudinal primary suspension layout: 1 = Kx || csx, 2 = Hall-Bush Kx || (ksx - csx)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1" min="1" max="2"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="V" valueReference="8" description="Vehicle forward speed" causality="parameter" variability="fixed" initial="exact">
      <Real start="31.0" unit="m/s" displayUnit="km/h" min="0.1"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="Ky" valueReference="9" description="Static lateral stiffness per axlebox" causality="parameter" variability="fixed" initial="exact">
      <Real start="255500.0" unit="N/m" min="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="csy" valueReference="10" description="Lateral damping per axlebox" causality="parameter" variability="fixed" initial="exact">
      <Real start="15100.0" unit="N.s/m" min="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="ksy" valueReference="11" description="Lateral series spring per axlebox (Ly3-Ly6; 1e30 = rigid)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e30" unit="N/m" min="0.0" max="1e30"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="bsy" valueReference="12" description="Lateral series inerter per axlebox (Ly5, Ly6; 1e30 = rigid)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e30" unit="kg" min="0.0" max="1e30"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="bsyp" valueReference="13" description="Lateral parallel inerter per axlebox (Ly2, Ly4, Ly6)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0" unit="kg" min="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="Kx" valueReference="14" description="Static longitudinal (yaw) stiffness per axlebox" causality="parameter" variability="fixed" initial="exact">
      <Real start="1000000.0" unit="N/m" min="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="csx" valueReference="15" description="Longitudinal damping per axlebox" causality="parameter" variability="fixed" initial="exact">
      <Real start="4000.0" unit="N.s/m" min="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="ksx" valueReference="16" description="Hall-Bush dynamic stiffness per axlebox (Lx2; 1e30 = rigid)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1e30" unit="N/m" min="0.0" max="1e30"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="mw" valueReference="17" description="Wheelset mass" causality="parameter" variability="fixed" initial="exact">
      <Real start="1250.0" unit="kg" min="1.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="Iw" valueReference="18" description="Wheelset yaw inertia" causality="parameter" variability="fixed" initial="exact">
      <Real start="700.0" unit="kg.m2" min="1.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="mv" valueReference="19" description="Carbody mass" causality="parameter" variability="fixed" initial="exact">
      <Real start="30000.0" unit="kg" min="1.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="Iv" valueReference="20" description="Carbody yaw inertia" causality="parameter" variability="fixed" initial="exact">
      <Real start="558000.0" unit="kg.m2" min="1.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="lx" valueReference="21" description="Semi-lateral spacing of the longitudinal suspension connections" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0" unit="m" min="0.001"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="lwx" valueReference="22" description="Half the wheelset spacing" causality="parameter" variability="fixed" initial="exact">
      <Real start="4.5" unit="m" min="0.001"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="lwy" valueReference="23" description="Half the gauge" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.7" unit="m" min="0.001"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="r0" valueReference="24" description="Nominal wheel rolling radius" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.45" unit="m" min="0.001"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="lambda" valueReference="25" description="Wheel conicity" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.2" unit="1" min="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="lambda0" valueReference="26" description="Base cone profile angle" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05" unit="1" min="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="N" valueReference="27" description="Nominal normal force per contact patch" causality="parameter" variability="fixed" initial="exact">
      <Real start="79710.0" unit="N" min="1.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="E" valueReference="28" description="Young's modulus of steel" causality="parameter" variability="fixed" initial="exact">
      <Real start="200000000000.0" unit="Pa" min="1000000.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="nu" valueReference="29" description="Poisson's ratio of steel" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.3" unit="1" min="0.0" max="0.5"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="Ac" valueReference="30" description="Contact angle constant (epsilon = Ac (lambda - lambda0)); its sign sets the sign of the gravitational stiffness" causality="parameter" variability="fixed" initial="exact">
      <Real start="50.7" unit="1"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="C11" valueReference="31" description="Longitudinal Kalker coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.65" unit="1" min="0.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="C22" valueReference="32" description="Lateral Kalker coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.43" unit="1" min="0.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="C23" valueReference="33" description="Spin Kalker coefficient" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.579" unit="1" min="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="g" valueReference="34" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real start="9.81" unit="m/s2" min="0.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="creepFactor" valueReference="35" description="Scale of f11, f22, f23 (1 = full creep, 0.5 = the paper's half creep)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0" unit="1" min="0.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="delayRearInputs" valueReference="36" description="When true the FMU forms the rear inputs from track1.* delayed by Td = 2 lwx / V and ignores track2.*" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="f11" valueReference="37" description="Longitudinal creep coefficient E C11 ab (times creepFactor)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="f22" valueReference="38" description="Lateral creep coefficient E C22 ab (times creepFactor)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="f23" valueReference="39" description="Spin creep coefficient E C23 ab^1.5 (times creepFactor)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="epsilon" valueReference="40" description="Contact angle parameter Ac (lambda - lambda0)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="Td" valueReference="41" description="Front-to-rear transport delay 2 lwx / V" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="maxRealEigenvalue" valueReference="42" description="Largest real part of the eigenvalues at V (&gt; 0: unstable)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="1/s"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="criticalSpeed" valueReference="43" description="Lowest speed in [0.5, 150] m/s at which the vehicle is unstable; 150 if none (stable up to at least 150 m/s); 0.5 if unstable throughout" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="wheelset1.y" valueReference="44" description="Lateral displacement of the wheelset 1 (front)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="wheelset1.yaw" valueReference="45" description="Yaw angle of the wheelset 1 (front)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="wheelset1.vy" valueReference="46" description="Lateral velocity of the wheelset 1 (front)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="wheelset1.yawRate" valueReference="47" description="Yaw rate of the wheelset 1 (front)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="wheelset2.y" valueReference="48" description="Lateral displacement of the wheelset 2 (rear)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="wheelset2.yaw" valueReference="49" description="Yaw angle of the wheelset 2 (rear)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="wheelset2.vy" valueReference="50" description="Lateral velocity of the wheelset 2 (rear)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="wheelset2.yawRate" valueReference="51" description="Yaw rate of the wheelset 2 (rear)" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="carbody.y" valueReference="52" description="Lateral displacement of the carbody" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="carbody.yaw" valueReference="53" description="Yaw angle of the carbody" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="carbody.vy" valueReference="54" description="Lateral velocity of the carbody" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="carbody.yawRate" valueReference="55" description="Yaw rate of the carbody" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="carbody.ay" valueReference="56" description="Lateral acceleration of the carbody at its centre" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="carbody.ayRms" valueReference="57" description="Running RMS of carbody.ay since the start, sqrt(integral of ay^2 dt / t), integrated exactly" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="wheelset1.left.creepX" valueReference="58" description="Longitudinal creepage of the left (+y, outer-rail) wheel of wheelset 1" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="wheelset1.left.creepY" valueReference="59" description="Lateral creepage of the left (+y, outer-rail) wheel of wheelset 1" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="wheelset1.left.creepSpin" valueReference="60" description="Spin creepage of the left (+y, outer-rail) wheel of wheelset 1" causality="output" variability="continuous">
      <Real unit="1/m"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="wheelset1.left.Fx" valueReference="61" description="Longitudinal creep force of the rail on the left (+y, outer-rail) wheel of wheelset 1" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="wheelset1.left.Fy" valueReference="62" description="Lateral creep force of the rail on the left (+y, outer-rail) wheel of wheelset 1" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="wheelset1.left.Tgamma" valueReference="63" description="Wear number T-gamma of the left (+y, outer-rail) wheel of wheelset 1" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="wheelset1.right.creepX" valueReference="64" description="Longitudinal creepage of the right wheel of wheelset 1" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="wheelset1.right.creepY" valueReference="65" description="Lateral creepage of the right wheel of wheelset 1" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="wheelset1.right.creepSpin" valueReference="66" description="Spin creepage of the right wheel of wheelset 1" causality="output" variability="continuous">
      <Real unit="1/m"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="wheelset1.right.Fx" valueReference="67" description="Longitudinal creep force of the rail on the right wheel of wheelset 1" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="wheelset1.right.Fy" valueReference="68" description="Lateral creep force of the rail on the right wheel of wheelset 1" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="wheelset1.right.Tgamma" valueReference="69" description="Wear number T-gamma of the right wheel of wheelset 1" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="wheelset2.left.creepX" valueReference="70" description="Longitudinal creepage of the left (+y, outer-rail) wheel of wheelset 2" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="wheelset2.left.creepY" valueReference="71" description="Lateral creepage of the left (+y, outer-rail) wheel of wheelset 2" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="wheelset2.left.creepSpin" valueReference="72" description="Spin creepage of the left (+y, outer-rail) wheel of wheelset 2" causality="output" variability="continuous">
      <Real unit="1/m"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="wheelset2.left.Fx" valueReference="73" description="Longitudinal creep force of the rail on the left (+y, outer-rail) wheel of wheelset 2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="wheelset2.left.Fy" valueReference="74" description="Lateral creep force of the rail on the left (+y, outer-rail) wheel of wheelset 2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="wheelset2.left.Tgamma" valueReference="75" description="Wear number T-gamma of the left (+y, outer-rail) wheel of wheelset 2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="wheelset2.right.creepX" valueReference="76" description="Longitudinal creepage of the right wheel of wheelset 2" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="wheelset2.right.creepY" valueReference="77" description="Lateral creepage of the right wheel of wheelset 2" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="wheelset2.right.creepSpin" valueReference="78" description="Spin creepage of the right wheel of wheelset 2" causality="output" variability="continuous">
      <Real unit="1/m"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="wheelset2.right.Fx" valueReference="79" description="Longitudinal creep force of the rail on the right wheel of wheelset 2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="wheelset2.right.Fy" valueReference="80" description="Lateral creep force of the rail on the right wheel of wheelset 2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="wheelset2.right.Tgamma" valueReference="81" description="Wear number T-gamma of the right wheel of wheelset 2" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="Tgamma" valueReference="82" description="Mean wear number T-gamma of the four wheels" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="wheelset1.suspensionForce" valueReference="83" description="Total lateral force of the two lateral suspension networks on wheelset 1 (+y)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="wheelset1.suspensionMoment" valueReference="84" description="Total yaw moment of the two longitudinal suspension networks on wheelset 1, incl. the curving pre-deflection of Kx" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="wheelset2.suspensionForce" valueReference="85" description="Total lateral force of the two lateral suspension networks on wheelset 2 (+y)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="wheelset2.suspensionMoment" valueReference="86" description="Total yaw moment of the two longitudinal suspension networks on wheelset 2, incl. the curving pre-deflection of Kx" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="actuator1.force" valueReference="87" description="Lateral actuator 1, in parallel with wheelset 1's lateral suspension: +force on wheelset 1 (+y), -force on the carbody at x = +lwx" causality="input" variability="continuous">
      <Real start="0.0" unit="N"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="actuator2.force" valueReference="88" description="Lateral actuator 2, in parallel with wheelset 2's lateral suspension: +force on wheelset 2 (+y), -force on the carbody at x = -lwx" causality="input" variability="continuous">
      <Real start="0.0" unit="N"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="actuator1.torque" valueReference="89" description="Yaw actuator 1 between wheelset 1 and the carbody: +torque on wheelset 1 (positive yaw), -torque on the carbody" causality="input" variability="continuous">
      <Real start="0.0" unit="N.m"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="actuator2.torque" valueReference="90" description="Yaw actuator 2 between wheelset 2 and the carbody: +torque on wheelset 2 (positive yaw), -torque on the carbody" causality="input" variability="continuous">
      <Real start="0.0" unit="N.m"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="carbody.front.force" valueReference="91" description="Lateral force (+y) on the carbody at its front end, x = +carbodyHalfLength (e.g. a coupler)" causality="input" variability="continuous">
      <Real start="0.0" unit="N"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="carbody.rear.force" valueReference="92" description="Lateral force (+y) on the carbody at its rear end, x = -carbodyHalfLength (e.g. a coupler)" causality="input" variability="continuous">
      <Real start="0.0" unit="N"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="carbody.force" valueReference="93" description="Lateral force (+y) on the carbody at its centre (e.g. wind)" causality="input" variability="continuous">
      <Real start="0.0" unit="N"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="carbody.moment" valueReference="94" description="Yaw moment on the carbody, positive turning its nose toward +y (e.g. wind)" causality="input" variability="continuous">
      <Real start="0.0" unit="N.m"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="carbodyHalfLength" valueReference="95" description="Half the carbody length Lc: carbody.front.* and carbody.rear.* act and are measured at x = +Lc and x = -Lc" causality="parameter" variability="fixed" initial="exact">
      <Real start="7.0" unit="m" min="0.001"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="suspension1.deflection" valueReference="96" description="Lateral suspension deflection at wheelset 1, carbody relative to wheelset: yv + lwx psiv - y1" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="suspension1.deflectionRate" valueReference="97" description="Rate of suspension1.deflection" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="suspension2.deflection" valueReference="98" description="Lateral suspension deflection at wheelset 2, carbody relative to wheelset: yv - lwx psiv - y2" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="suspension2.deflectionRate" valueReference="99" description="Rate of suspension2.deflection" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="carbody.front.y" valueReference="100" description="Lateral displacement of the carbody's front end, yv + carbodyHalfLength psiv" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="carbody.front.vy" valueReference="101" description="Lateral velocity of the carbody's front end, d(yv)/dt + carbodyHalfLength d(psiv)/dt" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="carbody.rear.y" valueReference="102" description="Lateral displacement of the carbody's rear end, yv - carbodyHalfLength psiv" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="carbody.rear.vy" valueReference="103" description="Lateral velocity of the carbody's rear end, d(yv)/dt - carbodyHalfLength d(psiv)/dt" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="state.y1" valueReference="104" description="Continuous state (Model Exchange): front wheelset lateral displacement" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.001" unit="m"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="der(state.y1)" valueReference="105" description="Time derivative of state.y1" causality="local" variability="continuous" initial="calculated">
      <Real derivative="105" unit="m/s"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="state.psi1" valueReference="106" description="Continuous state (Model Exchange): front wheelset yaw angle" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.001" unit="rad"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="der(state.psi1)" valueReference="107" description="Time derivative of state.psi1" causality="local" variability="continuous" initial="calculated">
      <Real derivative="107" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="state.y2" valueReference="108" description="Continuous state (Model Exchange): rear wheelset lateral displacement" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.001" unit="m"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="der(state.y2)" valueReference="109" description="Time derivative of state.y2" causality="local" variability="continuous" initial="calculated">
      <Real derivative="109" unit="m/s"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="state.psi2" valueReference="110" description="Continuous state (Model Exchange): rear wheelset yaw angle" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.001" unit="rad"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="der(state.psi2)" valueReference="111" description="Time derivative of state.psi2" causality="local" variability="continuous" initial="calculated">
      <Real derivative="111" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="state.yv" valueReference="112" description="Continuous state (Model Exchange): carbody lateral displacement" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.001" unit="m"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="der(state.yv)" valueReference="113" description="Time derivative of state.yv" causality="local" variability="continuous" initial="calculated">
      <Real derivative="113" unit="m/s"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="state.psiv" valueReference="114" description="Continuous state (Model Exchange): carbody yaw angle" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.001" unit="rad"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="der(state.psiv)" valueReference="115" description="Time derivative of state.psiv" causality="local" variability="continuous" initial="calculated">
      <Real derivative="115" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="state.dy1" valueReference="116" description="Continuous state (Model Exchange): front wheelset lateral velocity" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.01" unit="m/s"/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="der(state.dy1)" valueReference="117" description="Time derivative of state.dy1" causality="local" variability="continuous" initial="calculated">
      <Real derivative="117" unit="m/s2"/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="state.dpsi1" valueReference="118" description="Continuous state (Model Exchange): front wheelset yaw rate" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.01" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="der(state.dpsi1)" valueReference="119" description="Time derivative of state.dpsi1" causality="local" variability="continuous" initial="calculated">
      <Real derivative="119" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="state.dy2" valueReference="120" description="Continuous state (Model Exchange): rear wheelset lateral velocity" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.01" unit="m/s"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="der(state.dy2)" valueReference="121" description="Time derivative of state.dy2" causality="local" variability="continuous" initial="calculated">
      <Real derivative="121" unit="m/s2"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="state.dpsi2" valueReference="122" description="Continuous state (Model Exchange): rear wheelset yaw rate" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.01" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 124 -->
    <ScalarVariable name="der(state.dpsi2)" valueReference="123" description="Time derivative of state.dpsi2" causality="local" variability="continuous" initial="calculated">
      <Real derivative="123" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 125 -->
    <ScalarVariable name="state.dyv" valueReference="124" description="Continuous state (Model Exchange): carbody lateral velocity" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.01" unit="m/s"/>
    </ScalarVariable>
    <!-- index 126 -->
    <ScalarVariable name="der(state.dyv)" valueReference="125" description="Time derivative of state.dyv" causality="local" variability="continuous" initial="calculated">
      <Real derivative="125" unit="m/s2"/>
    </ScalarVariable>
    <!-- index 127 -->
    <ScalarVariable name="state.dpsiv" valueReference="126" description="Continuous state (Model Exchange): carbody yaw rate" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.01" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 128 -->
    <ScalarVariable name="der(state.dpsiv)" valueReference="127" description="Time derivative of state.dpsiv" causality="local" variability="continuous" initial="calculated">
      <Real derivative="127" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 129 -->
    <ScalarVariable name="state.lateral1.F" valueReference="128" description="Continuous state (Model Exchange): series-branch force of the front lateral struts (Ly3-Ly6 with ksy below rigid; else 0)" causality="local" variability="continuous" initial="calculated">
      <Real nominal="100.0" unit="N"/>
    </ScalarVariable>
    <!-- index 130 -->
    <ScalarVariable name="der(state.lateral1.F)" valueReference="129" description="Time derivative of state.lateral1.F" causality="local" variability="continuous" initial="calculated">
      <Real derivative="129" unit="N/s"/>
    </ScalarVariable>
    <!-- index 131 -->
    <ScalarVariable name="state.lateral1.w" valueReference="130" description="Continuous state (Model Exchange): series-inerter velocity of the front lateral struts (Ly5, Ly6 with bsy below rigid; else 0)" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.01" unit="m/s"/>
    </ScalarVariable>
    <!-- index 132 -->
    <ScalarVariable name="der(state.lateral1.w)" valueReference="131" description="Time derivative of state.lateral1.w" causality="local" variability="continuous" initial="calculated">
      <Real derivative="131" unit="m/s2"/>
    </ScalarVariable>
    <!-- index 133 -->
    <ScalarVariable name="state.lateral2.F" valueReference="132" description="Continuous state (Model Exchange): series-branch force of the rear lateral struts (Ly3-Ly6 with ksy below rigid; else 0)" causality="local" variability="continuous" initial="calculated">
      <Real nominal="100.0" unit="N"/>
    </ScalarVariable>
    <!-- index 134 -->
    <ScalarVariable name="der(state.lateral2.F)" valueReference="133" description="Time derivative of state.lateral2.F" causality="local" variability="continuous" initial="calculated">
      <Real derivative="133" unit="N/s"/>
    </ScalarVariable>
    <!-- index 135 -->
    <ScalarVariable name="state.lateral2.w" valueReference="134" description="Continuous state (Model Exchange): series-inerter velocity of the rear lateral struts (Ly5, Ly6 with bsy below rigid; else 0)" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.01" unit="m/s"/>
    </ScalarVariable>
    <!-- index 136 -->
    <ScalarVariable name="der(state.lateral2.w)" valueReference="135" description="Time derivative of state.lateral2.w" causality="local" variability="continuous" initial="calculated">
      <Real derivative="135" unit="m/s2"/>
    </ScalarVariable>
    <!-- index 137 -->
    <ScalarVariable name="state.yaw1.F" valueReference="136" description="Continuous state (Model Exchange): series-branch force of the front longitudinal struts (Lx2 with ksx below rigid; else 0)" causality="local" variability="continuous" initial="calculated">
      <Real nominal="100.0" unit="N"/>
    </ScalarVariable>
    <!-- index 138 -->
    <ScalarVariable name="der(state.yaw1.F)" valueReference="137" description="Time derivative of state.yaw1.F" causality="local" variability="continuous" initial="calculated">
      <Real derivative="137" unit="N/s"/>
    </ScalarVariable>
    <!-- index 139 -->
    <ScalarVariable name="state.yaw2.F" valueReference="138" description="Continuous state (Model Exchange): series-branch force of the rear longitudinal struts (Lx2 with ksx below rigid; else 0)" causality="local" variability="continuous" initial="calculated">
      <Real nominal="100.0" unit="N"/>
    </ScalarVariable>
    <!-- index 140 -->
    <ScalarVariable name="der(state.yaw2.F)" valueReference="139" description="Time derivative of state.yaw2.F" causality="local" variability="continuous" initial="calculated">
      <Real derivative="139" unit="N/s"/>
    </ScalarVariable>
    <!-- index 141 -->
    <ScalarVariable name="state.ayIntegral" valueReference="140" description="Continuous state (Model Exchange): integral of the squared carbody lateral acceleration since the start (carbody.ayRms = sqrt(ayIntegral / t))" causality="local" variability="continuous" initial="calculated">
      <Real nominal="0.001" unit="m2/s3"/>
    </ScalarVariable>
    <!-- index 142 -->
    <ScalarVariable name="der(state.ayIntegral)" valueReference="141" description="Time derivative of state.ayIntegral" causality="local" variability="continuous" initial="calculated">
      <Real derivative="141" unit="m2/s4"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="45" dependencies="105"/>
      <Unknown index="46" dependencies="107"/>
      <Unknown index="47" dependencies="117"/>
      <Unknown index="48" dependencies="119"/>
      <Unknown index="49" dependencies="109"/>
      <Unknown index="50" dependencies="111"/>
      <Unknown index="51" dependencies="121"/>
      <Unknown index="52" dependencies="123"/>
      <Unknown index="53" dependencies="113"/>
      <Unknown index="54" dependencies="115"/>
      <Unknown index="55" dependencies="125"/>
      <Unknown index="56" dependencies="127"/>
      <Unknown index="57" dependencies="1 2 3 4 5 6 88 89 92 93 94 105 107 109 111 113 115 117 121 125 129 133"/>
      <Unknown index="58" dependencies="141"/>
      <Unknown index="59" dependencies="1 2 105 119"/>
      <Unknown index="60" dependencies="107 117"/>
      <Unknown index="61" dependencies="1 105"/>
      <Unknown index="62" dependencies="1 2 105 119"/>
      <Unknown index="63" dependencies="1 105 107 117"/>
      <Unknown index="64" dependencies="1 2 105 107 117 119"/>
      <Unknown index="65" dependencies="1 2 105 119"/>
      <Unknown index="66" dependencies="107 117"/>
      <Unknown index="67" dependencies="1 105"/>
      <Unknown index="68" dependencies="1 2 105 119"/>
      <Unknown index="69" dependencies="1 105 107 117"/>
      <Unknown index="70" dependencies="1 2 105 107 117 119"/>
      <Unknown index="71" dependencies="4 5 109 123"/>
      <Unknown index="72" dependencies="111 121"/>
      <Unknown index="73" dependencies="4 109"/>
      <Unknown index="74" dependencies="4 5 109 123"/>
      <Unknown index="75" dependencies="4 109 111 121"/>
      <Unknown index="76" dependencies="4 5 109 111 121 123"/>
      <Unknown index="77" dependencies="4 5 109 123"/>
      <Unknown index="78" dependencies="111 121"/>
      <Unknown index="79" dependencies="4 109"/>
      <Unknown index="80" dependencies="4 5 109 123"/>
      <Unknown index="81" dependencies="4 109 111 121"/>
      <Unknown index="82" dependencies="4 5 109 111 121 123"/>
      <Unknown index="83" dependencies="1 2 4 5 105 107 109 111 117 119 121 123"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 88 89 90 91 92 93 94 95 105 107 109 111 113 115 117 121 125 127 129 133 137 139"/>
      <Unknown index="85" dependencies="2 107 115 119 127 137"/>
      <Unknown index="86" dependencies="1 2 3 4 5 6 88 89 90 91 92 93 94 95 105 107 109 111 113 115 117 121 125 127 129 133 137 139"/>
      <Unknown index="87" dependencies="5 111 115 123 127 139"/>
      <Unknown index="97" dependencies="105 113 115"/>
      <Unknown index="98" dependencies="117 125 127"/>
      <Unknown index="99" dependencies="109 113 115"/>
      <Unknown index="100" dependencies="121 125 127"/>
      <Unknown index="101" dependencies="113 115"/>
      <Unknown index="102" dependencies="125 127"/>
      <Unknown index="103" dependencies="113 115"/>
      <Unknown index="104" dependencies="125 127"/>
    </Outputs>
    <Derivatives>
      <Unknown index="106" dependencies="117"/>
      <Unknown index="108" dependencies="119"/>
      <Unknown index="110" dependencies="121"/>
      <Unknown index="112" dependencies="123"/>
      <Unknown index="114" dependencies="125"/>
      <Unknown index="116" dependencies="127"/>
      <Unknown index="118" dependencies="1 2 3 4 5 6 88 89 90 91 92 93 94 95 105 107 109 111 113 115 117 121 125 127 129 133 137 139"/>
      <Unknown index="120" dependencies="1 2 90 105 107 115 119 127 137"/>
      <Unknown index="122" dependencies="1 2 3 4 5 6 88 89 90 91 92 93 94 95 105 107 109 111 113 115 117 121 125 127 129 133 137 139"/>
      <Unknown index="124" dependencies="4 5 91 109 111 115 123 127 139"/>
      <Unknown index="126" dependencies="1 2 3 4 5 6 88 89 92 93 94 105 107 109 111 113 115 117 121 125 129 133"/>
      <Unknown index="128" dependencies="1 2 3 4 5 6 88 89 90 91 92 93 95 105 107 109 111 113 115 117 119 121 123 127 129 133 137 139"/>
      <Unknown index="130" dependencies="117 125 127 129 131"/>
      <Unknown index="132" dependencies="129"/>
      <Unknown index="134" dependencies="121 125 127 133 135"/>
      <Unknown index="136" dependencies="133"/>
      <Unknown index="138" dependencies="119 127 137"/>
      <Unknown index="140" dependencies="123 127 139"/>
      <Unknown index="142" dependencies="1 2 3 4 5 6 88 89 92 93 94 105 107 109 111 113 115 117 121 125 129 133"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="43"/>
      <Unknown index="44"/>
      <Unknown index="45"/>
      <Unknown index="46"/>
      <Unknown index="47"/>
      <Unknown index="48"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="54"/>
      <Unknown index="55"/>
      <Unknown index="56"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
      <Unknown index="130"/>
      <Unknown index="131"/>
      <Unknown index="132"/>
      <Unknown index="133"/>
      <Unknown index="134"/>
      <Unknown index="135"/>
      <Unknown index="136"/>
      <Unknown index="137"/>
      <Unknown index="138"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
