<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AerostatFTC" instantiationToken="{233e2d84-0813-b8ae-c7f6-5856869649ea}" description="Fault-tolerant tracking control of the multi-vectored-propeller aerostat (Chen et al. 2022), closed loop: plant with faulty propellers, thrust-offset observer, PID, compensation and pinv or Clarabel allocation sampled every Ts; the default experiment is the paper's 200 s tracking run" generationTool="aerostat-ftc fmu crate (FMI 3.0 through fmi-export)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="AerostatFTC" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="false" canSerializeFMUState="false" canBeInstantiatedOnlyOncePerProcess="false" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64Type name="N" unit="N"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="kg/m3" unit="kg/m3"/>
    <Float64Type name="m2" unit="m2"/>
    <Float64Type name="N.m.s" unit="N.m.s"/>
    <Float64Type name="N.m.s2" unit="N.m.s2"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="1/s2" unit="1/s2"/>
    <Float64Type name="1/s3" unit="1/s3"/>
    <Float64Type name="1/s" unit="1/s"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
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
    <Float64 name="fault.df" valueReference="5" description="Thrust offset fault of propeller i (eq 10), added to the clipped thrust" causality="input" variability="continuous" declaredType="N" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fault.dmu" valueReference="6" description="Angle offset fault of propeller i (eq 10), ignored while stuck" causality="input" variability="continuous" declaredType="rad" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fault.e" valueReference="7" description="Efficiency loss of propeller i (eq 12): fraction of thrust lost, 0 healthy" causality="input" variability="continuous" min="0.0" max="1.0" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Boolean name="fault.stuck" valueReference="8" description="Propeller i's vectoring angle is stuck at fault.mu_stuck (eq 12)" causality="input" variability="discrete" start="false false false false">
      <Dimension start="4"/>
    </Boolean>
    <Float64 name="fault.mu_stuck" valueReference="9" description="Angle at which propeller i is stuck while fault.stuck[i]" causality="input" variability="continuous" declaredType="rad" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="wind_x" valueReference="10" description="Wind velocity along inertial x (the drag acts on the airspeed)" causality="input" variability="continuous" declaredType="m/s" start="0.0"/>
    <Float64 name="wind_y" valueReference="11" description="Wind velocity along inertial y (the drag acts on the airspeed)" causality="input" variability="continuous" declaredType="m/s" start="0.0"/>
    <Float64 name="wind_z" valueReference="12" description="Wind velocity along inertial z (the drag acts on the airspeed)" causality="input" variability="continuous" declaredType="m/s" start="0.0"/>
    <Float64 name="m" valueReference="13" description="Mass m (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg" min="0.0" start="72.0"/>
    <Float64 name="m11" valueReference="14" description="Added mass along x, m11 (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg" min="0.0" start="10.8147"/>
    <Float64 name="m22" valueReference="15" description="Added mass along y, m22 (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg" min="0.0" start="10.8147"/>
    <Float64 name="m33" valueReference="16" description="Added mass along z, m33 (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg" min="0.0" start="38.9521"/>
    <Float64 name="m66" valueReference="17" description="Added yaw inertia m66 (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0.0" start="0.0"/>
    <Float64 name="Iz" valueReference="18" description="Yaw moment of inertia Iz (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0.0" start="34.5941"/>
    <Float64 name="Rp" valueReference="19" description="Propeller arm Rp, enters T of eq 4 (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="m" min="0.0" start="2.81"/>
    <Float64 name="f_max" valueReference="20" description="Largest commanded thrust of one propeller (section 2.3) (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="N" min="0.0" start="20.0"/>
    <Float64 name="g" valueReference="21" description="Gravitational acceleration (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="m/s2" min="0.0" start="9.81"/>
    <Float64 name="buoyancy" valueReference="22" description="Buoyancy B, upward (default m g: neutral) (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="N" min="0.0" start="706.32"/>
    <Float64 name="rho" valueReference="23" description="Air density (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="kg/m3" min="0.0" start="1.225"/>
    <Float64 name="cd_h" valueReference="24" description="Horizontal drag coefficient of the hull (plant and the controller's nominal model)" causality="parameter" variability="fixed" min="0.0" start="0.3"/>
    <Float64 name="area_h" valueReference="25" description="Horizontal drag reference area (side silhouette) (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="m2" min="0.0" start="14.883797851206218"/>
    <Float64 name="cd_v" valueReference="26" description="Vertical drag coefficient of the hull (plant and the controller's nominal model)" causality="parameter" variability="fixed" min="0.0" start="0.3"/>
    <Float64 name="area_v" valueReference="27" description="Vertical drag reference area (plan-view disc) (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="m2" min="0.0" start="24.806329752010367"/>
    <Float64 name="c_r1" valueReference="28" description="Linear yaw damping (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="N.m.s" min="0.0" start="0.5393957843651835"/>
    <Float64 name="c_r2" valueReference="29" description="Quadratic yaw damping (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="N.m.s2" min="0.0" start="5.393957843651835"/>
    <Float64 name="h_int" valueReference="30" description="Internal RK4 step inside each communication step (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="s" min="0.0" start="0.001"/>
    <Float64 name="x0" valueReference="31" description="Initial value of North position x (inertial, z down)" causality="parameter" variability="fixed" declaredType="m" start="0.0"/>
    <Float64 name="y0" valueReference="32" description="Initial value of East position y (inertial)" causality="parameter" variability="fixed" declaredType="m" start="0.0"/>
    <Float64 name="z0" valueReference="33" description="Initial value of Down position z (inertial; negative is up)" causality="parameter" variability="fixed" declaredType="m" start="0.0"/>
    <Float64 name="psi0" valueReference="34" description="Initial value of Yaw angle psi" causality="parameter" variability="fixed" declaredType="rad" start="0.0"/>
    <Float64 name="u0" valueReference="35" description="Initial value of Surge velocity u (body)" causality="parameter" variability="fixed" declaredType="m/s" start="0.0"/>
    <Float64 name="v0" valueReference="36" description="Initial value of Sway velocity v (body)" causality="parameter" variability="fixed" declaredType="m/s" start="0.0"/>
    <Float64 name="w0" valueReference="37" description="Initial value of Heave velocity w (body, down)" causality="parameter" variability="fixed" declaredType="m/s" start="0.0"/>
    <Float64 name="r0" valueReference="38" description="Initial value of Yaw rate r" causality="parameter" variability="fixed" declaredType="rad/s" start="0.0"/>
    <Float64 name="accel_noise" valueReference="39" description="Standard deviation of white noise on the measured accelerations udot, vdot, wdot (m/s2) and rdot (rad/s2), one sample per step; 0 is a perfect accelerometer" causality="parameter" variability="fixed" declaredType="m/s2" min="0.0" start="0.0"/>
    <Int32 name="noise_seed" valueReference="40" description="Seed of the accelerometer noise (the same seed gives the same noise)" causality="parameter" variability="fixed" start="1"/>
    <Enumeration name="allocator" valueReference="41" description="Allocation method; may be switched between steps" causality="parameter" variability="tunable" declaredType="AllocatorMode" start="1"/>
    <Enumeration name="compensation" valueReference="42" description="Fault compensation; may be switched between steps" causality="parameter" variability="tunable" declaredType="Compensation" start="2"/>
    <Enumeration name="yaw_mode" valueReference="43" description="Yaw command mode" causality="parameter" variability="fixed" declaredType="YawMode" start="1"/>
    <Float64 name="kp" valueReference="44" description="Proportional gain of eq (22) for x/u (paper, section 4.2.3); tunable" causality="parameter" variability="tunable" declaredType="1/s2" min="0.0" start="0.1 0.1 0.05 1.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="ki" valueReference="45" description="Integral gain of eq (22) for x/u (paper, section 4.2.3); tunable" causality="parameter" variability="tunable" declaredType="1/s3" min="0.0" start="0.0 0.0 0.0 0.05">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="kd" valueReference="46" description="Derivative gain of eq (22) for x/u (paper, section 4.2.3); tunable" causality="parameter" variability="tunable" declaredType="1/s" min="0.0" start="1.0 1.0 1.0 2.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="P" valueReference="47" description="Observer gain P of eq (18) for the thrust offset of propeller i (paper: 0.1)" causality="parameter" variability="fixed" declaredType="1/s" min="0.0" start="0.1 0.1 0.1 0.1">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="observer_threshold" valueReference="48" description="Singular-value threshold of the observer's solve: directions of T S_f below it are frozen" causality="parameter" variability="fixed" min="0.0" start="0.05"/>
    <Float64 name="w_alloc" valueReference="49" description="Allocation weight W of axis Fx; tunable, not all zero" causality="parameter" variability="tunable" min="0.0" start="1.0 1.0 1.0 1.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="Ts" valueReference="50" description="Controller sample period; masters should step the controller with h = Ts" causality="parameter" variability="fixed" declaredType="s" min="0.0" start="0.01"/>
    <Enumeration name="fault_knowledge" valueReference="51" description="Where the fault knowledge comes from: told (the fault.* inputs and the paper's observer) or estimated (the fault identifier; no fault.* input is read)" causality="parameter" variability="fixed" declaredType="FaultKnowledge" start="2"/>
    <Float64 name="accel_noise_assumed" valueReference="52" description="Accelerometer noise the fault identifier assumes (a weighting of each sample against the faults' drift; keep it at or above the actual noise)" causality="parameter" variability="fixed" declaredType="m/s2" min="1e-6" start="0.02"/>
    <Float64 name="excitation_budget" valueReference="53" description="Largest change of any propeller's force the identifier's null-space excitation may make with qp (0 turns it off; the net force is unchanged)" causality="parameter" variability="fixed" declaredType="N" min="0.0" start="1.0"/>
    <Float64 name="x" valueReference="54" description="North position x (inertial, z down)" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="y" valueReference="55" description="East position y (inertial)" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="z" valueReference="56" description="Down position z (inertial; negative is up)" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="psi" valueReference="57" description="Yaw angle psi" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="u" valueReference="58" description="Surge velocity u (body)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="v" valueReference="59" description="Sway velocity v (body)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="w" valueReference="60" description="Heave velocity w (body, down)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="r" valueReference="61" description="Yaw rate r" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="udot" valueReference="62" description="Body acceleration udot at the current state under the held inputs (eq 2)" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="vdot" valueReference="63" description="Body acceleration vdot at the current state under the held inputs (eq 2)" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="wdot" valueReference="64" description="Body acceleration wdot at the current state under the held inputs (eq 2)" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="rdot" valueReference="65" description="Body acceleration rdot at the current state under the held inputs (eq 2)" causality="output" variability="continuous" declaredType="rad/s2"/>
    <Float64 name="f" valueReference="66" description="Actual thrust of propeller i: (1 - e)(f + df)" causality="output" variability="continuous" declaredType="N" min="0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="mu" valueReference="67" description="Actual (measured) vectoring angle of propeller i, in (-pi, pi]" causality="output" variability="continuous" declaredType="rad" min="-3.141592653589793" max="3.141592653589793">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fH" valueReference="68" description="Actual horizontal indirect force of propeller i (eq 3)" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fV" valueReference="69" description="Actual vertical indirect force of propeller i (eq 3; negative is up)" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="Fx" valueReference="70" description="Actual direct force Fx = T [fH; fV] (eq 4)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="Fy" valueReference="71" description="Actual direct force Fy = T [fH; fV] (eq 4)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="Fz" valueReference="72" description="Actual direct force Fz = T [fH; fV] (eq 4)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="Mpsi" valueReference="73" description="Actual direct force Mpsi = T [fH; fV] (eq 4)" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="dfH" valueReference="74" description="Horizontal fault force of propeller i: actual minus nominal (eq 9)" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="dfV" valueReference="75" description="Vertical fault force of propeller i: actual minus nominal (eq 9)" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="dFx" valueReference="76" description="Direct fault force dFx: actual minus nominal (eq 14, 16)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="dFy" valueReference="77" description="Direct fault force dFy: actual minus nominal (eq 14, 16)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="dFz" valueReference="78" description="Direct fault force dFz: actual minus nominal (eq 14, 16)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="dMpsi" valueReference="79" description="Direct fault force dMpsi: actual minus nominal (eq 14, 16)" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="f_cmd" valueReference="80" description="Thrust command of propeller i (eq 26 or the qp allocator), in [0, f_max]" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="mu_cmd" valueReference="81" description="Vectoring-angle command of propeller i (eq 26), in (-pi, pi]" causality="output" variability="continuous" declaredType="rad">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="d_hat" valueReference="82" description="Thrust-offset estimate of propeller i after this sample's observer update (eq 20)" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="D[1]" valueReference="83" description="Estimated fault force of axis Fx (eq 21), with the measured angles" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="D[2]" valueReference="84" description="Estimated fault force of axis Fy (eq 21), with the measured angles" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="D[3]" valueReference="85" description="Estimated fault force of axis Fz (eq 21), with the measured angles" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="D[4]" valueReference="86" description="Estimated fault force of axis Mpsi (eq 21), with the measured angles" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="U[1]" valueReference="87" description="PID force of axis Fx in body axes (eq 23)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="U[2]" valueReference="88" description="PID force of axis Fy in body axes (eq 23)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="U[3]" valueReference="89" description="PID force of axis Fz in body axes (eq 23)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="U[4]" valueReference="90" description="PID force of axis Mpsi in body axes (eq 23)" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="F_des[1]" valueReference="91" description="Demanded force of axis Fx handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="F_des[2]" valueReference="92" description="Demanded force of axis Fy handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="F_des[3]" valueReference="93" description="Demanded force of axis Fz handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="F_des[4]" valueReference="94" description="Demanded force of axis Mpsi handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="alloc_error" valueReference="95" description="Weighted allocation error sqrt((T y - F_des)' W (T y - F_des)) of the command" causality="output" variability="continuous"/>
    <Int32 name="alloc_status" valueReference="96" description="How the allocation was obtained: 0 exact (qp, unconstrained optimum feasible), 1 solved (qp, Clarabel), 2 fallback (qp, scaled pinv after a solver failure), 3 pinv; -1 no sample yet" causality="output" variability="discrete"/>
    <Int32 name="alloc_iterations" valueReference="97" description="Clarabel iterations of the allocation (0 for exact and pinv)" causality="output" variability="discrete"/>
    <Boolean name="saturated" valueReference="98" description="A thrust limit binds: a command was clipped or a thrust cone is active" causality="output" variability="discrete"/>
    <Float64 name="dmu_meas" valueReference="99" description="Measured angle offset of propeller i: mu[i] minus the last angle command, wrapped (0 at the first sample)" causality="output" variability="continuous" declaredType="rad">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="observer_sigma_min" valueReference="100" description="Smallest singular value of T S_f(mu) diag(1 - e) in the observer's solve; directions below observer_threshold are frozen (0 at the first sample, when nothing is observed yet)" causality="output" variability="continuous"/>
    <Float64 name="e_hat" valueReference="101" description="Efficiency-loss estimate of propeller i (told: the fault.e input)" causality="output" variability="continuous">
      <Dimension start="4"/>
    </Float64>
    <Boolean name="stuck_hat" valueReference="102" description="Propeller i is taken as stuck (estimated: its measured angle does not follow its command)" causality="output" variability="discrete">
      <Dimension start="4"/>
    </Boolean>
    <Float64 name="mu_stuck_hat" valueReference="103" description="Stuck angle of propeller i while stuck_hat[i], else its measured angle" causality="output" variability="continuous" declaredType="rad">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="wind_hat_x" valueReference="104" description="Wind estimate along inertial x (0 when told: nothing is estimated of it)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="wind_hat_y" valueReference="105" description="Wind estimate along inertial y (0 when told: nothing is estimated of it)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="wind_hat_z" valueReference="106" description="Wind estimate along inertial z (0 when told: nothing is estimated of it)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="d_hat_std" valueReference="107" description="Standard deviation of d_hat[i], at most the identifier's prior (5 N): at the prior nothing is known of it (told: the observer gives none, the prior)" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="e_hat_std" valueReference="108" description="Standard deviation of e_hat[i], at most the prior (0.05): at the prior nothing is known of it (told: 0)" causality="output" variability="continuous">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="wind_hat_std_x" valueReference="109" description="Standard deviation of wind_hat_x, at most the prior (3 m/s horizontally, 0.5 m/s vertically)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="wind_hat_std_y" valueReference="110" description="Standard deviation of wind_hat_y, at most the prior (3 m/s horizontally, 0.5 m/s vertically)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="wind_hat_std_z" valueReference="111" description="Standard deviation of wind_hat_z, at most the prior (3 m/s horizontally, 0.5 m/s vertically)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="stuck_evidence" valueReference="112" description="Commanded angle travel that propeller i's measured angle has not followed since it last moved (0 for a servo seen moving; told: 0)" causality="output" variability="continuous" declaredType="rad">
      <Dimension start="4"/>
    </Float64>
    <Int32 name="alloc_solver_builds" valueReference="113" description="Clarabel solvers the qp allocator has built since instantiation: one at its first solver call, then one per change of the set of stuck propellers or floor cuts (0 with pinv)" causality="output" variability="discrete"/>
    <Float64 name="reconfigure_enter_margin" valueReference="114" description="yaw_mode = reconfigure gives up the yaw setpoint when the steady demand's attainable margin at psi_c falls below this" causality="parameter" variability="fixed" min="1.0" start="1.2"/>
    <Float64 name="reconfigure_exit_margin" valueReference="115" description="... and returns to psi_c when the margin there is back at or above this (at least reconfigure_enter_margin: the hysteresis)" causality="parameter" variability="fixed" min="1.0" start="1.5"/>
    <Float64 name="heading_rate_max" valueReference="116" description="Largest rate of the yaw command with yaw_mode = reconfigure (setpoint yaw changes are followed at this rate too)" causality="parameter" variability="fixed" declaredType="rad/s" min="0.0" start="0.5"/>
    <Float64 name="reconfigure_demand_tau" valueReference="117" description="Time constant of the filters of the heading demand (the PID force) and of the closing speed" causality="parameter" variability="fixed" declaredType="s" min="0.0" start="2.0"/>
    <Float64 name="stalemate_time" valueReference="118" description="A demand unattainable at the commanded heading while the aerostat does not close on its target for this long is a stalemate: the heading rule engages" causality="parameter" variability="fixed" declaredType="s" min="0.0" start="20.0"/>
    <Float64 name="stalemate_closing_speed" valueReference="119" description="Closing speed on the target below which the aerostat counts as not closing" causality="parameter" variability="fixed" declaredType="m/s" min="0.0" start="0.05"/>
    <Float64 name="arrival_radius" valueReference="120" description="Within this distance of the target no stalemate is declared (a latched one stays until the setpoint moves) and an engaged rule holds its heading" causality="parameter" variability="fixed" declaredType="m" min="0.0" start="2.0"/>
    <Float64 name="attainable_margin" valueReference="121" description="yaw_mode = reconfigure: margin of the steady demand (weight minus buoyancy, the believed wind's drag, the PID's integral force) at the commanded heading for the believed faults; above 1 the propellers can hold the aerostat at rest there. -1 in the other yaw modes (not computed); 0 before the first sample" causality="output" variability="continuous"/>
    <Boolean name="reconfigured" valueReference="122" description="yaw_mode = reconfigure: the yaw setpoint is given up (unattainable demand at psi_c, or a stalemate)" causality="output" variability="discrete"/>
    <Boolean name="stalemate" valueReference="123" description="A stalemate is latched (until the setpoint moves): the demand was unattainable and the aerostat did not close on its target for stalemate_time" causality="output" variability="discrete"/>
    <Float64 name="psi_cmd" valueReference="124" description="The yaw the PID tracked this sample: psi_c, the bearing (toward_target) or the reconfigured heading (0 before the first sample)" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="mu_rate_max" valueReference="125" description="Largest angular rate of each vectoring servo, &gt; 0; INF (the default) is the paper's instantaneous actuator (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="rad/s" min="0.0" max="INF" start="INF"/>
    <Float64 name="servo_tau" valueReference="126" description="Time constant of each vectoring servo's first-order lag; 0 (the default) is no lag (plant and the controller's nominal model)" causality="parameter" variability="fixed" declaredType="s" min="0.0" start="0.0"/>
    <Float64 name="turn_weight" valueReference="127" description="Weight of qp's penalty on angle change (the squared force component across each propeller's previous direction, N^-2 relative to the axis weights); 0 is off" causality="parameter" variability="fixed" min="0.0" start="0.0"/>
    <Boolean name="turn_limited" valueReference="128" description="qp: propeller i's angle command turned by the full mu_rate_max Ts this sample, or was held because the rate allows no turn" causality="output" variability="discrete">
      <Dimension start="4"/>
    </Boolean>
    <Float64 name="reconfigure_yaw_priority" valueReference="129" description="yaw_mode = reconfigure multiplies the allocation weight of Mpsi (w_alloc[4]) by this, so that an unattainable demand still gets the yaw moment that turns the hull to the chosen heading" causality="parameter" variability="fixed" min="1.0" start="100.0"/>
    <Float64 name="reconfigure_correction_force" valueReference="130" description="yaw_mode = reconfigure counts the steady demand as held at a heading only if the propellers can also add this much force in every horizontal direction (eight probes); 0 turns the reserve off" causality="parameter" variability="fixed" declaredType="N" min="0.0" start="10.0"/>
    <Int32 name="allocator_code" valueReference="131" description="`allocator` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `allocator` in force; 1 = pinv, 2 = qp select that item and take precedence over `allocator`" causality="parameter" variability="tunable" min="0" max="2" start="0"/>
    <Int32 name="compensation_code" valueReference="132" description="`compensation` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `compensation` in force; 1 = none, 2 = force, 3 = actuator select that item and take precedence over `compensation`" causality="parameter" variability="tunable" min="0" max="3" start="0"/>
    <Int32 name="yaw_mode_code" valueReference="133" description="`yaw_mode` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `yaw_mode` in force; 1 = fixed, 2 = toward_target, 3 = reconfigure select that item and take precedence over `yaw_mode`" causality="parameter" variability="fixed" min="0" max="3" start="0"/>
    <Int32 name="fault_knowledge_code" valueReference="134" description="`fault_knowledge` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `fault_knowledge` in force; 1 = told, 2 = estimated select that item and take precedence over `fault_knowledge`" causality="parameter" variability="fixed" min="0" max="2" start="0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="54" dependencies=""/>
    <Output valueReference="55" dependencies=""/>
    <Output valueReference="56" dependencies=""/>
    <Output valueReference="57" dependencies=""/>
    <Output valueReference="58" dependencies=""/>
    <Output valueReference="59" dependencies=""/>
    <Output valueReference="60" dependencies=""/>
    <Output valueReference="61" dependencies=""/>
    <Output valueReference="62" dependencies=""/>
    <Output valueReference="63" dependencies=""/>
    <Output valueReference="64" dependencies=""/>
    <Output valueReference="65" dependencies=""/>
    <Output valueReference="66" dependencies=""/>
    <Output valueReference="67" dependencies=""/>
    <Output valueReference="68" dependencies=""/>
    <Output valueReference="69" dependencies=""/>
    <Output valueReference="70" dependencies=""/>
    <Output valueReference="71" dependencies=""/>
    <Output valueReference="72" dependencies=""/>
    <Output valueReference="73" dependencies=""/>
    <Output valueReference="74" dependencies=""/>
    <Output valueReference="75" dependencies=""/>
    <Output valueReference="76" dependencies=""/>
    <Output valueReference="77" dependencies=""/>
    <Output valueReference="78" dependencies=""/>
    <Output valueReference="79" dependencies=""/>
    <Output valueReference="80" dependencies=""/>
    <Output valueReference="81" dependencies=""/>
    <Output valueReference="82" dependencies=""/>
    <Output valueReference="83" dependencies=""/>
    <Output valueReference="84" dependencies=""/>
    <Output valueReference="85" dependencies=""/>
    <Output valueReference="86" dependencies=""/>
    <Output valueReference="87" dependencies=""/>
    <Output valueReference="88" dependencies=""/>
    <Output valueReference="89" dependencies=""/>
    <Output valueReference="90" dependencies=""/>
    <Output valueReference="91" dependencies=""/>
    <Output valueReference="92" dependencies=""/>
    <Output valueReference="93" dependencies=""/>
    <Output valueReference="94" dependencies=""/>
    <Output valueReference="95" dependencies=""/>
    <Output valueReference="96" dependencies=""/>
    <Output valueReference="97" dependencies=""/>
    <Output valueReference="98" dependencies=""/>
    <Output valueReference="99" dependencies=""/>
    <Output valueReference="100" dependencies=""/>
    <Output valueReference="101" dependencies=""/>
    <Output valueReference="102" dependencies=""/>
    <Output valueReference="103" dependencies=""/>
    <Output valueReference="104" dependencies=""/>
    <Output valueReference="105" dependencies=""/>
    <Output valueReference="106" dependencies=""/>
    <Output valueReference="107" dependencies=""/>
    <Output valueReference="108" dependencies=""/>
    <Output valueReference="109" dependencies=""/>
    <Output valueReference="110" dependencies=""/>
    <Output valueReference="111" dependencies=""/>
    <Output valueReference="112" dependencies=""/>
    <Output valueReference="113" dependencies=""/>
    <Output valueReference="121" dependencies=""/>
    <Output valueReference="122" dependencies=""/>
    <Output valueReference="123" dependencies=""/>
    <Output valueReference="124" dependencies=""/>
    <Output valueReference="128" dependencies=""/>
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
    <InitialUnknown valueReference="85"/>
    <InitialUnknown valueReference="86"/>
    <InitialUnknown valueReference="87"/>
    <InitialUnknown valueReference="88"/>
    <InitialUnknown valueReference="89"/>
    <InitialUnknown valueReference="90"/>
    <InitialUnknown valueReference="91"/>
    <InitialUnknown valueReference="92"/>
    <InitialUnknown valueReference="93"/>
    <InitialUnknown valueReference="94"/>
    <InitialUnknown valueReference="95"/>
    <InitialUnknown valueReference="96"/>
    <InitialUnknown valueReference="97"/>
    <InitialUnknown valueReference="98"/>
    <InitialUnknown valueReference="99"/>
    <InitialUnknown valueReference="100"/>
    <InitialUnknown valueReference="101"/>
    <InitialUnknown valueReference="102"/>
    <InitialUnknown valueReference="103"/>
    <InitialUnknown valueReference="104"/>
    <InitialUnknown valueReference="105"/>
    <InitialUnknown valueReference="106"/>
    <InitialUnknown valueReference="107"/>
    <InitialUnknown valueReference="108"/>
    <InitialUnknown valueReference="109"/>
    <InitialUnknown valueReference="110"/>
    <InitialUnknown valueReference="111"/>
    <InitialUnknown valueReference="112"/>
    <InitialUnknown valueReference="113"/>
    <InitialUnknown valueReference="121"/>
    <InitialUnknown valueReference="122"/>
    <InitialUnknown valueReference="123"/>
    <InitialUnknown valueReference="124"/>
    <InitialUnknown valueReference="128"/>
  </ModelStructure>
</fmiModelDescription>
