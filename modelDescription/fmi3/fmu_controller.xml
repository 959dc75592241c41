<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="CraneController" instantiationToken="{4cbb9993-20cb-e3d9-95a2-014d6233ef28}" description="Anti-sway crane controller: TDE-SMC with trajectory planner (Lin &amp; Wu 2026), Wu and Lei baselines" version="0.1.0" generationTool="crane-fmu" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="fmu_controller" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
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
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="1/s" unit="1/s"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="m/(rad.s)" unit="m/(rad.s)"/>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="1/s2" unit="1/s2"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="rad" unit="rad" displayUnit="deg"/>
    <Float64Type name="rad/s" unit="rad/s" displayUnit="deg/s"/>
    <Float64Type name="m2/s5" unit="m2/s5"/>
    <Float64Type name="rad2/s5" unit="rad2/s5"/>
    <Float64Type name="m/s3" unit="m/s3"/>
    <Float64Type name="rad/s3" unit="rad/s3"/>
    <Int32Type name="Law" description="1 = tde_smc: Proposed: time-delay estimation + sliding mode, eq. (18); 2 = wu: Wu et al., nominal model; 3 = lei: Lei et al., nominal model (not reproduced: docs/baselines.md)" min="1" max="3"/>
    <Int32Type name="ForceSource" description="1 = applied: F_applied from the plant: right under Gauss-Seidel and Jacobi coupling; 2 = own_output: The controller&apos;s previous output: right only without coupling delay; 3 = none: No force: N_hat = -Lambda a, acceleration feedback alone (for a drive that lags)" min="1" max="3"/>
    <Int32Type name="WuReading" description="1 = literal: Every lost sign a minus, brackets as printed (reproduces the paper); 2 = product: Reading R: -k_d k_p xi_dot - k_p xi, xi = x - P_d - lambda int sin(theta) - k_E sin(theta); 3 = split: Reading B: the damping bracket as in literal, then -k_p xi" min="1" max="3"/>
    <Int32Type name="LeiReading" description="1 = gains_on_cart: k_p, k_d on the cart terms only (closest to the paper); 2 = gains_on_chi: k_p, k_d on chi and its rate (reading R)" min="1" max="2"/>
    <Int32Type name="Estimator" description="1 = measured: v and omega from the inputs (velocity sensors; the paper&apos;s setting); 2 = kalman: Kalman filter on x and theta alone (v and omega inputs ignored); 3 = levant: Levant&apos;s robust exact differentiator on x and theta alone (v and omega inputs ignored)" min="1" max="3"/>
    <Int32Type name="Switching" description="1 = sign: sgn(s), eq. (18) as printed; 2 = sat: sat(s/phi): linear inside the boundary layer; 3 = tanh: tanh(s/phi)" min="1" max="3"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: refused calls and values, failed steps (always logged)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logCalls" description="Every FMI call by name (debug; on only when fmi2SetDebugLogging or fmi3SetDebugLogging enables it)"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="65535" description="Simulation time" causality="independent" variability="continuous"/>
    <Int32 name="law" valueReference="0" description="Control law: 1 = tde_smc: Proposed: time-delay estimation + sliding mode, eq. (18); 2 = wu: Wu et al., nominal model; 3 = lei: Lei et al., nominal model (not reproduced: docs/baselines.md)" causality="parameter" variability="fixed" initial="exact" declaredType="Law" min="1" max="3" start="1"/>
    <Float64 name="Lambda" valueReference="1" description="TDE gain Lambda, stable for 0 &lt; Lambda &lt; 2 M_act (Lemma 1; the declared max is twice the plant&apos;s largest cart mass M)" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="0.001" max="2000000.0" start="35.0"/>
    <Float64 name="k_x" valueReference="2" description="Sliding-surface gain k_x" causality="parameter" variability="fixed" initial="exact" declaredType="1/s" min="1e-6" max="1000000.0" start="10.0"/>
    <Float64 name="eta" valueReference="3" description="Switching gain eta" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" min="0.0" max="1000000.0" start="2.0"/>
    <Float64 name="k" valueReference="4" description="Reaching-law gain k" causality="parameter" variability="fixed" initial="exact" declaredType="1/s" min="1e-6" max="1000000.0" start="40.0"/>
    <Float64 name="P_d" valueReference="5" description="Target position P_d (all laws)" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="-1000000.0" max="1000000.0" start="3.0"/>
    <Float64 name="k_v" valueReference="6" description="Trajectory velocity coefficient k_v" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" min="1e-6" max="1000.0" start="1.2"/>
    <Float64 name="k_a" valueReference="7" description="Trajectory acceleration coefficient k_a" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" min="1e-6" max="1000.0" start="0.8"/>
    <Float64 name="epsilon" valueReference="8" description="Trajectory start shift epsilon &gt; 0 (paper: 0.1; 4 reproduces its settling times)" causality="parameter" variability="fixed" initial="exact" min="1e-6" max="1000.0" start="0.1"/>
    <Float64 name="k_theta" valueReference="9" description="Anti-sway gain k_theta" causality="parameter" variability="fixed" initial="exact" declaredType="m/(rad.s)" min="0.0" max="1000.0" start="3.5"/>
    <Int32 name="force_source" valueReference="10" description="Force paired with the measured acceleration in the TDE: 1 = applied: F_applied from the plant: right under Gauss-Seidel and Jacobi coupling; 2 = own_output: The controller&apos;s previous output: right only without coupling delay; 3 = none: No force: N_hat = -Lambda a, acceleration feedback alone (for a drive that lags)" causality="parameter" variability="fixed" initial="exact" declaredType="ForceSource" min="1" max="3" start="1"/>
    <Float64 name="wu_k_d" valueReference="11" description="Wu et al.: k_d" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="1e-6" max="1000000.0" start="3.2"/>
    <Float64 name="wu_k_E" valueReference="12" description="Wu et al.: k_E" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="1e-6" max="1000000.0" start="1.4"/>
    <Float64 name="wu_k_p" valueReference="13" description="Wu et al.: k_p" causality="parameter" variability="fixed" initial="exact" declaredType="1/s2" min="1e-6" max="1000000.0" start="0.3"/>
    <Float64 name="wu_lambda" valueReference="14" description="Wu et al.: lambda" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" min="1e-6" max="1000000.0" start="1.8"/>
    <Int32 name="wu_reading" valueReference="15" description="Wu et al.: reading of the garbled printed law: 1 = literal: Every lost sign a minus, brackets as printed (reproduces the paper); 2 = product: Reading R: -k_d k_p xi_dot - k_p xi, xi = x - P_d - lambda int sin(theta) - k_E sin(theta); 3 = split: Reading B: the damping bracket as in literal, then -k_p xi" causality="parameter" variability="fixed" initial="exact" declaredType="WuReading" min="1" max="3" start="1"/>
    <Float64 name="lei_k1" valueReference="16" description="Lei et al.: super-twisting gain k1" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000.0" start="1.35"/>
    <Float64 name="lei_k2" valueReference="17" description="Lei et al.: super-twisting integral gain k2" causality="parameter" variability="fixed" initial="exact" min="0.0" max="1000000.0" start="1.3"/>
    <Float64 name="lei_k_p" valueReference="18" description="Lei et al.: k_p" causality="parameter" variability="fixed" initial="exact" declaredType="1/s2" min="1e-6" max="1000000.0" start="1.4"/>
    <Float64 name="lei_k_d" valueReference="19" description="Lei et al.: k_d" causality="parameter" variability="fixed" initial="exact" declaredType="1/s" min="1e-6" max="1000000.0" start="2.65"/>
    <Float64 name="lei_alpha1" valueReference="20" description="Lei et al.: alpha1" causality="parameter" variability="fixed" initial="exact" min="1e-6" max="1000.0" start="1.0"/>
    <Float64 name="lei_alpha2" valueReference="21" description="Lei et al.: alpha2 (negative: the +alpha2 reading)" causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="3.2"/>
    <Int32 name="lei_reading" valueReference="22" description="Lei et al.: reading of the garbled printed law: 1 = gains_on_cart: k_p, k_d on the cart terms only (closest to the paper); 2 = gains_on_chi: k_p, k_d on chi and its rate (reading R)" causality="parameter" variability="fixed" initial="exact" declaredType="LeiReading" min="1" max="2" start="1"/>
    <Float64 name="M_nom" valueReference="23" description="Baselines&apos; nominal cart mass" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="0.001" max="1000000.0" start="24.0"/>
    <Float64 name="m_nom" valueReference="24" description="Baselines&apos; nominal payload mass" causality="parameter" variability="fixed" initial="exact" declaredType="kg" min="0.001" max="1000000.0" start="8.0"/>
    <Float64 name="L_nom" valueReference="25" description="Baselines&apos; nominal cable length" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="0.01" max="1000.0" start="1.2"/>
    <Float64 name="g_nom" valueReference="26" description="Baselines&apos; nominal gravity" causality="parameter" variability="fixed" initial="exact" declaredType="m/s2" min="0.01" max="1000.0" start="9.8"/>
    <Boolean name="limit_force" valueReference="27" description="Limit the force to |F| &lt;= F_max (off by default, as in the paper)" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="F_max" valueReference="28" description="Force limit F_max, when limit_force is on" causality="parameter" variability="fixed" initial="exact" declaredType="N" min="0.001" max="1000000000.0" start="1000.0"/>
    <Float64 name="x" valueReference="30" description="Cart position" causality="input" variability="continuous" declaredType="m" start="0.0"/>
    <Float64 name="v" valueReference="31" description="Cart velocity" causality="input" variability="continuous" declaredType="m/s" start="0.0"/>
    <Float64 name="theta" valueReference="32" description="Swing angle" causality="input" variability="continuous" declaredType="rad" start="0.0"/>
    <Float64 name="omega" valueReference="33" description="Swing rate" causality="input" variability="continuous" declaredType="rad/s" start="0.0"/>
    <Float64 name="F_applied" valueReference="34" description="Force the plant applied over its last step" causality="input" variability="continuous" declaredType="N" start="0.0"/>
    <Float64 name="F" valueReference="40" description="Force on the cart, held until the next step" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Float64 name="x_ref" valueReference="41" description="Reference position x_r (P_d for the baselines)" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="e" valueReference="42" description="Tracking error e = x - x_r" causality="output" variability="continuous" initial="calculated" declaredType="m"/>
    <Float64 name="s" valueReference="43" description="Sliding variable s (Wu: xi; Lei: its surface)" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="N_hat" valueReference="44" description="Lumped-disturbance estimate (TDE, filtered if tau_N &gt; 0; Lei: its integral term)" causality="output" variability="continuous" initial="calculated" declaredType="N"/>
    <Int32 name="estimator" valueReference="50" description="Where v and omega come from (all laws): 1 = measured: v and omega from the inputs (velocity sensors; the paper&apos;s setting); 2 = kalman: Kalman filter on x and theta alone (v and omega inputs ignored); 3 = levant: Levant&apos;s robust exact differentiator on x and theta alone (v and omega inputs ignored)" causality="parameter" variability="fixed" initial="exact" declaredType="Estimator" min="1" max="3" start="1"/>
    <Float64 name="kf_q_x" valueReference="51" description="Kalman: jerk spectral density of the cart" causality="parameter" variability="fixed" initial="exact" declaredType="m2/s5" min="1e-12" max="1000000000000.0" start="20.0"/>
    <Float64 name="kf_q_theta" valueReference="52" description="Kalman: angular jerk spectral density of the swing" causality="parameter" variability="fixed" initial="exact" declaredType="rad2/s5" min="1e-12" max="1000000000000.0" start="50.0"/>
    <Float64 name="kf_sigma_x" valueReference="53" description="Kalman: standard deviation of the x measurement" causality="parameter" variability="fixed" initial="exact" declaredType="m" min="1e-9" max="1.0" start="0.0002"/>
    <Float64 name="kf_sigma_theta" valueReference="54" description="Kalman: standard deviation of the theta measurement" causality="parameter" variability="fixed" initial="exact" declaredType="rad" min="1e-9" max="1.0" start="0.00175"/>
    <Float64 name="levant_L_x" valueReference="55" description="Levant: bound of the cart&apos;s third derivative" causality="parameter" variability="fixed" initial="exact" declaredType="m/s3" min="1e-9" max="1000000000.0" start="20.0"/>
    <Float64 name="levant_L_theta" valueReference="56" description="Levant: bound of the swing angle&apos;s third derivative" causality="parameter" variability="fixed" initial="exact" declaredType="rad/s3" min="1e-9" max="1000000000.0" start="100.0"/>
    <Int32 name="switching" valueReference="57" description="TDE-SMC switching function in eq. (18): 1 = sign: sgn(s), eq. (18) as printed; 2 = sat: sat(s/phi): linear inside the boundary layer; 3 = tanh: tanh(s/phi)" causality="parameter" variability="fixed" initial="exact" declaredType="Switching" min="1" max="3" start="1"/>
    <Float64 name="phi" valueReference="58" description="TDE-SMC boundary-layer width of sat and tanh" causality="parameter" variability="fixed" initial="exact" declaredType="m/s" min="1e-9" max="1000.0" start="0.05"/>
    <Float64 name="tau_N" valueReference="59" description="TDE-SMC: time constant of the low-pass filter on the estimate (0: none)" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="theta_washout" valueReference="60" description="Wash-out time constant of the anti-sway integral (0: the paper&apos;s pure integral)" causality="parameter" variability="fixed" initial="exact" declaredType="s" min="0.0" max="10000.0" start="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="41" dependencies=""/>
    <Output valueReference="42" dependencies=""/>
    <Output valueReference="43" dependencies=""/>
    <Output valueReference="44" dependencies=""/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
  </ModelStructure>
</fmiModelDescription>
