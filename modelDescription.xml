<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
    fmiVersion="2.0"
    modelName="fish"
    guid="{864dd9ce-6e55-8c88-9539-d6463ace6d55}"
    description="Carangiform robotic fish: Fossen 6-DOF head, Kane 2-link tail, Lighthill reactive forces, DC servos"
    version="0.1.0"
    generationTool="fmi-layer 0.1.0"
    variableNamingConvention="flat"
    numberOfEventIndicators="0">

  <ModelExchange
      modelIdentifier="fish"
      needsExecutionTool="false"
      completedIntegratorStepNotNeeded="false"
      canBeInstantiatedOnlyOncePerProcess="false"
      canNotUseMemoryManagementFunctions="true"
      canGetAndSetFMUstate="true"
      canSerializeFMUstate="true"
      providesDirectionalDerivative="true"/>

  <CoSimulation
      modelIdentifier="fish"
      needsExecutionTool="false"
      canHandleVariableCommunicationStepSize="true"
      canInterpolateInputs="true"
      maxOutputDerivativeOrder="0"
      canRunAsynchronuously="false"
      canBeInstantiatedOnlyOncePerProcess="false"
      canNotUseMemoryManagementFunctions="true"
      canGetAndSetFMUstate="true"
      canSerializeFMUstate="true"
      providesDirectionalDerivative="true"/>

  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="1/m">
      <BaseUnit m="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="cm/s" factor="100"/>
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
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m/A">
      <BaseUnit kg="1" m="2" s="-2" A="-1"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
    </Unit>
    <Unit name="V/rad">
      <BaseUnit kg="1" m="2" s="-3" A="-1" rad="-1"/>
    </Unit>
    <Unit name="V.s/rad">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logEvents" description="Model events: mode changes, clamps and notable physics"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi2Discard"/>
    <Category name="logStatusError" description="Calls that return fmi2Error"/>
    <Category name="logStatusFatal" description="Calls that return fmi2Fatal"/>
    <Category name="logAll" description="Every message"/>
    <Category name="logCalls" description="A trace of every fmi2 call with its arguments"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="30" stepSize="0.01"/>

  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="tbf" valueReference="0" description="Tail-beat frequency f of the body wave" causality="input" variability="continuous">
      <Real unit="Hz" min="0" max="5" start="1"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="wavelength" valueReference="1" description="Wavelength lambda of the body wave (k = 2 pi / lambda)" causality="input" variability="continuous">
      <Real unit="m" min="0.05" max="100" start="0.74"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="servo_voltage" valueReference="2" description="Supply voltage of the tail servos; &lt;= 0 leaves the tail unpowered and free" causality="input" variability="continuous">
      <Real unit="V" min="-1" max="8.4" start="6"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="amplitude_scale" valueReference="3" description="Scale A of the body-wave envelope A (c1 x + c2 x^2)" causality="input" variability="continuous">
      <Real min="0" max="3" start="1"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="tail_offset" valueReference="4" description="Offset added to the first joint's reference (steering); positive turns toward positive yaw" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-0.8" max="0.8" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="ballast" valueReference="5" description="Ballast mass above neutral buoyancy; positive sinks" causality="input" variability="continuous">
      <Real unit="kg" min="-0.5" max="0.5" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="x" valueReference="6" description="North position of the head origin (NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="y" valueReference="7" description="East position of the head origin (NED)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="z" valueReference="8" description="Depth of the head origin (NED, positive down)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="roll" valueReference="9" description="Roll angle phi" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="pitch" valueReference="10" description="Pitch angle theta" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="yaw" valueReference="11" description="Yaw angle psi" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="u" valueReference="12" description="Surge velocity (body x)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="cm/s"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="v" valueReference="13" description="Sway velocity (body y)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="cm/s"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="w" valueReference="14" description="Heave velocity (body z)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="cm/s"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="p" valueReference="15" description="Roll rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="q" valueReference="16" description="Pitch rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="r" valueReference="17" description="Yaw rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="speed" valueReference="18" description="Horizontal speed of the head over ground" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s" displayUnit="cm/s"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="thrust" valueReference="19" description="Lighthill reactive force on the fish along the head's x axis (forward positive)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="side_force" valueReference="20" description="Lighthill reactive force on the fish along the head's y axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="yaw_moment" valueReference="21" description="Lighthill reactive moment about the head's z axis" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="drag" valueReference="22" description="Resistive force along the head's x axis (positive backward)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="theta1" valueReference="23" description="Joint angle head-link1 (about the head's z axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="theta2" valueReference="24" description="Joint angle link1-link2 (about the head's z axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="theta1_ref" valueReference="25" description="Reference of joint 1 (fitted body wave plus tail_offset)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="theta2_ref" valueReference="26" description="Reference of joint 2 (fitted body wave)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="tail_tip_lateral" valueReference="27" description="Lateral position of the trailing edge in the head frame (head y axis)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="servo_torque1" valueReference="28" description="Output torque of servo 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="servo_torque2" valueReference="29" description="Output torque of servo 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="servo_current1" valueReference="30" description="Motor current of servo 1" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="servo_current2" valueReference="31" description="Motor current of servo 2" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="electrical_power" valueReference="32" description="Electrical power drawn by both servos" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="shaft_power" valueReference="33" description="Mechanical power delivered by both servo output shafts" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="clamped" valueReference="34" description="Hold the head fixed in a uniform flow (flow tank with a force balance)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="flow_speed" valueReference="35" description="Speed of the uniform flow from ahead in clamped mode" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" displayUnit="cm/s" min="0" max="5" start="0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="ideal_servo" valueReference="36" description="Joints follow their references exactly; the torque reported is the one needed" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="internal_step" valueReference="37" description="Step of the fixed-step RK4 integrator, used when tolerance = 0 (the reference setting: tolerance 0, internal_step 1 ms)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="0.05" start="0.001"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="c1" valueReference="38" description="Linear coefficient of the body-wave envelope" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1" max="1" start="0.002"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="c2" valueReference="39" description="Quadratic coefficient of the body-wave envelope" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" min="-10" max="10" start="0.835"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="water_density" valueReference="40" description="Water density rho" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="500" max="2000" start="1000"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="gravity" valueReference="41" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0" max="30" start="9.81"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="body_mass" valueReference="42" description="Total mass at zero ballast (the fish is neutrally buoyant)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.5" max="50" start="4.5"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="head_length" valueReference="43" description="Length 2a of the prolate-spheroid head" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.05" max="5" start="0.44"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="cg_depth" valueReference="44" description="Distance of the centre of gravity below the centre of buoyancy" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="0.2" start="0.015"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="roll_damping" valueReference="45" description="Linear roll damping" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" max="100" start="0.02"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="pitch_damping" valueReference="46" description="Linear pitch damping" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0" max="100" start="0.02"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="linear_damping" valueReference="47" description="Linear damping of surge, sway and heave" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" max="1000" start="0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="drag_coefficient" valueReference="48" description="Pressure-drag coefficient of the head on its frontal area" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="5" start="0.35"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="head_cross_flow_coefficient" valueReference="49" description="Cross-flow drag coefficient of the head's sections" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="5" start="1"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="tail_drag_coefficient" valueReference="50" description="Cross-flow drag coefficient of the tail's sections" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="5" start="1"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="link1_length" valueReference="51" description="Length of tail link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.01" max="2" start="0.15"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="link2_length" valueReference="52" description="Length of tail link 2 (carrying the caudal fin)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.01" max="2" start="0.15"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="link1_mass" valueReference="53" description="Mass of tail link 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="10" start="0.15"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="link2_mass" valueReference="54" description="Mass of tail link 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="10" start="0.1"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="peduncle_depth" valueReference="55" description="Depth of the tail at the peduncle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="fin_span" valueReference="56" description="Span s of the caudal fin at the trailing edge" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="1" start="0.05"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="added_mass_coefficient" valueReference="57" description="Lighthill's beta in m = (pi/4) rho s^2 beta" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="servo_kp" valueReference="58" description="Proportional gain of the servos' position loop" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/rad" min="0" max="1000" start="200"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="servo_kd" valueReference="59" description="Derivative gain of the servos' position loop" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" min="0" max="100" start="1"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="servo_resistance" valueReference="60" description="Armature resistance of the servo motor" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="0.01" max="100" start="2.86"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="servo_torque_constant" valueReference="61" description="Torque constant at the output shaft (includes gear efficiency)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/A" min="0.001" max="10" start="0.528"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="servo_back_emf_constant" valueReference="62" description="Back-EMF constant at the output shaft" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" min="0.001" max="10" start="0.966"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="servo_friction_torque" valueReference="63" description="Coulomb friction torque at the output shaft" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" max="10" start="0.17424"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="servo_rotor_inertia" valueReference="64" description="Rotor inertia reflected to the output shaft (J_m N^2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0" max="1" start="0.003"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="tolerance" valueReference="65" description="Relative tolerance of the adaptive Dormand-Prince 5(4) integrator (the default; its steps end on the servos' switches); 0 selects fixed-step RK4 on the internal_step grid" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="0.01" start="0.00005"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="max_step" valueReference="66" description="Largest step of the adaptive integrators (unused when tolerance = 0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="1" start="0.01"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="servo_rated_voltage" valueReference="67" description="Supply at which servo_resistance, servo_torque_constant, servo_back_emf_constant and servo_friction_torque hold" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0.1" max="20" start="6"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="servo_high_voltage" valueReference="68" description="Supply of the servos' second data-sheet point; constants interpolated linearly between the two, held outside" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0.1" max="20" start="7.4"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="servo_resistance_high" valueReference="69" description="Armature resistance at servo_high_voltage" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="0.01" max="100" start="3.52"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="servo_torque_constant_high" valueReference="70" description="Torque constant at the output shaft at servo_high_voltage" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/A" min="0.001" max="10" start="0.602"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="servo_back_emf_constant_high" valueReference="71" description="Back-EMF constant at the output shaft at servo_high_voltage" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/rad" min="0.001" max="10" start="1.072"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="servo_friction_torque_high" valueReference="72" description="Coulomb friction torque at the output shaft at servo_high_voltage" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0" max="10" start="0.19866"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="tail_tip_x" valueReference="73" description="North position of the trailing edge (NED, earth frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="tail_tip_y" valueReference="74" description="East position of the trailing edge (NED, earth frame)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="servo_command_period" valueReference="75" description="Command update period T_u of the servos: the joint reference is sampled every T_u from the start time and held (50 Hz pulse frame: 0.02 s); 0 is a continuous command" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="0.1" start="0"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="servo_deadband" valueReference="76" description="Deadband e_d of the servos' position loop: the error drives as sign(e) max(|e| - e_d, 0); 0 is none" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" max="0.1" start="0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="dtheta1" valueReference="77" description="Rate of joint 1, a continuous state (with ideal servos it follows the reference's rate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="dtheta2" valueReference="78" description="Rate of joint 2, a continuous state (with ideal servos it follows the reference's rate)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="deg/s"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="phase" valueReference="79" description="Phase of the body wave, a continuous state: d phase/dt = 2 pi tbf, 0 at the start" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="der(x)" valueReference="80" description="North velocity (time derivative of x)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="7"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="der(y)" valueReference="81" description="East velocity (time derivative of y)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="8"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="der(z)" valueReference="82" description="Down velocity (time derivative of z)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s" derivative="9"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="der(roll)" valueReference="83" description="Rate of the roll angle (time derivative of roll)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="10"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="der(pitch)" valueReference="84" description="Rate of the pitch angle (time derivative of pitch)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="11"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="der(yaw)" valueReference="85" description="Rate of the yaw angle (time derivative of yaw)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="12"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="der(u)" valueReference="86" description="Surge acceleration (time derivative of u)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="13"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="der(v)" valueReference="87" description="Sway acceleration (time derivative of v)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="14"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="der(w)" valueReference="88" description="Heave acceleration (time derivative of w)" causality="local" variability="continuous" initial="calculated">
      <Real unit="m/s2" derivative="15"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="der(p)" valueReference="89" description="Roll acceleration (time derivative of p)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="16"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="der(q)" valueReference="90" description="Pitch acceleration (time derivative of q)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="17"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="der(r)" valueReference="91" description="Yaw acceleration (time derivative of r)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="18"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="der(theta1)" valueReference="92" description="Rate of joint angle 1 (the reference's with ideal servos) (time derivative of theta1)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="24"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="der(theta2)" valueReference="93" description="Rate of joint angle 2 (the reference's with ideal servos) (time derivative of theta2)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="25"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="der(dtheta1)" valueReference="94" description="Acceleration of joint 1 (the reference's with ideal servos) (time derivative of dtheta1)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="78"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="der(dtheta2)" valueReference="95" description="Acceleration of joint 2 (the reference's with ideal servos) (time derivative of dtheta2)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s2" derivative="79"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="der(phase)" valueReference="96" description="Rate of the wave phase, 2 pi tbf (time derivative of phase)" causality="local" variability="continuous" initial="calculated">
      <Real unit="rad/s" derivative="80"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="implicit_servos" valueReference="97" description="With tolerance &gt; 0: the linearly implicit Rosenbrock-W method ROS34PW2 (the servo torques implicit, stable in the friction band at any step; obeys max_step) instead of Dormand-Prince 5(4); unused when tolerance = 0" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="high_order" valueReference="98" description="With tolerance &gt; 0: the explicit Dormand-Prince 8(5,3) method DOP853 of order 8 (obeys max_step) instead of Dormand-Prince 5(4); not with implicit_servos; unused when tolerance = 0" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <!-- x -->
      <Unknown index="7" dependencies="7" dependenciesKind="dependent"/>
      <!-- y -->
      <Unknown index="8" dependencies="8" dependenciesKind="dependent"/>
      <!-- z -->
      <Unknown index="9" dependencies="9" dependenciesKind="dependent"/>
      <!-- roll -->
      <Unknown index="10" dependencies="10" dependenciesKind="dependent"/>
      <!-- pitch -->
      <Unknown index="11" dependencies="11" dependenciesKind="dependent"/>
      <!-- yaw -->
      <Unknown index="12" dependencies="12" dependenciesKind="dependent"/>
      <!-- u -->
      <Unknown index="13" dependencies="13" dependenciesKind="dependent"/>
      <!-- v -->
      <Unknown index="14" dependencies="14" dependenciesKind="dependent"/>
      <!-- w -->
      <Unknown index="15" dependencies="15" dependenciesKind="dependent"/>
      <!-- p -->
      <Unknown index="16" dependencies="16" dependenciesKind="dependent"/>
      <!-- q -->
      <Unknown index="17" dependencies="17" dependenciesKind="dependent"/>
      <!-- r -->
      <Unknown index="18" dependencies="18" dependenciesKind="dependent"/>
      <!-- speed -->
      <Unknown index="19" dependencies="10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <!-- thrust -->
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- side_force -->
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- yaw_moment -->
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- drag -->
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- theta1 -->
      <Unknown index="24" dependencies="24" dependenciesKind="dependent"/>
      <!-- theta2 -->
      <Unknown index="25" dependencies="25" dependenciesKind="dependent"/>
      <!-- theta1_ref -->
      <Unknown index="26" dependencies="2 4 5 80" dependenciesKind="dependent dependent dependent dependent"/>
      <!-- theta2_ref -->
      <Unknown index="27" dependencies="2 4 80" dependenciesKind="dependent dependent dependent"/>
      <!-- tail_tip_lateral -->
      <Unknown index="28" dependencies="2 4 5 24 25 80" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <!-- servo_torque1 -->
      <Unknown index="29" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- servo_torque2 -->
      <Unknown index="30" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- servo_current1 -->
      <Unknown index="31" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- servo_current2 -->
      <Unknown index="32" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- electrical_power -->
      <Unknown index="33" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- shaft_power -->
      <Unknown index="34" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- tail_tip_x -->
      <Unknown index="74" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- tail_tip_y -->
      <Unknown index="75" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <Derivatives>
      <!-- der(x) -->
      <Unknown index="81" dependencies="10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <!-- der(y) -->
      <Unknown index="82" dependencies="10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <!-- der(z) -->
      <Unknown index="83" dependencies="10 11 12 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <!-- der(roll) -->
      <Unknown index="84" dependencies="10 11 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <!-- der(pitch) -->
      <Unknown index="85" dependencies="10 11 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <!-- der(yaw) -->
      <Unknown index="86" dependencies="10 11 16 17 18" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <!-- der(u) -->
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(v) -->
      <Unknown index="88" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(w) -->
      <Unknown index="89" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(p) -->
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(q) -->
      <Unknown index="91" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(r) -->
      <Unknown index="92" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(theta1) -->
      <Unknown index="93" dependencies="1 2 4 78 80" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <!-- der(theta2) -->
      <Unknown index="94" dependencies="1 2 4 79 80" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <!-- der(dtheta1) -->
      <Unknown index="95" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(dtheta2) -->
      <Unknown index="96" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 24 25 78 79 80" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(phase) -->
      <Unknown index="97" dependencies="1" dependenciesKind="dependent"/>
    </Derivatives>
    <InitialUnknowns>
      <!-- x -->
      <Unknown index="7" dependencies=""/>
      <!-- y -->
      <Unknown index="8" dependencies=""/>
      <!-- z -->
      <Unknown index="9" dependencies=""/>
      <!-- roll -->
      <Unknown index="10" dependencies=""/>
      <!-- pitch -->
      <Unknown index="11" dependencies=""/>
      <!-- yaw -->
      <Unknown index="12" dependencies=""/>
      <!-- u -->
      <Unknown index="13" dependencies=""/>
      <!-- v -->
      <Unknown index="14" dependencies=""/>
      <!-- w -->
      <Unknown index="15" dependencies=""/>
      <!-- p -->
      <Unknown index="16" dependencies=""/>
      <!-- q -->
      <Unknown index="17" dependencies=""/>
      <!-- r -->
      <Unknown index="18" dependencies=""/>
      <!-- speed -->
      <Unknown index="19" dependencies=""/>
      <!-- thrust -->
      <Unknown index="20" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- side_force -->
      <Unknown index="21" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- yaw_moment -->
      <Unknown index="22" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- drag -->
      <Unknown index="23" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- theta1 -->
      <Unknown index="24" dependencies="2 4 5 37 39 40 52 53" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- theta2 -->
      <Unknown index="25" dependencies="2 4 37 39 40 52 53" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- theta1_ref -->
      <Unknown index="26" dependencies="2 4 5 39 40 52 53" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- theta2_ref -->
      <Unknown index="27" dependencies="2 4 39 40 52 53" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <!-- tail_tip_lateral -->
      <Unknown index="28" dependencies="2 4 37 39 40 52 53" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- servo_torque1 -->
      <Unknown index="29" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- servo_torque2 -->
      <Unknown index="30" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- servo_current1 -->
      <Unknown index="31" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- servo_current2 -->
      <Unknown index="32" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- electrical_power -->
      <Unknown index="33" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- shaft_power -->
      <Unknown index="34" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- tail_tip_x -->
      <Unknown index="74" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- tail_tip_y -->
      <Unknown index="75" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- dtheta1 -->
      <Unknown index="78" dependencies="1 2 4 37 39 40 52 53" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- dtheta2 -->
      <Unknown index="79" dependencies="1 2 4 37 39 40 52 53" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- phase -->
      <Unknown index="80" dependencies=""/>
      <!-- der(x) -->
      <Unknown index="81" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(y) -->
      <Unknown index="82" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(z) -->
      <Unknown index="83" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(roll) -->
      <Unknown index="84" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(pitch) -->
      <Unknown index="85" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(yaw) -->
      <Unknown index="86" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(u) -->
      <Unknown index="87" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(v) -->
      <Unknown index="88" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(w) -->
      <Unknown index="89" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(p) -->
      <Unknown index="90" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(q) -->
      <Unknown index="91" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(r) -->
      <Unknown index="92" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(theta1) -->
      <Unknown index="93" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(theta2) -->
      <Unknown index="94" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(dtheta1) -->
      <Unknown index="95" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(dtheta2) -->
      <Unknown index="96" dependencies="1 2 3 4 5 6 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 76 77 98 99" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <!-- der(phase) -->
      <Unknown index="97" dependencies="1" dependenciesKind="dependent"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
