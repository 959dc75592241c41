<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="CranePlant" instantiationToken="{062a6a22-8b2e-d9b3-aa19-ea0167d7765c}" description="Overhead crane (cart + payload), exact nonlinear dynamics with friction and drag (Lin &amp; Wu 2026)" version="0.1.0" generationTool="crane-fmu" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="fmu_plant" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="fmu_plant" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true"/>
  <UnitDefinitions>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit rad="1" s="-1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N/s">
      <BaseUnit kg="1" m="1" s="-3"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit rad="1" s="-2"/>
      <DisplayUnit name="deg/s2" factor="57.29577951308232"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="rad" unit="rad" displayUnit="deg"/>
    <Float64Type name="rad/s" unit="rad/s" displayUnit="deg/s"/>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="N.m" unit="N.m"/>
    <Float64Type name="N/s" unit="N/s"/>
    <Float64Type name="rad/s2" unit="rad/s2" displayUnit="deg/s2"/>
    <Int32Type name="Disturbance" description="1 = none: No state-dependent disturbance (d1 = d2 = 0 besides d1_ext, d2_ext); 2 = paper: Friction and drag of the paper&apos;s section 6.4" min="1" max="2"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: refused calls and values, failed steps (always logged)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logCalls" description="Every FMI call by name (debug; on only when fmi2SetDebugLogging or fmi3SetDebugLogging enables it)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="65535" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="M" valueReference="0" description="Cart mass M" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="0.001" max="1000000.0" start="24.0"/>
    <Float64 name="m" valueReference="1" description="Payload mass m" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="0.001" max="1000000.0" start="8.0"/>
    <Float64 name="L" valueReference="2" description="Cable length L" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0.01" max="1000.0" start="1.2"/>
    <Float64 name="g" valueReference="3" description="Gravitational acceleration g" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" min="0.01" max="1000.0" start="9.8"/>
    <Int32 name="disturbance" valueReference="4" description="State-dependent disturbance model: 1 = none: No state-dependent disturbance (d1 = d2 = 0 besides d1_ext, d2_ext); 2 = paper: Friction and drag of the paper&apos;s section 6.4" causality="parameter" variability="fixed" initial="exact" declaredType="Disturbance" min="1" max="2" start="1"/>
    <Float64 name="x0" valueReference="5" description="Initial cart position" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="v0" valueReference="6" description="Initial cart velocity" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="theta0" valueReference="7" description="Initial swing angle (0 = hanging down; the rope holds the payload below the cart: |theta0| &lt;= pi/2)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" min="-1.5707963267948966" max="1.5707963267948966" start="0.0"/>
    <Float64 name="omega0" valueReference="8" description="Initial swing rate" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="h_max" valueReference="9" description="Largest RK4 sub-step; a step of length h takes ceil(h / h_max) equal sub-steps" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="1e-7" max="0.01" start="0.0001"/>
    <Float64 name="F" valueReference="10" description="Force on the cart, held over the step" causality="input" variability="continuous" declaredType="N" start="0.0"/>
    <Float64 name="d1_ext" valueReference="11" description="External matched disturbance on the cart" causality="input" variability="continuous" declaredType="N" start="0.0"/>
    <Float64 name="d2_ext" valueReference="12" description="External mismatched disturbance on the swing" causality="input" variability="continuous" declaredType="N.m" start="0.0"/>
    <Float64 name="x" valueReference="20" description="Cart position" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="v" valueReference="21" description="Cart velocity" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="theta" valueReference="22" description="Swing angle (0 = hanging down)" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="omega" valueReference="23" description="Swing rate" causality="output" variability="continuous" initial="calculated" declaredType="rad/s"/>
    <Float64 name="F_applied" valueReference="24" description="Force integrated over the last step, through the drive if set (0 before the first)" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="d1" valueReference="25" description="Total matched disturbance at the end of the last step" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="d2" valueReference="26" description="Total mismatched disturbance at the end of the last step" causality="output" variability="continuous" initial="calculated" declaredType="N.m"/>
    <Float64 name="x_meas" valueReference="27" description="Cart position as the rig&apos;s encoder reads it (resolution, noise; x without them, and then its directional derivatives are x&apos;s; with them it has none)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="theta_meas" valueReference="28" description="Swing angle as the rig&apos;s angle sensor reads it (resolution, noise; theta without them, and then its directional derivatives are theta&apos;s; with them it has none)" causality="output" variability="continuous" initial="calculated" declaredType="rad"/>
    <Float64 name="x_resolution" valueReference="30" description="Encoder resolution of x_meas (0: exact)" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="theta_resolution" valueReference="31" description="Resolution of theta_meas (0: exact)" causality="parameter" variability="fixed" initial="exact" declaredType="rad" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="x_noise" valueReference="32" description="Standard deviation of the Gaussian noise on x_meas" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="theta_noise" valueReference="33" description="Standard deviation of the Gaussian noise on theta_meas" causality="parameter" variability="fixed" initial="exact" declaredType="rad" min="0.0" max="1.0" start="0.0"/>
    <Int32 name="noise_seed" valueReference="34" description="Seed of the sensor noise: the same seed gives the same run" causality="parameter" variability="fixed" initial="exact" min="0" max="2147483647" start="1"/>
    <Float64 name="tau_drive" valueReference="35" description="Time constant of the drive&apos;s first-order lag between F and the applied force (0: none)" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="F_drive_max" valueReference="36" description="Drive saturation |F_applied| &lt;= F_drive_max (0: none)" causality="parameter" variability="fixed" initial="exact" declaredType="N" min="0.0" max="1000000000.0" start="0.0"/>
    <Float64 name="dF_drive_max" valueReference="37" description="Drive rate limit on the applied force (0: none)" causality="parameter" variability="fixed" initial="exact" declaredType="N/s" min="0.0" max="1000000000000.0" start="0.0"/>
    <Float64 name="der(x)" valueReference="40" description="Model Exchange: time derivative of x (= v)" causality="local" variability="continuous" initial="calculated" declaredType="m/s" derivative="20"/>
    <Float64 name="der(v)" valueReference="41" description="Model Exchange: time derivative of v, the cart&apos;s acceleration" causality="local" variability="continuous" initial="calculated" declaredType="m/s2" derivative="21"/>
    <Float64 name="der(theta)" valueReference="42" description="Model Exchange: time derivative of theta (= omega)" causality="local" variability="continuous" initial="calculated" declaredType="rad/s" derivative="22"/>
    <Float64 name="der(omega)" valueReference="43" description="Model Exchange: time derivative of omega, the swing&apos;s angular acceleration" causality="local" variability="continuous" initial="calculated" declaredType="rad/s2" derivative="23"/>
    <Float64 name="dead_time" valueReference="50" description="Dead time of the drive: F reaches it that much later, 0 N before (0: none)" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="v_resolution" valueReference="51" description="Tachometer resolution of v_meas (0: exact)" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="v_noise" valueReference="52" description="Standard deviation of the Gaussian noise on v_meas" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="omega_resolution" valueReference="53" description="Gyro resolution of omega_meas (0: exact)" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="omega_noise" valueReference="54" description="Standard deviation of the Gaussian noise on omega_meas" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s" min="0.0" max="1.0" start="0.0"/>
    <Float64 name="v_meas" valueReference="55" description="Cart velocity as the rig&apos;s tachometer reads it (resolution, noise; v without them, and then its directional derivatives are v&apos;s; with them it has none)" causality="output" variability="continuous" initial="calculated" declaredType="m/s"/>
    <Float64 name="omega_meas" valueReference="56" description="Swing rate as the rig&apos;s gyro reads it (resolution, noise; omega without them, and then its directional derivatives are omega&apos;s; with them it has none)" causality="output" variability="continuous" initial="calculated" declaredType="rad/s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="20" dependencies="20"/>
    <Output valueReference="21" dependencies="21"/>
    <Output valueReference="22" dependencies="22"/>
    <Output valueReference="23" dependencies="23"/>
    <Output valueReference="24" dependencies="10"/>
    <Output valueReference="25" dependencies="2 11 21 22 23"/>
    <Output valueReference="26" dependencies="2 12 21 22 23"/>
    <Output valueReference="27" dependencies="20"/>
    <Output valueReference="28" dependencies="22"/>
    <Output valueReference="55" dependencies="21"/>
    <Output valueReference="56" dependencies="23"/>
    <ContinuousStateDerivative valueReference="40" dependencies="21"/>
    <ContinuousStateDerivative valueReference="41" dependencies="0 1 2 3 10 11 12 21 22 23"/>
    <ContinuousStateDerivative valueReference="42" dependencies="23"/>
    <ContinuousStateDerivative valueReference="43" dependencies="0 1 2 3 10 11 12 21 22 23"/>
    <InitialUnknown valueReference="20" dependencies="5"/>
    <InitialUnknown valueReference="21" dependencies="6"/>
    <InitialUnknown valueReference="22" dependencies="7"/>
    <InitialUnknown valueReference="23" dependencies="8"/>
    <InitialUnknown valueReference="24" dependencies=""/>
    <InitialUnknown valueReference="25" dependencies="2 6 7 8 11"/>
    <InitialUnknown valueReference="26" dependencies="2 6 7 8 12"/>
    <InitialUnknown valueReference="27" dependencies="5"/>
    <InitialUnknown valueReference="28" dependencies="7"/>
    <InitialUnknown valueReference="40" dependencies="6"/>
    <InitialUnknown valueReference="41" dependencies="0 1 2 3 6 7 8 10 11 12"/>
    <InitialUnknown valueReference="42" dependencies="8"/>
    <InitialUnknown valueReference="43" dependencies="0 1 2 3 6 7 8 10 11 12"/>
    <InitialUnknown valueReference="55" dependencies="6"/>
    <InitialUnknown valueReference="56" dependencies="8"/>
  </ModelStructure>
</fmiModelDescription>
