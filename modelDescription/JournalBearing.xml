<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated from the variable table in src/fmus by `cargo xtask xml`; do not edit. -->
<fmiModelDescription fmiVersion="2.0" modelName="JournalBearing" guid="{3f9c1b7a-2e64-4d58-b0a3-7c15e9d2f461}" description="Hydrodynamic journal bearing: film force, dynamic coefficients and losses from the journal&apos;s motion (with cavitation = mass_conserving the film content is a state carried by the steps)" version="0.1.0" generationTool="lubejoint 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="JournalBearing" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="Pa.s">
      <BaseUnit kg="1" m="-1" s="-1"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="FilmModel" description="Film-force model: three short-bearing closed forms or the finite-volume Reynolds solution (see the documentation)">
      <Enumeration>
        <Item name="sommerfeld" value="1" description="Short bearing, full film"/>
        <Item name="gumbel" value="2" description="Short bearing, half film fixed opposite the minimum film"/>
        <Item name="dynamic" value="3" description="Short bearing, half film where the pressure is positive (the paper&apos;s model)"/>
        <Item name="finite" value="4" description="Finite-volume solution of the Reynolds equation"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Quadrature" description="How the dynamic model integrates over the positive-pressure zone">
      <Enumeration>
        <Item name="exact" value="1" description="Closed-form integrals"/>
        <Item name="rectangle" value="2" description="Rectangle rule with quadrature_points points (the paper&apos;s method)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Cavitation" description="Cavitation treatment of the finite model">
      <Enumeration>
        <Item name="reynolds" value="1" description="p &gt;= 0 complementarity (Swift-Stieber / Reynolds condition)"/>
        <Item name="clip" value="2" description="Linear solve, then negative pressures set to zero"/>
        <Item name="mass_conserving" value="3" description="Jakobsson-Floberg-Olsson film: p &gt;= 0 and a film fraction 0 &lt;= theta &lt;= 1 per cell with p (1 - theta) = 0; the film content is a state that fmi2DoStep advances, so the outputs depend on the step history; K and C are the linearisation at fixed film content (model = finite only)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Mesh" description="Cell layout of the finite model">
      <Enumeration>
        <Item name="adaptive" value="1" description="Chosen by the model so that the force is within accuracy of the mesh-converged one (eps &lt;= 0.99, L/D 0.1 to 2): cell counts fixed from accuracy and L/D at initialization, cells graded toward the minimum film as eps grows and toward the bearing ends"/>
        <Item name="uniform" value="2" description="n_theta x n_z uniform cells turning with the line of centres"/>
        <Item name="paper" value="3" description="n_theta x n_z uniform cells fixed in the bearing, first cell face at +X (the paper&apos;s mesh)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Supply" description="Where the finite model is fed with oil (the short-bearing models have no supply)">
      <Enumeration>
        <Item name="none" value="1" description="No supply: periodic film, p &gt;= 0"/>
        <Item name="max_film_line" value="2" description="p = supply_pressure on the axial line through the maximum film (the published tables&apos; assumption)"/>
        <Item name="axial_grooves" value="3" description="groove_count equally spaced full-length axial grooves fixed in the bearing, p = supply_pressure over them"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Life-cycle events: instantiation, initialization, reset, state save/restore"/>
    <Category name="logStatusWarning" description="Messages of calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages of calls that return fmi2Discard (e.g. film collapse in fmi2DoStep)"/>
    <Category name="logStatusError" description="Messages of calls that return fmi2Error (wrong state, bad argument, bad parameter)"/>
    <Category name="logStatusFatal" description="Messages of calls that return fmi2Fatal (internal failure)"/>
    <Category name="logAll" description="Switches every category on or off (fmi2SetDebugLogging)"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.1" tolerance="1e-6" stepSize="1e-5"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="D" valueReference="1" description="Journal diameter" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.2250738585072014e-308" start="0.02"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="L" valueReference="2" description="Bearing length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.2250738585072014e-308" start="0.01"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="c" valueReference="3" description="Radial clearance" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.2250738585072014e-308" start="2e-5"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="mu" valueReference="4" description="Dynamic viscosity of the lubricant" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa.s" min="2.2250738585072014e-308" start="0.0117"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="model" valueReference="5" description="Film-force model" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="FilmModel" start="3"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="quadrature" valueReference="6" description="Integration of the dynamic model" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Quadrature" start="1"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="quadrature_points" valueReference="7" description="Points of the rectangle rule (quadrature = rectangle)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="100000" start="100"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="n_theta" valueReference="8" description="Finite model, mesh = uniform or paper: cells around the circumference" causality="parameter" variability="fixed" initial="exact">
      <Integer min="4" start="30"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="n_z" valueReference="9" description="Finite model, mesh = uniform or paper: cells along the axis" causality="parameter" variability="fixed" initial="exact">
      <Integer min="4" max="2048" start="30"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="cavitation" valueReference="10" description="Finite model: cavitation treatment" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Cavitation" start="1"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="mesh" valueReference="11" description="Finite model: cell layout (n_theta and n_z apply to uniform and paper only)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Mesh" start="1"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="accuracy" valueReference="12" description="Finite model, mesh = adaptive: target relative error of the film force against the mesh-converged solution, 1e-4 to 0.1; K and C converge more slowly (at 0.01: K within about 1.4 %, C within 5 % for the plain film; use 1e-3 for analyses built on K and C, see docs/fmus.md)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0001" max="0.1" start="0.01"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="supply" valueReference="13" description="Finite model: oil supply (ignored by the short-bearing models)" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Supply" start="1"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="supply_pressure" valueReference="14" description="Finite model: gauge pressure of the oil supply, &gt;= 0 (ignored by the short-bearing models)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="groove_count" valueReference="15" description="Finite model, supply = axial_grooves: number of equally spaced grooves, 1..8 (ignored by the short-bearing models)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="8" start="2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="groove_angle" valueReference="16" description="Finite model, supply = axial_grooves: centre of the first groove, counter-clockwise from +X (ignored by the short-bearing models)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="groove_width" valueReference="17" description="Finite model, supply = axial_grooves: angular width of each groove, &gt; 0, grooves may not overlap (ignored by the short-bearing models)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="2.2250738585072014e-308" start="0.3490658503988659"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="ambient_pressure" valueReference="18" description="Finite model, every cavitation option: pressure at both ends of the bearing, gauge above the cavitation pressure, &gt;= 0 (0: ends at the cavitation pressure; about 1e5 for ends open to the atmosphere); the force, p_max, the flows, K and C (and the mass-conserving film content) are computed with the ends at this pressure, and oil enters through the ends where the film is below it; must be 0 with the short-bearing models, which hold the ends at the cavitation pressure" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="initial_fill" valueReference="19" description="Finite model, cavitation = mass_conserving: film fraction of every cell at the start and after fmi2Reset, 0 to 1 (1: a full film)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="e_x" valueReference="20" description="Journal centre minus bearing centre, X (bearing frame)" causality="input" variability="continuous">
      <Real unit="m" nominal="2e-5" start="0.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="e_y" valueReference="21" description="Journal centre minus bearing centre, Y (bearing frame)" causality="input" variability="continuous">
      <Real unit="m" nominal="2e-5" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="v_x" valueReference="22" description="de_x/dt" causality="input" variability="continuous">
      <Real unit="m/s" nominal="0.005" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="v_y" valueReference="23" description="de_y/dt" causality="input" variability="continuous">
      <Real unit="m/s" nominal="0.005" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="omega" valueReference="24" description="Journal angular velocity relative to the bearing, counter-clockwise positive" causality="input" variability="continuous">
      <Real unit="rad/s" nominal="250.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="F_x" valueReference="40" description="Force of the film on the journal, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="F_y" valueReference="41" description="Force of the film on the journal, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="eps" valueReference="42" description="Eccentricity ratio |e|/c" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="h_min" valueReference="43" description="Minimum film thickness c(1 - eps)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="p_max" valueReference="44" description="Largest film pressure (gauge)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="theta_1" valueReference="45" description="Start of the positive-pressure zone, counter-clockwise from +X" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="theta_2" valueReference="46" description="End of the positive-pressure zone, counter-clockwise from +X" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="K_xx" valueReference="47" description="Stiffness -dF_x/de_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="K_xy" valueReference="48" description="Stiffness -dF_x/de_y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="K_yx" valueReference="49" description="Stiffness -dF_y/de_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="K_yy" valueReference="50" description="Stiffness -dF_y/de_y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N/m"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="C_xx" valueReference="51" description="Damping -dF_x/dv_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.s/m"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="C_xy" valueReference="52" description="Damping -dF_x/dv_y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.s/m"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="C_yx" valueReference="53" description="Damping -dF_y/dv_x" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.s/m"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="C_yy" valueReference="54" description="Damping -dF_y/dv_y" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.s/m"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="friction_torque" valueReference="55" description="Viscous torque of the film on the journal about its axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="power_loss" valueReference="56" description="Power dissipated in the film by shear" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="side_flow" valueReference="57" description="Oil flow leaving the film through both ends (net; the short-bearing models through their pressure zone)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="supply_flow" valueReference="58" description="Finite model: oil flow entering through the supply; equals side_flow in a steady state (0 with supply = none and for the short-bearing models)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="film_volume" valueReference="59" description="Oil volume in the clearance: mass_conserving, the film content carried by the steps (its change over a step is (supply_flow - side_flow) times the step); reynolds and clip, the cells with p &gt; 0 counted full and the cavitated ones empty; short-bearing models, the full clearance" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="cavitated_area_fraction" valueReference="60" description="Fraction of the bearing surface that is cavitated: mass_conserving, the cells with film fraction &lt; 1; reynolds and clip, the cells with p = 0; 0 for sommerfeld, 0.5 for gumbel and dynamic" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="p_max_angle" valueReference="61" description="Where the film pressure is largest (p_max), counter-clockwise from +X" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="25" dependencies="20 21 22 23 24"/>
      <Unknown index="26" dependencies="20 21 22 23 24"/>
      <Unknown index="27" dependencies="20 21"/>
      <Unknown index="28" dependencies="20 21"/>
      <Unknown index="29" dependencies="20 21 22 23 24"/>
      <Unknown index="30" dependencies="20 21 22 23 24"/>
      <Unknown index="31" dependencies="20 21 22 23 24"/>
      <Unknown index="32" dependencies="20 21 22 23 24"/>
      <Unknown index="33" dependencies="20 21 22 23 24"/>
      <Unknown index="34" dependencies="20 21 22 23 24"/>
      <Unknown index="35" dependencies="20 21 22 23 24"/>
      <Unknown index="36" dependencies="20 21 22 23 24"/>
      <Unknown index="37" dependencies="20 21 22 23 24"/>
      <Unknown index="38" dependencies="20 21 22 23 24"/>
      <Unknown index="39" dependencies="20 21 22 23 24"/>
      <Unknown index="40" dependencies="20 21 22 23 24"/>
      <Unknown index="41" dependencies="20 21 22 23 24"/>
      <Unknown index="42" dependencies="20 21 22 23 24"/>
      <Unknown index="43" dependencies="20 21 22 23 24"/>
      <Unknown index="44" dependencies="20 21 22 23 24"/>
      <Unknown index="45" dependencies="20 21 22 23 24"/>
      <Unknown index="46" dependencies="20 21 22 23 24"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="28" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21"/>
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="46" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
