<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="CraneController" guid="{4cbb9993-20cb-e3d9-95a2-014d6233ef28}" description="Anti-sway crane controller: TDE-SMC with trajectory planner (Lin &amp; Wu 2026), Wu and Lei baselines" version="0.1.0" generationTool="crane-fmu" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="fmu_controller" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true"/>
  <UnitDefinitions>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/(rad.s)">
      <BaseUnit m="1" rad="-1" s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit rad="1" s="-1"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="m2/s5">
      <BaseUnit m="2" s="-5"/>
    </Unit>
    <Unit name="rad2/s5">
      <BaseUnit rad="2" s="-5"/>
    </Unit>
    <Unit name="m/s3">
      <BaseUnit m="1" s="-3"/>
    </Unit>
    <Unit name="rad/s3">
      <BaseUnit rad="1" s="-3"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Law" description="1 = tde_smc: Proposed: time-delay estimation + sliding mode, eq. (18); 2 = wu: Wu et al., nominal model; 3 = lei: Lei et al., nominal model (not reproduced: docs/baselines.md)">
      <Integer min="1" max="3"/>
    </SimpleType>
    <SimpleType name="ForceSource" description="1 = applied: F_applied from the plant: right under Gauss-Seidel and Jacobi coupling; 2 = own_output: The controller&apos;s previous output: right only without coupling delay; 3 = none: No force: N_hat = -Lambda a, acceleration feedback alone (for a drive that lags)">
      <Integer min="1" max="3"/>
    </SimpleType>
    <SimpleType name="WuReading" description="1 = literal: Every lost sign a minus, brackets as printed (reproduces the paper); 2 = product: Reading R: -k_d k_p xi_dot - k_p xi, xi = x - P_d - lambda int sin(theta) - k_E sin(theta); 3 = split: Reading B: the damping bracket as in literal, then -k_p xi">
      <Integer min="1" max="3"/>
    </SimpleType>
    <SimpleType name="LeiReading" description="1 = gains_on_cart: k_p, k_d on the cart terms only (closest to the paper); 2 = gains_on_chi: k_p, k_d on chi and its rate (reading R)">
      <Integer min="1" max="2"/>
    </SimpleType>
    <SimpleType name="Estimator" description="1 = measured: v and omega from the inputs (velocity sensors; the paper&apos;s setting); 2 = kalman: Kalman filter on x and theta alone (v and omega inputs ignored); 3 = levant: Levant&apos;s robust exact differentiator on x and theta alone (v and omega inputs ignored)">
      <Integer min="1" max="3"/>
    </SimpleType>
    <SimpleType name="Switching" description="1 = sign: sgn(s), eq. (18) as printed; 2 = sat: sat(s/phi): linear inside the boundary layer; 3 = tanh: tanh(s/phi)">
      <Integer min="1" max="3"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: refused calls and values, failed steps (always logged)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logCalls" description="Every FMI call by name (debug; on only when fmi2SetDebugLogging or fmi3SetDebugLogging enables it)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="law" valueReference="0" description="Control law: 1 = tde_smc: Proposed: time-delay estimation + sliding mode, eq. (18); 2 = wu: Wu et al., nominal model; 3 = lei: Lei et al., nominal model (not reproduced: docs/baselines.md)" causality="parameter" variability="fixed" initial="exact">
      <Integer declaredType="Law" min="1" max="3" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="Lambda" valueReference="1" description="TDE gain Lambda, stable for 0 &lt; Lambda &lt; 2 M_act (Lemma 1; the declared max is twice the plant&apos;s largest cart mass M)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="2000000.0" start="35.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_x" valueReference="2" description="Sliding-surface gain k_x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="1e-6" max="1000000.0" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="eta" valueReference="3" description="Switching gain eta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="1000000.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="4" description="Reaching-law gain k" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="1e-6" max="1000000.0" start="40.0"/>
    </ScalarVariable>
    <ScalarVariable name="P_d" valueReference="5" description="Target position P_d (all laws)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000.0" max="1000000.0" start="3.0"/>
    </ScalarVariable>
    <ScalarVariable name="k_v" valueReference="6" description="Trajectory velocity coefficient k_v" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="1e-6" max="1000.0" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="k_a" valueReference="7" description="Trajectory acceleration coefficient k_a" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="1e-6" max="1000.0" start="0.8"/>
    </ScalarVariable>
    <ScalarVariable name="epsilon" valueReference="8" description="Trajectory start shift epsilon &gt; 0 (paper: 0.1; 4 reproduces its settling times)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" max="1000.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="k_theta" valueReference="9" description="Anti-sway gain k_theta" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/(rad.s)" min="0.0" max="1000.0" start="3.5"/>
    </ScalarVariable>
    <ScalarVariable name="force_source" valueReference="10" description="Force paired with the measured acceleration in the TDE: 1 = applied: F_applied from the plant: right under Gauss-Seidel and Jacobi coupling; 2 = own_output: The controller&apos;s previous output: right only without coupling delay; 3 = none: No force: N_hat = -Lambda a, acceleration feedback alone (for a drive that lags)" causality="parameter" variability="fixed" initial="exact">
      <Integer declaredType="ForceSource" min="1" max="3" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="wu_k_d" valueReference="11" description="Wu et al.: k_d" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="1000000.0" start="3.2"/>
    </ScalarVariable>
    <ScalarVariable name="wu_k_E" valueReference="12" description="Wu et al.: k_E" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-6" max="1000000.0" start="1.4"/>
    </ScalarVariable>
    <ScalarVariable name="wu_k_p" valueReference="13" description="Wu et al.: k_p" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="1e-6" max="1000000.0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="wu_lambda" valueReference="14" description="Wu et al.: lambda" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="1e-6" max="1000000.0" start="1.8"/>
    </ScalarVariable>
    <ScalarVariable name="wu_reading" valueReference="15" description="Wu et al.: reading of the garbled printed law: 1 = literal: Every lost sign a minus, brackets as printed (reproduces the paper); 2 = product: Reading R: -k_d k_p xi_dot - k_p xi, xi = x - P_d - lambda int sin(theta) - k_E sin(theta); 3 = split: Reading B: the damping bracket as in literal, then -k_p xi" causality="parameter" variability="fixed" initial="exact">
      <Integer declaredType="WuReading" min="1" max="3" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="lei_k1" valueReference="16" description="Lei et al.: super-twisting gain k1" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1000000.0" start="1.35"/>
    </ScalarVariable>
    <ScalarVariable name="lei_k2" valueReference="17" description="Lei et al.: super-twisting integral gain k2" causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1000000.0" start="1.3"/>
    </ScalarVariable>
    <ScalarVariable name="lei_k_p" valueReference="18" description="Lei et al.: k_p" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s2" min="1e-6" max="1000000.0" start="1.4"/>
    </ScalarVariable>
    <ScalarVariable name="lei_k_d" valueReference="19" description="Lei et al.: k_d" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="1e-6" max="1000000.0" start="2.65"/>
    </ScalarVariable>
    <ScalarVariable name="lei_alpha1" valueReference="20" description="Lei et al.: alpha1" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-6" max="1000.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="lei_alpha2" valueReference="21" description="Lei et al.: alpha2 (negative: the +alpha2 reading)" causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="3.2"/>
    </ScalarVariable>
    <ScalarVariable name="lei_reading" valueReference="22" description="Lei et al.: reading of the garbled printed law: 1 = gains_on_cart: k_p, k_d on the cart terms only (closest to the paper); 2 = gains_on_chi: k_p, k_d on chi and its rate (reading R)" causality="parameter" variability="fixed" initial="exact">
      <Integer declaredType="LeiReading" min="1" max="2" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="M_nom" valueReference="23" description="Baselines&apos; nominal cart mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="1000000.0" start="24.0"/>
    </ScalarVariable>
    <ScalarVariable name="m_nom" valueReference="24" description="Baselines&apos; nominal payload mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="0.001" max="1000000.0" start="8.0"/>
    </ScalarVariable>
    <ScalarVariable name="L_nom" valueReference="25" description="Baselines&apos; nominal cable length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.01" max="1000.0" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="g_nom" valueReference="26" description="Baselines&apos; nominal gravity" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.01" max="1000.0" start="9.8"/>
    </ScalarVariable>
    <ScalarVariable name="limit_force" valueReference="27" description="Limit the force to |F| &lt;= F_max (off by default, as in the paper)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="F_max" valueReference="28" description="Force limit F_max, when limit_force is on" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="0.001" max="1000000000.0" start="1000.0"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="30" description="Cart position" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="31" description="Cart velocity" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta" valueReference="32" description="Swing angle" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="omega" valueReference="33" description="Swing rate" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="deg/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="F_applied" valueReference="34" description="Force the plant applied over its last step" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="F" valueReference="40" description="Force on the cart, held until the next step" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="x_ref" valueReference="41" description="Reference position x_r (P_d for the baselines)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="e" valueReference="42" description="Tracking error e = x - x_r" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="s" valueReference="43" description="Sliding variable s (Wu: xi; Lei: its surface)" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="N_hat" valueReference="44" description="Lumped-disturbance estimate (TDE, filtered if tau_N &gt; 0; Lei: its integral term)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="estimator" valueReference="50" description="Where v and omega come from (all laws): 1 = measured: v and omega from the inputs (velocity sensors; the paper&apos;s setting); 2 = kalman: Kalman filter on x and theta alone (v and omega inputs ignored); 3 = levant: Levant&apos;s robust exact differentiator on x and theta alone (v and omega inputs ignored)" causality="parameter" variability="fixed" initial="exact">
      <Integer declaredType="Estimator" min="1" max="3" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="kf_q_x" valueReference="51" description="Kalman: jerk spectral density of the cart" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2/s5" min="1e-12" max="1000000000000.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="kf_q_theta" valueReference="52" description="Kalman: angular jerk spectral density of the swing" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad2/s5" min="1e-12" max="1000000000000.0" start="50.0"/>
    </ScalarVariable>
    <ScalarVariable name="kf_sigma_x" valueReference="53" description="Kalman: standard deviation of the x measurement" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-9" max="1.0" start="0.0002"/>
    </ScalarVariable>
    <ScalarVariable name="kf_sigma_theta" valueReference="54" description="Kalman: standard deviation of the theta measurement" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="1e-9" max="1.0" start="0.00175"/>
    </ScalarVariable>
    <ScalarVariable name="levant_L_x" valueReference="55" description="Levant: bound of the cart&apos;s third derivative" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s3" min="1e-9" max="1000000000.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="levant_L_theta" valueReference="56" description="Levant: bound of the swing angle&apos;s third derivative" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s3" min="1e-9" max="1000000000.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="switching" valueReference="57" description="TDE-SMC switching function in eq. (18): 1 = sign: sgn(s), eq. (18) as printed; 2 = sat: sat(s/phi): linear inside the boundary layer; 3 = tanh: tanh(s/phi)" causality="parameter" variability="fixed" initial="exact">
      <Integer declaredType="Switching" min="1" max="3" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="phi" valueReference="58" description="TDE-SMC boundary-layer width of sat and tanh" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="1e-9" max="1000.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="tau_N" valueReference="59" description="TDE-SMC: time constant of the low-pass filter on the estimate (0: none)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="theta_washout" valueReference="60" description="Wash-out time constant of the anti-sway integral (0: the paper&apos;s pure integral)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
