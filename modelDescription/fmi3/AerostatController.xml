<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AerostatController" instantiationToken="{73590b8b-6412-fe1b-f0c8-2d442901cb6e}" description="Fault-tolerant tracking controller of the multi-vectored-propeller aerostat (Chen et al. 2022): thrust-offset observer, PID, fault compensation and pinv or Clarabel allocation, sampled every Ts at the communication points" generationTool="aerostat-ftc fmu crate (FMI 3.0 through fmi-export)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="AerostatController" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="false" canSerializeFMUState="false" canBeInstantiatedOnlyOncePerProcess="false" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.m.s"><BaseUnit kg="1" m="2" s="-1"/></Unit>
    <Unit name="N.m.s2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m2"><BaseUnit m="2"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="1/s2"><BaseUnit s="-2"/></Unit>
    <Unit name="1/s3"><BaseUnit s="-3"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="rad" unit="rad"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
    <Float64Type name="1/s2" unit="1/s2"/>
    <Float64Type name="1/s3" unit="1/s3"/>
    <Float64Type name="1/s" unit="1/s"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="kg/m3" unit="kg/m3"/>
    <Float64Type name="m2" unit="m2"/>
    <Float64Type name="N.m.s" unit="N.m.s"/>
    <Float64Type name="N.m.s2" unit="N.m.s2"/>
    <Float64Type name="N.m" unit="N.m"/>
    <EnumerationType name="AllocatorMode" description="Control allocation method">
      <Item name="pinv" value="1" description="Pseudo-inverse, eq (25)-(26), thrust clipped to [0, f_max]"/>
      <Item name="qp" value="2" description="Clarabel second-order-cone programme with thrust limits and known faults"/>
    </EnumerationType>
    <EnumerationType name="Compensation" description="How the estimated faults are compensated">
      <Item name="none" value="1" description="No compensation: the allocator realises U"/>
      <Item name="force" value="2" description="Eq (24): F_des = U - D, fault-free allocation"/>
      <Item name="actuator" value="3" description="F_des = U, the allocator corrects each propeller for its known and estimated faults"/>
    </EnumerationType>
    <EnumerationType name="YawMode" description="How the commanded yaw is chosen (section 4.2.1)">
      <Item name="fixed" value="1" description="psi_c is the setpoint's yaw"/>
      <Item name="toward_target" value="2" description="psi_c = atan2(y_c - y, x_c - x), kept within 1 m of the target"/>
      <Item name="reconfigure" value="3" description="psi_c while the steady demand is attainable there with margin; otherwise the heading where the demand has the most room, rate-limited (see attainable_margin, reconfigured)"/>
    </EnumerationType>
    <EnumerationType name="FaultKnowledge" description="Where the controller's knowledge of the faults comes from">
      <Item name="told" value="1" description="Told through the fault.e, fault.stuck and fault.mu_stuck inputs; thrust offsets from the paper's observer (eq 18-21)"/>
      <Item name="estimated" value="2" description="Estimated by the fault identifier (offsets, losses, stuck angles, wind); no fault input is read"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Lifecycle events: instantiation, initialisation, reset, termination"/>
    <Category name="logStatusWarning" description="Messages with status fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi3Discard"/>
    <Category name="logStatusError" description="Messages with status fmi3Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi3Fatal"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="200.0" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" declaredType="s" description="Simulation time"/>
    <Float64 name="x_c" valueReference="1" description="Target north position x_c (eq 22; paper: -20 m)" causality="input" variability="continuous" declaredType="m" start="-20.0"/>
    <Float64 name="y_c" valueReference="2" description="Target east position y_c (eq 22; paper: -10 m)" causality="input" variability="continuous" declaredType="m" start="-10.0"/>
    <Float64 name="z_c" valueReference="3" description="Target down position z_c (eq 22; paper: 30 m)" causality="input" variability="continuous" declaredType="m" start="30.0"/>
    <Float64 name="psi_c" valueReference="4" description="Target yaw psi_c (eq 22; paper: 0)" causality="input" variability="continuous" declaredType="rad" start="0.0"/>
    <Float64 name="x" valueReference="5" description="Measured (plant output `x`): North position x (inertial, z down)" causality="input" variability="continuous" declaredType="m" start="0.0"/>
    <Float64 name="y" valueReference="6" description="Measured (plant output `y`): East position y (inertial)" causality="input" variability="continuous" declaredType="m" start="0.0"/>
    <Float64 name="z" valueReference="7" description="Measured (plant output `z`): Down position z (inertial; negative is up)" causality="input" variability="continuous" declaredType="m" start="0.0"/>
    <Float64 name="psi" valueReference="8" description="Measured (plant output `psi`): Yaw angle psi" causality="input" variability="continuous" declaredType="rad" start="0.0"/>
    <Float64 name="u" valueReference="9" description="Measured (plant output `u`): Surge velocity u (body)" causality="input" variability="continuous" declaredType="m/s" start="0.0"/>
    <Float64 name="v" valueReference="10" description="Measured (plant output `v`): Sway velocity v (body)" causality="input" variability="continuous" declaredType="m/s" start="0.0"/>
    <Float64 name="w" valueReference="11" description="Measured (plant output `w`): Heave velocity w (body, down)" causality="input" variability="continuous" declaredType="m/s" start="0.0"/>
    <Float64 name="r" valueReference="12" description="Measured (plant output `r`): Yaw rate r" causality="input" variability="continuous" declaredType="rad/s" start="0.0"/>
    <Float64 name="udot" valueReference="13" description="Measured (plant output `udot`): Body acceleration udot at the current state under the held inputs (eq 2)" causality="input" variability="continuous" declaredType="m/s2" start="0.0"/>
    <Float64 name="vdot" valueReference="14" description="Measured (plant output `vdot`): Body acceleration vdot at the current state under the held inputs (eq 2)" causality="input" variability="continuous" declaredType="m/s2" start="0.0"/>
    <Float64 name="wdot" valueReference="15" description="Measured (plant output `wdot`): Body acceleration wdot at the current state under the held inputs (eq 2)" causality="input" variability="continuous" declaredType="m/s2" start="0.0"/>
    <Float64 name="rdot" valueReference="16" description="Measured (plant output `rdot`): Body acceleration rdot at the current state under the held inputs (eq 2)" causality="input" variability="continuous" declaredType="rad/s2" start="0.0"/>
    <Float64 name="mu" valueReference="17" description="Measured (plant output `mu[i]`): Actual (measured) vectoring angle of propeller i, in (-pi, pi]" causality="input" variability="continuous" declaredType="rad" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fault.e" valueReference="18" description="Known efficiency loss of propeller i (fault detection and isolation): its thrust cone shrinks and the observer scales by 1 - e" causality="input" variability="continuous" min="0.0" max="1.0" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Boolean name="fault.stuck" valueReference="19" description="Propeller i is known to be stuck at fault.mu_stuck[i]" causality="input" variability="discrete" start="false false false false">
      <Dimension start="4"/>
    </Boolean>
    <Float64 name="fault.mu_stuck" valueReference="20" description="Known stuck angle of propeller i (used while fault.stuck[i])" causality="input" variability="continuous" declaredType="rad" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Enumeration name="allocator" valueReference="21" description="Allocation method; may be switched between steps" causality="parameter" variability="tunable" declaredType="AllocatorMode" start="1"/>
    <Enumeration name="compensation" valueReference="22" description="Fault compensation; may be switched between steps" causality="parameter" variability="tunable" declaredType="Compensation" start="2"/>
    <Enumeration name="yaw_mode" valueReference="23" description="Yaw command mode" causality="parameter" variability="fixed" declaredType="YawMode" start="1"/>
    <Float64 name="kp" valueReference="24" description="Proportional gain of eq (22) for x/u (paper, section 4.2.3); tunable" causality="parameter" variability="tunable" declaredType="1/s2" min="0.0" start="0.1 0.1 0.05 1.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="ki" valueReference="25" description="Integral gain of eq (22) for x/u (paper, section 4.2.3); tunable" causality="parameter" variability="tunable" declaredType="1/s3" min="0.0" start="0.0 0.0 0.0 0.05">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="kd" valueReference="26" description="Derivative gain of eq (22) for x/u (paper, section 4.2.3); tunable" causality="parameter" variability="tunable" declaredType="1/s" min="0.0" start="1.0 1.0 1.0 2.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="P" valueReference="27" description="Observer gain P of eq (18) for the thrust offset of propeller i (paper: 0.1)" causality="parameter" variability="fixed" declaredType="1/s" min="0.0" start="0.1 0.1 0.1 0.1">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="observer_threshold" valueReference="28" description="Singular-value threshold of the observer's solve: directions of T S_f below it are frozen" causality="parameter" variability="fixed" min="0.0" start="0.05"/>
    <Float64 name="w_alloc" valueReference="29" description="Allocation weight W of axis Fx; tunable, not all zero" causality="parameter" variability="tunable" min="0.0" start="1.0 1.0 1.0 1.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="Ts" valueReference="30" description="Controller sample period; masters should step the controller with h = Ts" causality="parameter" variability="fixed" declaredType="s" min="0.0" start="0.01"/>
    <Enumeration name="fault_knowledge" valueReference="31" description="Where the fault knowledge comes from: told (the fault.* inputs and the paper's observer) or estimated (the fault identifier; no fault.* input is read)" causality="parameter" variability="fixed" declaredType="FaultKnowledge" start="2"/>
    <Float64 name="accel_noise_assumed" valueReference="32" description="Accelerometer noise the fault identifier assumes (a weighting of each sample against the faults' drift; keep it at or above the actual noise)" causality="parameter" variability="fixed" declaredType="m/s2" min="1e-6" start="0.02"/>
    <Float64 name="excitation_budget" valueReference="33" description="Largest change of any propeller's force the identifier's null-space excitation may make with qp (0 turns it off; the net force is unchanged)" causality="parameter" variability="fixed" declaredType="N" min="0.0" start="1.0"/>
    <Float64 name="m" valueReference="34" description="Mass m (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg" min="0.0" start="72.0"/>
    <Float64 name="m11" valueReference="35" description="Added mass along x, m11 (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg" min="0.0" start="10.8147"/>
    <Float64 name="m22" valueReference="36" description="Added mass along y, m22 (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg" min="0.0" start="10.8147"/>
    <Float64 name="m33" valueReference="37" description="Added mass along z, m33 (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg" min="0.0" start="38.9521"/>
    <Float64 name="m66" valueReference="38" description="Added yaw inertia m66 (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0.0" start="0.0"/>
    <Float64 name="Iz" valueReference="39" description="Yaw moment of inertia Iz (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0.0" start="34.5941"/>
    <Float64 name="Rp" valueReference="40" description="Propeller arm Rp, enters T of eq 4 (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="m" min="0.0" start="2.81"/>
    <Float64 name="f_max" valueReference="41" description="Largest commanded thrust of one propeller (section 2.3) (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="N" min="0.0" start="20.0"/>
    <Float64 name="g" valueReference="42" description="Gravitational acceleration (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="m/s2" min="0.0" start="9.81"/>
    <Float64 name="buoyancy" valueReference="43" description="Buoyancy B, upward (default m g: neutral) (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="N" min="0.0" start="706.32"/>
    <Float64 name="rho" valueReference="44" description="Air density (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg/m3" min="0.0" start="1.225"/>
    <Float64 name="cd_h" valueReference="45" description="Horizontal drag coefficient of the hull (the controller's nominal model)" causality="parameter" variability="fixed" min="0.0" start="0.3"/>
    <Float64 name="area_h" valueReference="46" description="Horizontal drag reference area (side silhouette) (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="m2" min="0.0" start="14.883797851206218"/>
    <Float64 name="cd_v" valueReference="47" description="Vertical drag coefficient of the hull (the controller's nominal model)" causality="parameter" variability="fixed" min="0.0" start="0.3"/>
    <Float64 name="area_v" valueReference="48" description="Vertical drag reference area (plan-view disc) (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="m2" min="0.0" start="24.806329752010367"/>
    <Float64 name="c_r1" valueReference="49" description="Linear yaw damping (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="N.m.s" min="0.0" start="0.5393957843651835"/>
    <Float64 name="c_r2" valueReference="50" description="Quadratic yaw damping (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="N.m.s2" min="0.0" start="5.393957843651835"/>
    <Float64 name="f_cmd" valueReference="51" description="Thrust command of propeller i (eq 26 or the qp allocator), in [0, f_max]" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="mu_cmd" valueReference="52" description="Vectoring-angle command of propeller i (eq 26), in (-pi, pi]" causality="output" variability="continuous" declaredType="rad">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="d_hat" valueReference="53" description="Thrust-offset estimate of propeller i after this sample's observer update (eq 20)" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="D[1]" valueReference="54" description="Estimated fault force of axis Fx (eq 21), with the measured angles" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="D[2]" valueReference="55" description="Estimated fault force of axis Fy (eq 21), with the measured angles" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="D[3]" valueReference="56" description="Estimated fault force of axis Fz (eq 21), with the measured angles" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="D[4]" valueReference="57" description="Estimated fault force of axis Mpsi (eq 21), with the measured angles" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="U[1]" valueReference="58" description="PID force of axis Fx in body axes (eq 23)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="U[2]" valueReference="59" description="PID force of axis Fy in body axes (eq 23)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="U[3]" valueReference="60" description="PID force of axis Fz in body axes (eq 23)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="U[4]" valueReference="61" description="PID force of axis Mpsi in body axes (eq 23)" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="F_des[1]" valueReference="62" description="Demanded force of axis Fx handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="F_des[2]" valueReference="63" description="Demanded force of axis Fy handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="F_des[3]" valueReference="64" description="Demanded force of axis Fz handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="F_des[4]" valueReference="65" description="Demanded force of axis Mpsi handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="alloc_error" valueReference="66" description="Weighted allocation error sqrt((T y - F_des)' W (T y - F_des)) of the command" causality="output" variability="continuous"/>
    <Int32 name="alloc_status" valueReference="67" description="How the allocation was obtained: 0 exact (qp, unconstrained optimum feasible), 1 solved (qp, Clarabel), 2 fallback (qp, scaled pinv after a solver failure), 3 pinv; -1 no sample yet" causality="output" variability="discrete"/>
    <Int32 name="alloc_iterations" valueReference="68" description="Clarabel iterations of the allocation (0 for exact and pinv)" causality="output" variability="discrete"/>
    <Boolean name="saturated" valueReference="69" description="A thrust limit binds: a command was clipped or a thrust cone is active" causality="output" variability="discrete"/>
    <Float64 name="dmu_meas" valueReference="70" description="Measured angle offset of propeller i: mu[i] minus the last angle command, wrapped (0 at the first sample)" causality="output" variability="continuous" declaredType="rad">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="observer_sigma_min" valueReference="71" description="Smallest singular value of T S_f(mu) diag(1 - e) in the observer's solve; directions below observer_threshold are frozen (0 at the first sample, when nothing is observed yet)" causality="output" variability="continuous"/>
    <Float64 name="e_hat" valueReference="72" description="Efficiency-loss estimate of propeller i (told: the fault.e input)" causality="output" variability="continuous">
      <Dimension start="4"/>
    </Float64>
    <Boolean name="stuck_hat" valueReference="73" description="Propeller i is taken as stuck (estimated: its measured angle does not follow its command)" causality="output" variability="discrete">
      <Dimension start="4"/>
    </Boolean>
    <Float64 name="mu_stuck_hat" valueReference="74" description="Stuck angle of propeller i while stuck_hat[i], else its measured angle" causality="output" variability="continuous" declaredType="rad">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="wind_hat_x" valueReference="75" description="Wind estimate along inertial x (0 when told: nothing is estimated of it)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="wind_hat_y" valueReference="76" description="Wind estimate along inertial y (0 when told: nothing is estimated of it)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="wind_hat_z" valueReference="77" description="Wind estimate along inertial z (0 when told: nothing is estimated of it)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="d_hat_std" valueReference="78" description="Standard deviation of d_hat[i], at most the identifier's prior (5 N): at the prior nothing is known of it (told: the observer gives none, the prior)" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="e_hat_std" valueReference="79" description="Standard deviation of e_hat[i], at most the prior (0.05): at the prior nothing is known of it (told: 0)" causality="output" variability="continuous">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="wind_hat_std_x" valueReference="80" description="Standard deviation of wind_hat_x, at most the prior (3 m/s horizontally, 0.5 m/s vertically)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="wind_hat_std_y" valueReference="81" description="Standard deviation of wind_hat_y, at most the prior (3 m/s horizontally, 0.5 m/s vertically)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="wind_hat_std_z" valueReference="82" description="Standard deviation of wind_hat_z, at most the prior (3 m/s horizontally, 0.5 m/s vertically)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="stuck_evidence" valueReference="83" description="Commanded angle travel that propeller i's measured angle has not followed since it last moved (0 for a servo seen moving; told: 0)" causality="output" variability="continuous" declaredType="rad">
      <Dimension start="4"/>
    </Float64>
    <Int32 name="alloc_solver_builds" valueReference="84" description="Clarabel solvers the qp allocator has built since instantiation: one at its first solver call, then one per change of the set of stuck propellers or floor cuts (0 with pinv)" causality="output" variability="discrete"/>
    <Float64 name="reconfigure_enter_margin" valueReference="85" description="yaw_mode = reconfigure gives up the yaw setpoint when the steady demand's attainable margin at psi_c falls below this" causality="parameter" variability="fixed" min="1.0" start="1.2"/>
    <Float64 name="reconfigure_exit_margin" valueReference="86" description="... and returns to psi_c when the margin there is back at or above this (at least reconfigure_enter_margin: the hysteresis)" causality="parameter" variability="fixed" min="1.0" start="1.5"/>
    <Float64 name="heading_rate_max" valueReference="87" description="Largest rate of the yaw command with yaw_mode = reconfigure (setpoint yaw changes are followed at this rate too)" causality="parameter" variability="fixed" declaredType="rad/s" min="0.0" start="0.5"/>
    <Float64 name="reconfigure_demand_tau" valueReference="88" description="Time constant of the filters of the heading demand (the PID force) and of the closing speed" causality="parameter" variability="fixed" declaredType="s" min="0.0" start="2.0"/>
    <Float64 name="stalemate_time" valueReference="89" description="A demand unattainable at the commanded heading while the aerostat does not close on its target for this long is a stalemate: the heading rule engages" causality="parameter" variability="fixed" declaredType="s" min="0.0" start="20.0"/>
    <Float64 name="stalemate_closing_speed" valueReference="90" description="Closing speed on the target below which the aerostat counts as not closing" causality="parameter" variability="fixed" declaredType="m/s" min="0.0" start="0.05"/>
    <Float64 name="arrival_radius" valueReference="91" description="Within this distance of the target no stalemate is declared (a latched one stays until the setpoint moves) and an engaged rule holds its heading" causality="parameter" variability="fixed" declaredType="m" min="0.0" start="2.0"/>
    <Float64 name="attainable_margin" valueReference="92" description="yaw_mode = reconfigure: margin of the steady demand (weight minus buoyancy, the believed wind's drag, the PID's integral force) at the commanded heading for the believed faults; above 1 the propellers can hold the aerostat at rest there. -1 in the other yaw modes (not computed); 0 before the first sample" causality="output" variability="continuous"/>
    <Boolean name="reconfigured" valueReference="93" description="yaw_mode = reconfigure: the yaw setpoint is given up (unattainable demand at psi_c, or a stalemate)" causality="output" variability="discrete"/>
    <Boolean name="stalemate" valueReference="94" description="A stalemate is latched (until the setpoint moves): the demand was unattainable and the aerostat did not close on its target for stalemate_time" causality="output" variability="discrete"/>
    <Float64 name="psi_cmd" valueReference="95" description="The yaw the PID tracked this sample: psi_c, the bearing (toward_target) or the reconfigured heading (0 before the first sample)" causality="output" variability="continuous" declaredType="rad"/>
    <Int32 name="command_delay" valueReference="96" description="Samples between issuing a command and the first measurement that shows it, beyond the period it is held: 0 when the plant applies each command from the communication point where it is read (a Gauss-Seidel master at h = Ts), 1 under a Jacobi master such as Ecos or fmpy.ssp (the plant applies the command of the previous macro step). The observer, the identifier and the measured angle offsets pair each measurement with the command that acted; 0 to 8" causality="parameter" variability="fixed" start="0"/>
    <Float64 name="mu_rate_max" valueReference="97" description="Largest angular rate of each vectoring servo, &gt; 0; INF (the default) is the paper's instantaneous actuator (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="rad/s" min="0.0" max="INF" start="INF"/>
    <Float64 name="servo_tau" valueReference="98" description="Time constant of each vectoring servo's first-order lag; 0 (the default) is no lag (the controller's nominal model)" causality="parameter" variability="fixed" declaredType="s" min="0.0" start="0.0"/>
    <Float64 name="turn_weight" valueReference="99" description="Weight of qp's penalty on angle change (the squared force component across each propeller's previous direction, N^-2 relative to the axis weights); 0 is off" causality="parameter" variability="fixed" min="0.0" start="0.0"/>
    <Boolean name="turn_limited" valueReference="100" description="qp: propeller i's angle command turned by the full mu_rate_max Ts this sample, or was held because the rate allows no turn" causality="output" variability="discrete">
      <Dimension start="4"/>
    </Boolean>
    <Float64 name="reconfigure_yaw_priority" valueReference="101" description="yaw_mode = reconfigure multiplies the allocation weight of Mpsi (w_alloc[4]) by this, so that an unattainable demand still gets the yaw moment that turns the hull to the chosen heading" causality="parameter" variability="fixed" min="1.0" start="100.0"/>
    <Float64 name="reconfigure_correction_force" valueReference="102" description="yaw_mode = reconfigure counts the steady demand as held at a heading only if the propellers can also add this much force in every horizontal direction (eight probes); 0 turns the reserve off" causality="parameter" variability="fixed" declaredType="N" min="0.0" start="10.0"/>
    <Int32 name="allocator_code" valueReference="103" description="`allocator` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `allocator` in force; 1 = pinv, 2 = qp select that item and take precedence over `allocator`" causality="parameter" variability="tunable" min="0" max="2" start="0"/>
    <Int32 name="compensation_code" valueReference="104" description="`compensation` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `compensation` in force; 1 = none, 2 = force, 3 = actuator select that item and take precedence over `compensation`" causality="parameter" variability="tunable" min="0" max="3" start="0"/>
    <Int32 name="yaw_mode_code" valueReference="105" description="`yaw_mode` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `yaw_mode` in force; 1 = fixed, 2 = toward_target, 3 = reconfigure select that item and take precedence over `yaw_mode`" causality="parameter" variability="fixed" min="0" max="3" start="0"/>
    <Int32 name="fault_knowledge_code" valueReference="106" description="`fault_knowledge` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `fault_knowledge` in force; 1 = told, 2 = estimated select that item and take precedence over `fault_knowledge`" causality="parameter" variability="fixed" min="0" max="2" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="51" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20"/>
    <Output valueReference="52" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20"/>
    <Output valueReference="53" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18"/>
    <Output valueReference="54" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18"/>
    <Output valueReference="55" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18"/>
    <Output valueReference="56" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18"/>
    <Output valueReference="57" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18"/>
    <Output valueReference="58" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
    <Output valueReference="59" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
    <Output valueReference="60" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
    <Output valueReference="61" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
    <Output valueReference="62" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18"/>
    <Output valueReference="63" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18"/>
    <Output valueReference="64" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18"/>
    <Output valueReference="65" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18"/>
    <Output valueReference="66" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20"/>
    <Output valueReference="67" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20"/>
    <Output valueReference="68" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20"/>
    <Output valueReference="69" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20"/>
    <Output valueReference="70" dependencies="17"/>
    <Output valueReference="71" dependencies="17 18"/>
    <Output valueReference="72"/>
    <Output valueReference="73"/>
    <Output valueReference="74"/>
    <Output valueReference="75"/>
    <Output valueReference="76"/>
    <Output valueReference="77"/>
    <Output valueReference="78"/>
    <Output valueReference="79"/>
    <Output valueReference="80"/>
    <Output valueReference="81"/>
    <Output valueReference="82"/>
    <Output valueReference="83"/>
    <Output valueReference="84"/>
    <Output valueReference="92" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20"/>
    <Output valueReference="93" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20"/>
    <Output valueReference="94" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20"/>
    <Output valueReference="95" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20"/>
    <Output valueReference="100" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20"/>
    <InitialUnknown valueReference="51"/>
    <InitialUnknown valueReference="52"/>
    <InitialUnknown valueReference="53"/>
    <InitialUnknown valueReference="54"/>
    <InitialUnknown valueReference="55"/>
    <InitialUnknown valueReference="56"/>
    <InitialUnknown valueReference="57"/>
    <InitialUnknown valueReference="58"/>
    <InitialUnknown valueReference="59"/>
    <InitialUnknown valueReference="60"/>
    <InitialUnknown valueReference="61"/>
    <InitialUnknown valueReference="62"/>
    <InitialUnknown valueReference="63"/>
    <InitialUnknown valueReference="64"/>
    <InitialUnknown valueReference="65"/>
    <InitialUnknown valueReference="66"/>
    <InitialUnknown valueReference="67"/>
    <InitialUnknown valueReference="68"/>
    <InitialUnknown valueReference="69"/>
    <InitialUnknown valueReference="70"/>
    <InitialUnknown valueReference="71"/>
    <InitialUnknown valueReference="72"/>
    <InitialUnknown valueReference="73"/>
    <InitialUnknown valueReference="74"/>
    <InitialUnknown valueReference="75"/>
    <InitialUnknown valueReference="76"/>
    <InitialUnknown valueReference="77"/>
    <InitialUnknown valueReference="78"/>
    <InitialUnknown valueReference="79"/>
    <InitialUnknown valueReference="80"/>
    <InitialUnknown valueReference="81"/>
    <InitialUnknown valueReference="82"/>
    <InitialUnknown valueReference="83"/>
    <InitialUnknown valueReference="84"/>
    <InitialUnknown valueReference="92"/>
    <InitialUnknown valueReference="93"/>
    <InitialUnknown valueReference="94"/>
    <InitialUnknown valueReference="95"/>
    <InitialUnknown valueReference="100"/>
  </ModelStructure>
</fmiModelDescription>
