<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AerostatFTC" guid="{ef24f7ae-429a-ff7c-d32c-0f553c960118}" description="Fault-tolerant tracking control of the multi-vectored-propeller aerostat (Chen et al. 2022), closed loop: plant with faulty propellers, thrust-offset observer, PID, compensation and pinv or Clarabel allocation sampled every Ts; the default experiment is the paper's 200 s tracking run" generationTool="aerostat-ftc fmu crate" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="AerostatFTC" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m.s">
      <BaseUnit kg="1" m="2" s="-1"/>
    </Unit>
    <Unit name="N.m.s2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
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
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="1/s2">
      <BaseUnit s="-2"/>
    </Unit>
    <Unit name="1/s3">
      <BaseUnit s="-3"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="AllocatorMode" description="Control allocation method">
      <Enumeration>
        <Item name="pinv" value="1" description="Pseudo-inverse, eq (25)-(26), thrust clipped to [0, f_max]"/>
        <Item name="qp" value="2" description="Clarabel second-order-cone programme with thrust limits and known faults"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Compensation" description="How the estimated faults are compensated">
      <Enumeration>
        <Item name="none" value="1" description="No compensation: the allocator realises U"/>
        <Item name="force" value="2" description="Eq (24): F_des = U - D, fault-free allocation"/>
        <Item name="actuator" value="3" description="F_des = U, the allocator corrects each propeller for its known and estimated faults"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="YawMode" description="How the commanded yaw is chosen (section 4.2.1)">
      <Enumeration>
        <Item name="fixed" value="1" description="psi_c is the setpoint's yaw"/>
        <Item name="toward_target" value="2" description="psi_c = atan2(y_c - y, x_c - x), kept within 1 m of the target"/>
        <Item name="reconfigure" value="3" description="psi_c while the steady demand is attainable there with margin; otherwise the heading where the demand has the most room, rate-limited (see attainable_margin, reconfigured)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="FaultKnowledge" description="Where the controller's knowledge of the faults comes from">
      <Enumeration>
        <Item name="told" value="1" description="Told through the fault.e, fault.stuck and fault.mu_stuck inputs; thrust offsets from the paper's observer (eq 18-21)"/>
        <Item name="estimated" value="2" description="Estimated by the fault identifier (offsets, losses, stuck angles, wind); no fault input is read"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Lifecycle events: instantiation, initialisation, reset, termination"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="200.0" stepSize="0.01"/>
  <ModelVariables>
    <ScalarVariable name="x_c" valueReference="0" description="Target north position x_c (eq 22; paper: -20 m)" causality="input" variability="continuous">
      <Real unit="m" start="-20.0"/>
    </ScalarVariable>
    <ScalarVariable name="y_c" valueReference="1" description="Target east position y_c (eq 22; paper: -10 m)" causality="input" variability="continuous">
      <Real unit="m" start="-10.0"/>
    </ScalarVariable>
    <ScalarVariable name="z_c" valueReference="2" description="Target down position z_c (eq 22; paper: 30 m)" causality="input" variability="continuous">
      <Real unit="m" start="30.0"/>
    </ScalarVariable>
    <ScalarVariable name="psi_c" valueReference="3" description="Target yaw psi_c (eq 22; paper: 0)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.df[1]" valueReference="4" description="Thrust offset fault of propeller 1 (eq 10), added to the clipped thrust" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.df[2]" valueReference="5" description="Thrust offset fault of propeller 2 (eq 10), added to the clipped thrust" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.df[3]" valueReference="6" description="Thrust offset fault of propeller 3 (eq 10), added to the clipped thrust" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.df[4]" valueReference="7" description="Thrust offset fault of propeller 4 (eq 10), added to the clipped thrust" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.dmu[1]" valueReference="8" description="Angle offset fault of propeller 1 (eq 10), ignored while stuck" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.dmu[2]" valueReference="9" description="Angle offset fault of propeller 2 (eq 10), ignored while stuck" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.dmu[3]" valueReference="10" description="Angle offset fault of propeller 3 (eq 10), ignored while stuck" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.dmu[4]" valueReference="11" description="Angle offset fault of propeller 4 (eq 10), ignored while stuck" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.e[1]" valueReference="12" description="Efficiency loss of propeller 1 (eq 12): fraction of thrust lost, 0 healthy" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.e[2]" valueReference="13" description="Efficiency loss of propeller 2 (eq 12): fraction of thrust lost, 0 healthy" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.e[3]" valueReference="14" description="Efficiency loss of propeller 3 (eq 12): fraction of thrust lost, 0 healthy" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.e[4]" valueReference="15" description="Efficiency loss of propeller 4 (eq 12): fraction of thrust lost, 0 healthy" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.stuck[1]" valueReference="16" description="Propeller 1's vectoring angle is stuck at fault.mu_stuck (eq 12)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault.stuck[2]" valueReference="17" description="Propeller 2's vectoring angle is stuck at fault.mu_stuck (eq 12)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault.stuck[3]" valueReference="18" description="Propeller 3's vectoring angle is stuck at fault.mu_stuck (eq 12)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault.stuck[4]" valueReference="19" description="Propeller 4's vectoring angle is stuck at fault.mu_stuck (eq 12)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault.mu_stuck[1]" valueReference="20" description="Angle at which propeller 1 is stuck while fault.stuck[1]" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.mu_stuck[2]" valueReference="21" description="Angle at which propeller 2 is stuck while fault.stuck[2]" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.mu_stuck[3]" valueReference="22" description="Angle at which propeller 3 is stuck while fault.stuck[3]" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.mu_stuck[4]" valueReference="23" description="Angle at which propeller 4 is stuck while fault.stuck[4]" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="wind_x" valueReference="24" description="Wind velocity along inertial x (the drag acts on the airspeed)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="wind_y" valueReference="25" description="Wind velocity along inertial y (the drag acts on the airspeed)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="wind_z" valueReference="26" description="Wind velocity along inertial z (the drag acts on the airspeed)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="m" valueReference="27" description="Mass m (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="72.0"/>
    </ScalarVariable>
    <ScalarVariable name="m11" valueReference="28" description="Added mass along x, m11 (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="10.8147"/>
    </ScalarVariable>
    <ScalarVariable name="m22" valueReference="29" description="Added mass along y, m22 (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="10.8147"/>
    </ScalarVariable>
    <ScalarVariable name="m33" valueReference="30" description="Added mass along z, m33 (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="38.9521"/>
    </ScalarVariable>
    <ScalarVariable name="m66" valueReference="31" description="Added yaw inertia m66 (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="Iz" valueReference="32" description="Yaw moment of inertia Iz (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="34.5941"/>
    </ScalarVariable>
    <ScalarVariable name="Rp" valueReference="33" description="Propeller arm Rp, enters T of eq 4 (Table 1) (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="2.81"/>
    </ScalarVariable>
    <ScalarVariable name="f_max" valueReference="34" description="Largest commanded thrust of one propeller (section 2.3) (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="35" description="Gravitational acceleration (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0.0" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="buoyancy" valueReference="36" description="Buoyancy B, upward (default m g: neutral) (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="706.32"/>
    </ScalarVariable>
    <ScalarVariable name="rho" valueReference="37" description="Air density (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg/m3" min="0.0" start="1.225"/>
    </ScalarVariable>
    <ScalarVariable name="cd_h" valueReference="38" description="Horizontal drag coefficient of the hull (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real min="0.0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="area_h" valueReference="39" description="Horizontal drag reference area (side silhouette) (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="m2" min="0.0" start="14.883797851206218"/>
    </ScalarVariable>
    <ScalarVariable name="cd_v" valueReference="40" description="Vertical drag coefficient of the hull (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real min="0.0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="area_v" valueReference="41" description="Vertical drag reference area (plan-view disc) (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="m2" min="0.0" start="24.806329752010367"/>
    </ScalarVariable>
    <ScalarVariable name="c_r1" valueReference="42" description="Linear yaw damping (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0.0" start="0.5393957843651835"/>
    </ScalarVariable>
    <ScalarVariable name="c_r2" valueReference="43" description="Quadratic yaw damping (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2" min="0.0" start="5.393957843651835"/>
    </ScalarVariable>
    <ScalarVariable name="h_int" valueReference="44" description="Internal RK4 step inside each communication step (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="x0" valueReference="45" description="Initial value of North position x (inertial, z down)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="y0" valueReference="46" description="Initial value of East position y (inertial)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="z0" valueReference="47" description="Initial value of Down position z (inertial; negative is up)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="psi0" valueReference="48" description="Initial value of Yaw angle psi" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="u0" valueReference="49" description="Initial value of Surge velocity u (body)" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v0" valueReference="50" description="Initial value of Sway velocity v (body)" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="w0" valueReference="51" description="Initial value of Heave velocity w (body, down)" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="r0" valueReference="52" description="Initial value of Yaw rate r" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="accel_noise" valueReference="53" description="Standard deviation of white noise on the measured accelerations udot, vdot, wdot (m/s2) and rdot (rad/s2), one sample per step; 0 is a perfect accelerometer" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="noise_seed" valueReference="54" description="Seed of the accelerometer noise (the same seed gives the same noise)" causality="parameter" variability="fixed">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="allocator" valueReference="55" description="Allocation method; may be switched between steps" causality="parameter" variability="tunable">
      <Enumeration declaredType="AllocatorMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="compensation" valueReference="56" description="Fault compensation; may be switched between steps" causality="parameter" variability="tunable">
      <Enumeration declaredType="Compensation" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="yaw_mode" valueReference="57" description="Yaw command mode" causality="parameter" variability="fixed">
      <Enumeration declaredType="YawMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="kp[1]" valueReference="58" description="Proportional gain of eq (22) for x/u (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="kp[2]" valueReference="59" description="Proportional gain of eq (22) for y/v (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="kp[3]" valueReference="60" description="Proportional gain of eq (22) for z/w (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="kp[4]" valueReference="61" description="Proportional gain of eq (22) for psi/r (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="ki[1]" valueReference="62" description="Integral gain of eq (22) for x/u (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s3" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ki[2]" valueReference="63" description="Integral gain of eq (22) for y/v (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s3" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ki[3]" valueReference="64" description="Integral gain of eq (22) for z/w (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s3" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ki[4]" valueReference="65" description="Integral gain of eq (22) for psi/r (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s3" min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="kd[1]" valueReference="66" description="Derivative gain of eq (22) for x/u (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="kd[2]" valueReference="67" description="Derivative gain of eq (22) for y/v (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="kd[3]" valueReference="68" description="Derivative gain of eq (22) for z/w (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="kd[4]" valueReference="69" description="Derivative gain of eq (22) for psi/r (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="P[1]" valueReference="70" description="Observer gain P of eq (18) for the thrust offset of propeller 1 (paper: 0.1)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="P[2]" valueReference="71" description="Observer gain P of eq (18) for the thrust offset of propeller 2 (paper: 0.1)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="P[3]" valueReference="72" description="Observer gain P of eq (18) for the thrust offset of propeller 3 (paper: 0.1)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="P[4]" valueReference="73" description="Observer gain P of eq (18) for the thrust offset of propeller 4 (paper: 0.1)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="observer_threshold" valueReference="74" description="Singular-value threshold of the observer's solve: directions of T S_f below it are frozen" causality="parameter" variability="fixed">
      <Real min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="w_alloc[1]" valueReference="75" description="Allocation weight W of axis Fx; tunable, not all zero" causality="parameter" variability="tunable">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="w_alloc[2]" valueReference="76" description="Allocation weight W of axis Fy; tunable, not all zero" causality="parameter" variability="tunable">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="w_alloc[3]" valueReference="77" description="Allocation weight W of axis Fz; tunable, not all zero" causality="parameter" variability="tunable">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="w_alloc[4]" valueReference="78" description="Allocation weight W of axis Mpsi; tunable, not all zero" causality="parameter" variability="tunable">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="Ts" valueReference="79" description="Controller sample period; masters should step the controller with h = Ts" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="fault_knowledge" valueReference="80" description="Where the fault knowledge comes from: told (the fault.* inputs and the paper's observer) or estimated (the fault identifier; no fault.* input is read)" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultKnowledge" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="accel_noise_assumed" valueReference="81" description="Accelerometer noise the fault identifier assumes (a weighting of each sample against the faults' drift; keep it at or above the actual noise)" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="1e-6" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="excitation_budget" valueReference="82" description="Largest change of any propeller's force the identifier's null-space excitation may make with qp (0 turns it off; the net force is unchanged)" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="83" description="North position x (inertial, z down)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="84" description="East position y (inertial)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="z" valueReference="85" description="Down position z (inertial; negative is up)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="psi" valueReference="86" description="Yaw angle psi" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="87" description="Surge velocity u (body)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="88" description="Sway velocity v (body)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="w" valueReference="89" description="Heave velocity w (body, down)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="r" valueReference="90" description="Yaw rate r" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="udot" valueReference="91" description="Body acceleration udot at the current state under the held inputs (eq 2)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="vdot" valueReference="92" description="Body acceleration vdot at the current state under the held inputs (eq 2)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="wdot" valueReference="93" description="Body acceleration wdot at the current state under the held inputs (eq 2)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="rdot" valueReference="94" description="Body acceleration rdot at the current state under the held inputs (eq 2)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="f[1]" valueReference="95" description="Actual thrust of propeller 1: (1 - e)(f + df)" causality="output" variability="continuous">
      <Real unit="N" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[2]" valueReference="96" description="Actual thrust of propeller 2: (1 - e)(f + df)" causality="output" variability="continuous">
      <Real unit="N" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[3]" valueReference="97" description="Actual thrust of propeller 3: (1 - e)(f + df)" causality="output" variability="continuous">
      <Real unit="N" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[4]" valueReference="98" description="Actual thrust of propeller 4: (1 - e)(f + df)" causality="output" variability="continuous">
      <Real unit="N" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu[1]" valueReference="99" description="Actual (measured) vectoring angle of propeller 1, in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="mu[2]" valueReference="100" description="Actual (measured) vectoring angle of propeller 2, in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="mu[3]" valueReference="101" description="Actual (measured) vectoring angle of propeller 3, in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="mu[4]" valueReference="102" description="Actual (measured) vectoring angle of propeller 4, in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="fH[1]" valueReference="103" description="Actual horizontal indirect force of propeller 1 (eq 3)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fH[2]" valueReference="104" description="Actual horizontal indirect force of propeller 2 (eq 3)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fH[3]" valueReference="105" description="Actual horizontal indirect force of propeller 3 (eq 3)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fH[4]" valueReference="106" description="Actual horizontal indirect force of propeller 4 (eq 3)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fV[1]" valueReference="107" description="Actual vertical indirect force of propeller 1 (eq 3; negative is up)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fV[2]" valueReference="108" description="Actual vertical indirect force of propeller 2 (eq 3; negative is up)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fV[3]" valueReference="109" description="Actual vertical indirect force of propeller 3 (eq 3; negative is up)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fV[4]" valueReference="110" description="Actual vertical indirect force of propeller 4 (eq 3; negative is up)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Fx" valueReference="111" description="Actual direct force Fx = T [fH; fV] (eq 4)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Fy" valueReference="112" description="Actual direct force Fy = T [fH; fV] (eq 4)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Fz" valueReference="113" description="Actual direct force Fz = T [fH; fV] (eq 4)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Mpsi" valueReference="114" description="Actual direct force Mpsi = T [fH; fV] (eq 4)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="dfH[1]" valueReference="115" description="Horizontal fault force of propeller 1: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfH[2]" valueReference="116" description="Horizontal fault force of propeller 2: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfH[3]" valueReference="117" description="Horizontal fault force of propeller 3: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfH[4]" valueReference="118" description="Horizontal fault force of propeller 4: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfV[1]" valueReference="119" description="Vertical fault force of propeller 1: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfV[2]" valueReference="120" description="Vertical fault force of propeller 2: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfV[3]" valueReference="121" description="Vertical fault force of propeller 3: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfV[4]" valueReference="122" description="Vertical fault force of propeller 4: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dFx" valueReference="123" description="Direct fault force dFx: actual minus nominal (eq 14, 16)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dFy" valueReference="124" description="Direct fault force dFy: actual minus nominal (eq 14, 16)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dFz" valueReference="125" description="Direct fault force dFz: actual minus nominal (eq 14, 16)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dMpsi" valueReference="126" description="Direct fault force dMpsi: actual minus nominal (eq 14, 16)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="f_cmd[1]" valueReference="127" description="Thrust command of propeller 1 (eq 26 or the qp allocator), in [0, f_max]" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_cmd[2]" valueReference="128" description="Thrust command of propeller 2 (eq 26 or the qp allocator), in [0, f_max]" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_cmd[3]" valueReference="129" description="Thrust command of propeller 3 (eq 26 or the qp allocator), in [0, f_max]" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_cmd[4]" valueReference="130" description="Thrust command of propeller 4 (eq 26 or the qp allocator), in [0, f_max]" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="mu_cmd[1]" valueReference="131" description="Vectoring-angle command of propeller 1 (eq 26), in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_cmd[2]" valueReference="132" description="Vectoring-angle command of propeller 2 (eq 26), in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_cmd[3]" valueReference="133" description="Vectoring-angle command of propeller 3 (eq 26), in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_cmd[4]" valueReference="134" description="Vectoring-angle command of propeller 4 (eq 26), in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat[1]" valueReference="135" description="Thrust-offset estimate of propeller 1 after this sample's observer update (eq 20)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat[2]" valueReference="136" description="Thrust-offset estimate of propeller 2 after this sample's observer update (eq 20)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat[3]" valueReference="137" description="Thrust-offset estimate of propeller 3 after this sample's observer update (eq 20)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat[4]" valueReference="138" description="Thrust-offset estimate of propeller 4 after this sample's observer update (eq 20)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="D[1]" valueReference="139" description="Estimated fault force of axis Fx (eq 21), with the measured angles" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="D[2]" valueReference="140" description="Estimated fault force of axis Fy (eq 21), with the measured angles" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="D[3]" valueReference="141" description="Estimated fault force of axis Fz (eq 21), with the measured angles" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="D[4]" valueReference="142" description="Estimated fault force of axis Mpsi (eq 21), with the measured angles" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="U[1]" valueReference="143" description="PID force of axis Fx in body axes (eq 23)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="U[2]" valueReference="144" description="PID force of axis Fy in body axes (eq 23)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="U[3]" valueReference="145" description="PID force of axis Fz in body axes (eq 23)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="U[4]" valueReference="146" description="PID force of axis Mpsi in body axes (eq 23)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="F_des[1]" valueReference="147" description="Demanded force of axis Fx handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F_des[2]" valueReference="148" description="Demanded force of axis Fy handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F_des[3]" valueReference="149" description="Demanded force of axis Fz handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F_des[4]" valueReference="150" description="Demanded force of axis Mpsi handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="alloc_error" valueReference="151" description="Weighted allocation error sqrt((T y - F_des)' W (T y - F_des)) of the command" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="alloc_status" valueReference="152" description="How the allocation was obtained: 0 exact (qp, unconstrained optimum feasible), 1 solved (qp, Clarabel), 2 fallback (qp, scaled pinv after a solver failure), 3 pinv; -1 no sample yet" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="alloc_iterations" valueReference="153" description="Clarabel iterations of the allocation (0 for exact and pinv)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="saturated" valueReference="154" description="A thrust limit binds: a command was clipped or a thrust cone is active" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="dmu_meas[1]" valueReference="155" description="Measured angle offset of propeller 1: mu[1] minus the last angle command, wrapped (0 at the first sample)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dmu_meas[2]" valueReference="156" description="Measured angle offset of propeller 2: mu[2] minus the last angle command, wrapped (0 at the first sample)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dmu_meas[3]" valueReference="157" description="Measured angle offset of propeller 3: mu[3] minus the last angle command, wrapped (0 at the first sample)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dmu_meas[4]" valueReference="158" description="Measured angle offset of propeller 4: mu[4] minus the last angle command, wrapped (0 at the first sample)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="observer_sigma_min" valueReference="159" description="Smallest singular value of T S_f(mu) diag(1 - e) in the observer's solve; directions below observer_threshold are frozen (0 at the first sample, when nothing is observed yet)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat[1]" valueReference="160" description="Efficiency-loss estimate of propeller 1 (told: the fault.e input)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat[2]" valueReference="161" description="Efficiency-loss estimate of propeller 2 (told: the fault.e input)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat[3]" valueReference="162" description="Efficiency-loss estimate of propeller 3 (told: the fault.e input)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat[4]" valueReference="163" description="Efficiency-loss estimate of propeller 4 (told: the fault.e input)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="stuck_hat[1]" valueReference="164" description="Propeller 1 is taken as stuck (estimated: its measured angle does not follow its command)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="stuck_hat[2]" valueReference="165" description="Propeller 2 is taken as stuck (estimated: its measured angle does not follow its command)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="stuck_hat[3]" valueReference="166" description="Propeller 3 is taken as stuck (estimated: its measured angle does not follow its command)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="stuck_hat[4]" valueReference="167" description="Propeller 4 is taken as stuck (estimated: its measured angle does not follow its command)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="mu_stuck_hat[1]" valueReference="168" description="Stuck angle of propeller 1 while stuck_hat[1], else its measured angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_stuck_hat[2]" valueReference="169" description="Stuck angle of propeller 2 while stuck_hat[2], else its measured angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_stuck_hat[3]" valueReference="170" description="Stuck angle of propeller 3 while stuck_hat[3], else its measured angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_stuck_hat[4]" valueReference="171" description="Stuck angle of propeller 4 while stuck_hat[4], else its measured angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="wind_hat_x" valueReference="172" description="Wind estimate along inertial x (0 when told: nothing is estimated of it)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_hat_y" valueReference="173" description="Wind estimate along inertial y (0 when told: nothing is estimated of it)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_hat_z" valueReference="174" description="Wind estimate along inertial z (0 when told: nothing is estimated of it)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_std[1]" valueReference="175" description="Standard deviation of d_hat[1], at most the identifier's prior (5 N): at the prior nothing is known of it (told: the observer gives none, the prior)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_std[2]" valueReference="176" description="Standard deviation of d_hat[2], at most the identifier's prior (5 N): at the prior nothing is known of it (told: the observer gives none, the prior)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_std[3]" valueReference="177" description="Standard deviation of d_hat[3], at most the identifier's prior (5 N): at the prior nothing is known of it (told: the observer gives none, the prior)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_std[4]" valueReference="178" description="Standard deviation of d_hat[4], at most the identifier's prior (5 N): at the prior nothing is known of it (told: the observer gives none, the prior)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="e_hat_std[1]" valueReference="179" description="Standard deviation of e_hat[1], at most the prior (0.05): at the prior nothing is known of it (told: 0)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat_std[2]" valueReference="180" description="Standard deviation of e_hat[2], at most the prior (0.05): at the prior nothing is known of it (told: 0)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat_std[3]" valueReference="181" description="Standard deviation of e_hat[3], at most the prior (0.05): at the prior nothing is known of it (told: 0)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat_std[4]" valueReference="182" description="Standard deviation of e_hat[4], at most the prior (0.05): at the prior nothing is known of it (told: 0)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="wind_hat_std_x" valueReference="183" description="Standard deviation of wind_hat_x, at most the prior (3 m/s horizontally, 0.5 m/s vertically)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_hat_std_y" valueReference="184" description="Standard deviation of wind_hat_y, at most the prior (3 m/s horizontally, 0.5 m/s vertically)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_hat_std_z" valueReference="185" description="Standard deviation of wind_hat_z, at most the prior (3 m/s horizontally, 0.5 m/s vertically)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="stuck_evidence[1]" valueReference="186" description="Commanded angle travel that propeller 1's measured angle has not followed since it last moved (0 for a servo seen moving; told: 0)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="stuck_evidence[2]" valueReference="187" description="Commanded angle travel that propeller 2's measured angle has not followed since it last moved (0 for a servo seen moving; told: 0)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="stuck_evidence[3]" valueReference="188" description="Commanded angle travel that propeller 3's measured angle has not followed since it last moved (0 for a servo seen moving; told: 0)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="stuck_evidence[4]" valueReference="189" description="Commanded angle travel that propeller 4's measured angle has not followed since it last moved (0 for a servo seen moving; told: 0)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="alloc_solver_builds" valueReference="190" description="Clarabel solvers the qp allocator has built since instantiation: one at its first solver call, then one per change of the set of stuck propellers or floor cuts (0 with pinv)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="reconfigure_enter_margin" valueReference="191" description="yaw_mode = reconfigure gives up the yaw setpoint when the steady demand's attainable margin at psi_c falls below this" causality="parameter" variability="fixed">
      <Real min="1.0" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="reconfigure_exit_margin" valueReference="192" description="... and returns to psi_c when the margin there is back at or above this (at least reconfigure_enter_margin: the hysteresis)" causality="parameter" variability="fixed">
      <Real min="1.0" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="heading_rate_max" valueReference="193" description="Largest rate of the yaw command with yaw_mode = reconfigure (setpoint yaw changes are followed at this rate too)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="reconfigure_demand_tau" valueReference="194" description="Time constant of the filters of the heading demand (the PID force) and of the closing speed" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="stalemate_time" valueReference="195" description="A demand unattainable at the commanded heading while the aerostat does not close on its target for this long is a stalemate: the heading rule engages" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="stalemate_closing_speed" valueReference="196" description="Closing speed on the target below which the aerostat counts as not closing" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="arrival_radius" valueReference="197" description="Within this distance of the target no stalemate is declared (a latched one stays until the setpoint moves) and an engaged rule holds its heading" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="attainable_margin" valueReference="198" description="yaw_mode = reconfigure: margin of the steady demand (weight minus buoyancy, the believed wind's drag, the PID's integral force) at the commanded heading for the believed faults; above 1 the propellers can hold the aerostat at rest there. -1 in the other yaw modes (not computed); 0 before the first sample" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="reconfigured" valueReference="199" description="yaw_mode = reconfigure: the yaw setpoint is given up (unattainable demand at psi_c, or a stalemate)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="stalemate" valueReference="200" description="A stalemate is latched (until the setpoint moves): the demand was unattainable and the aerostat did not close on its target for stalemate_time" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="psi_cmd" valueReference="201" description="The yaw the PID tracked this sample: psi_c, the bearing (toward_target) or the reconfigured heading (0 before the first sample)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_rate_max" valueReference="202" description="Largest angular rate of each vectoring servo, &gt; 0; INF (the default) is the paper's instantaneous actuator (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.0" max="INF" start="INF"/>
    </ScalarVariable>
    <ScalarVariable name="servo_tau" valueReference="203" description="Time constant of each vectoring servo's first-order lag; 0 (the default) is no lag (plant and the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="turn_weight" valueReference="204" description="Weight of qp's penalty on angle change (the squared force component across each propeller's previous direction, N^-2 relative to the axis weights); 0 is off" causality="parameter" variability="fixed">
      <Real min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="turn_limited[1]" valueReference="205" description="qp: propeller 1's angle command turned by the full mu_rate_max Ts this sample, or was held because the rate allows no turn" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="turn_limited[2]" valueReference="206" description="qp: propeller 2's angle command turned by the full mu_rate_max Ts this sample, or was held because the rate allows no turn" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="turn_limited[3]" valueReference="207" description="qp: propeller 3's angle command turned by the full mu_rate_max Ts this sample, or was held because the rate allows no turn" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="turn_limited[4]" valueReference="208" description="qp: propeller 4's angle command turned by the full mu_rate_max Ts this sample, or was held because the rate allows no turn" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="reconfigure_yaw_priority" valueReference="209" description="yaw_mode = reconfigure multiplies the allocation weight of Mpsi (w_alloc[4]) by this, so that an unattainable demand still gets the yaw moment that turns the hull to the chosen heading" causality="parameter" variability="fixed">
      <Real min="1.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="reconfigure_correction_force" valueReference="210" description="yaw_mode = reconfigure counts the steady demand as held at a heading only if the propellers can also add this much force in every horizontal direction (eight probes); 0 turns the reserve off" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="allocator_code" valueReference="211" description="`allocator` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `allocator` in force; 1 = pinv, 2 = qp select that item and take precedence over `allocator`" causality="parameter" variability="tunable">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="compensation_code" valueReference="212" description="`compensation` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `compensation` in force; 1 = none, 2 = force, 3 = actuator select that item and take precedence over `compensation`" causality="parameter" variability="tunable">
      <Integer min="0" max="3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="yaw_mode_code" valueReference="213" description="`yaw_mode` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `yaw_mode` in force; 1 = fixed, 2 = toward_target, 3 = reconfigure select that item and take precedence over `yaw_mode`" causality="parameter" variability="fixed">
      <Integer min="0" max="3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="fault_knowledge_code" valueReference="214" description="`fault_knowledge` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `fault_knowledge` in force; 1 = told, 2 = estimated select that item and take precedence over `fault_knowledge`" causality="parameter" variability="fixed">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="99" dependencies=""/>
      <Unknown index="100" dependencies=""/>
      <Unknown index="101" dependencies=""/>
      <Unknown index="102" dependencies=""/>
      <Unknown index="103" dependencies=""/>
      <Unknown index="104" dependencies=""/>
      <Unknown index="105" dependencies=""/>
      <Unknown index="106" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
      <Unknown index="124" dependencies=""/>
      <Unknown index="125" dependencies=""/>
      <Unknown index="126" dependencies=""/>
      <Unknown index="127" dependencies=""/>
      <Unknown index="128" dependencies=""/>
      <Unknown index="129" dependencies=""/>
      <Unknown index="130" dependencies=""/>
      <Unknown index="131" dependencies=""/>
      <Unknown index="132" dependencies=""/>
      <Unknown index="133" dependencies=""/>
      <Unknown index="134" dependencies=""/>
      <Unknown index="135" dependencies=""/>
      <Unknown index="136" dependencies=""/>
      <Unknown index="137" dependencies=""/>
      <Unknown index="138" dependencies=""/>
      <Unknown index="139" dependencies=""/>
      <Unknown index="140" dependencies=""/>
      <Unknown index="141" dependencies=""/>
      <Unknown index="142" dependencies=""/>
      <Unknown index="143" dependencies=""/>
      <Unknown index="144" dependencies=""/>
      <Unknown index="145" dependencies=""/>
      <Unknown index="146" dependencies=""/>
      <Unknown index="147" dependencies=""/>
      <Unknown index="148" dependencies=""/>
      <Unknown index="149" dependencies=""/>
      <Unknown index="150" dependencies=""/>
      <Unknown index="151" dependencies=""/>
      <Unknown index="152" dependencies=""/>
      <Unknown index="153" dependencies=""/>
      <Unknown index="154" dependencies=""/>
      <Unknown index="155" dependencies=""/>
      <Unknown index="156" dependencies=""/>
      <Unknown index="157" dependencies=""/>
      <Unknown index="158" dependencies=""/>
      <Unknown index="159" dependencies=""/>
      <Unknown index="160" dependencies=""/>
      <Unknown index="161" dependencies=""/>
      <Unknown index="162" dependencies=""/>
      <Unknown index="163" dependencies=""/>
      <Unknown index="164" dependencies=""/>
      <Unknown index="165" dependencies=""/>
      <Unknown index="166" dependencies=""/>
      <Unknown index="167" dependencies=""/>
      <Unknown index="168" dependencies=""/>
      <Unknown index="169" dependencies=""/>
      <Unknown index="170" dependencies=""/>
      <Unknown index="171" dependencies=""/>
      <Unknown index="172" dependencies=""/>
      <Unknown index="173" dependencies=""/>
      <Unknown index="174" dependencies=""/>
      <Unknown index="175" dependencies=""/>
      <Unknown index="176" dependencies=""/>
      <Unknown index="177" dependencies=""/>
      <Unknown index="178" dependencies=""/>
      <Unknown index="179" dependencies=""/>
      <Unknown index="180" dependencies=""/>
      <Unknown index="181" dependencies=""/>
      <Unknown index="182" dependencies=""/>
      <Unknown index="183" dependencies=""/>
      <Unknown index="184" dependencies=""/>
      <Unknown index="185" dependencies=""/>
      <Unknown index="186" dependencies=""/>
      <Unknown index="187" dependencies=""/>
      <Unknown index="188" dependencies=""/>
      <Unknown index="189" dependencies=""/>
      <Unknown index="190" dependencies=""/>
      <Unknown index="191" dependencies=""/>
      <Unknown index="199" dependencies=""/>
      <Unknown index="200" dependencies=""/>
      <Unknown index="201" dependencies=""/>
      <Unknown index="202" dependencies=""/>
      <Unknown index="206" dependencies=""/>
      <Unknown index="207" dependencies=""/>
      <Unknown index="208" dependencies=""/>
      <Unknown index="209" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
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
      <Unknown index="143"/>
      <Unknown index="144"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
      <Unknown index="147"/>
      <Unknown index="148"/>
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
      <Unknown index="152"/>
      <Unknown index="153"/>
      <Unknown index="154"/>
      <Unknown index="155"/>
      <Unknown index="156"/>
      <Unknown index="157"/>
      <Unknown index="158"/>
      <Unknown index="159"/>
      <Unknown index="160"/>
      <Unknown index="161"/>
      <Unknown index="162"/>
      <Unknown index="163"/>
      <Unknown index="164"/>
      <Unknown index="165"/>
      <Unknown index="166"/>
      <Unknown index="167"/>
      <Unknown index="168"/>
      <Unknown index="169"/>
      <Unknown index="170"/>
      <Unknown index="171"/>
      <Unknown index="172"/>
      <Unknown index="173"/>
      <Unknown index="174"/>
      <Unknown index="175"/>
      <Unknown index="176"/>
      <Unknown index="177"/>
      <Unknown index="178"/>
      <Unknown index="179"/>
      <Unknown index="180"/>
      <Unknown index="181"/>
      <Unknown index="182"/>
      <Unknown index="183"/>
      <Unknown index="184"/>
      <Unknown index="185"/>
      <Unknown index="186"/>
      <Unknown index="187"/>
      <Unknown index="188"/>
      <Unknown index="189"/>
      <Unknown index="190"/>
      <Unknown index="191"/>
      <Unknown index="199"/>
      <Unknown index="200"/>
      <Unknown index="201"/>
      <Unknown index="202"/>
      <Unknown index="206"/>
      <Unknown index="207"/>
      <Unknown index="208"/>
      <Unknown index="209"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
