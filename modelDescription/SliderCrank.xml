<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated from the variable table in src/fmus by `cargo xtask xml`; do not edit. -->
<fmiModelDescription fmiVersion="2.0" modelName="SliderCrank" guid="{3f7b1c92-6a04-4d8e-b2f5-91e0c47a6d18}" description="Slider-crank mechanism whose piston pin runs in a lubricated clearance joint" version="0.1.0" generationTool="lubejoint 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SliderCrank" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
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
    <Unit name="N.s/rad">
      <BaseUnit kg="1" m="1" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="J">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="GravityDirection" description="Direction of gravity">
      <Enumeration>
        <Item name="along_x" value="1" description="Along +X, the slider axis (the paper&apos;s Eq. 25)"/>
        <Item name="minus_y" value="2" description="Along -Y"/>
        <Item name="off" value="3" description="No gravity"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="CrankDrive" description="How the crank is driven">
      <Enumeration>
        <Item name="free" value="1" description="No torque; the crank starts at crank_speed_0 (the paper)"/>
        <Item name="constant_speed" value="2" description="The crank turns at crank_speed_0; crank_torque is the torque needed"/>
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
  <DefaultExperiment startTime="0.0" stopTime="0.12566370614359174" tolerance="1e-8" stepSize="1e-5"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="crank_length" valueReference="1" description="Crank length r" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.2250738585072014e-308" start="0.0508"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="rod_length" valueReference="2" description="Connecting-rod length l" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.2250738585072014e-308" start="0.2032"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="rod_com" valueReference="3" description="Rod centre of mass from the crank pin" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" start="0.0508"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="crank_inertia" valueReference="4" description="Crank inertia about the pivot" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="2.2250738585072014e-308" start="0.006"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="rod_inertia" valueReference="5" description="Rod inertia about its centre of mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="2.2250738585072014e-308" start="0.01"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="crank_mass" valueReference="6" description="Crank mass (centre of mass at the pivot)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="2.2250738585072014e-308" start="0.8"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="rod_mass" valueReference="7" description="Connecting-rod mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="2.2250738585072014e-308" start="1.36"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="slider_mass" valueReference="8" description="Slider mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="2.2250738585072014e-308" start="0.91"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="g" valueReference="9" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" start="9.81"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="gravity_direction" valueReference="10" description="Direction of gravity" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="GravityDirection" start="1"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="drive" valueReference="11" description="Crank drive" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="CrankDrive" start="1"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="crank_speed_0" valueReference="12" description="Initial (free) or constant crank speed" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="250.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="tolerance" valueReference="13" description="Relative tolerance of the internal stiff integrator (a tolerance given to fmi2SetupExperiment with toleranceDefined replaces it)" causality="parameter" variability="fixed" initial="exact">
      <Real min="2.2250738585072014e-308" start="1e-8"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="clearance" valueReference="14" description="Radial clearance of the pin joint (set it to the bearing&apos;s c): the scale of the integrator&apos;s absolute tolerances, tolerance*clearance on e and tolerance*clearance*max(|crank_speed_0|, 1 rad/s) on v" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="2.2250738585072014e-308" start="2e-5"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="F_x" valueReference="20" description="Force of the film on the journal (rod), X, at the step&apos;s start" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="F_y" valueReference="21" description="Force of the film on the journal (rod), Y, at the step&apos;s start" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="K_xx" valueReference="22" description="Linearised coupling: -dF_x/de_x (0 = force held)" causality="input" variability="continuous">
      <Real unit="N/m" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="K_xy" valueReference="23" description="Linearised coupling: -dF_x/de_y" causality="input" variability="continuous">
      <Real unit="N/m" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="K_yx" valueReference="24" description="Linearised coupling: -dF_y/de_x" causality="input" variability="continuous">
      <Real unit="N/m" start="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="K_yy" valueReference="25" description="Linearised coupling: -dF_y/de_y" causality="input" variability="continuous">
      <Real unit="N/m" start="0.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="C_xx" valueReference="26" description="Linearised coupling: -dF_x/dv_x" causality="input" variability="continuous">
      <Real unit="N.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="C_xy" valueReference="27" description="Linearised coupling: -dF_x/dv_y" causality="input" variability="continuous">
      <Real unit="N.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="C_yx" valueReference="28" description="Linearised coupling: -dF_y/dv_x" causality="input" variability="continuous">
      <Real unit="N.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="C_yy" valueReference="29" description="Linearised coupling: -dF_y/dv_y" causality="input" variability="continuous">
      <Real unit="N.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="e_x_ref" valueReference="30" description="Linearised coupling: e_x where F, K, C were evaluated" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="e_y_ref" valueReference="31" description="Linearised coupling: e_y where F, K, C were evaluated" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="v_x_ref" valueReference="32" description="Linearised coupling: v_x where F, K, C were evaluated" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="v_y_ref" valueReference="33" description="Linearised coupling: v_y where F, K, C were evaluated" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="dF_x_domega" valueReference="34" description="Linearised coupling: dF_x/domega" causality="input" variability="continuous">
      <Real unit="N.s/rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="dF_y_domega" valueReference="35" description="Linearised coupling: dF_y/domega" causality="input" variability="continuous">
      <Real unit="N.s/rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="omega_ref" valueReference="36" description="Linearised coupling: omega where F was evaluated" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="e_x" valueReference="40" description="Journal (pin) centre minus slider bearing centre, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="e_y" valueReference="41" description="Journal (pin) centre minus slider bearing centre, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="v_x" valueReference="42" description="de_x/dt" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="v_y" valueReference="43" description="de_y/dt" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="omega" valueReference="44" description="Rod angular velocity relative to the slider (= A_dot)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="q" valueReference="45" description="Crank angle, counter-clockwise from +X" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="q_dot" valueReference="46" description="Crank speed" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="A" valueReference="47" description="Rod angle, counter-clockwise from +X" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="A_dot" valueReference="48" description="Rod angular velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="X" valueReference="49" description="Slider bearing centre position along X" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="X_dot" valueReference="50" description="Slider velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="crank_torque" valueReference="51" description="Drive torque on the crank (0 for a free crank), with the last step&apos;s force" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="mechanical_energy" valueReference="52" description="Kinetic plus gravitational potential energy" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="film_work" valueReference="53" description="Work of the film force on the mechanism since the start time" causality="output" variability="continuous" initial="calculated">
      <Real unit="J"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="35" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="36" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="37" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="38" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="39" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="40" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="41" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="42" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="43" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="44" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
      <Unknown index="45" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
