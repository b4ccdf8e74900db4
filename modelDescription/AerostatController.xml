<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AerostatController" guid="{3341f5b5-3356-bdf8-9a99-df39c1c3c61f}" description="Fault-tolerant tracking controller of the multi-vectored-propeller aerostat (Chen et al. 2022): thrust-offset observer, PID, fault compensation and pinv or Clarabel allocation, sampled every Ts at the communication points" generationTool="aerostat-ftc fmu crate" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="AerostatController" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="x" valueReference="4" description="Measured (plant output `x`): North position x (inertial, z down)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="5" description="Measured (plant output `y`): East position y (inertial)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="z" valueReference="6" description="Measured (plant output `z`): Down position z (inertial; negative is up)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="psi" valueReference="7" description="Measured (plant output `psi`): Yaw angle psi" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="8" description="Measured (plant output `u`): Surge velocity u (body)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="9" description="Measured (plant output `v`): Sway velocity v (body)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="w" valueReference="10" description="Measured (plant output `w`): Heave velocity w (body, down)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="r" valueReference="11" description="Measured (plant output `r`): Yaw rate r" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="udot" valueReference="12" description="Measured (plant output `udot`): Body acceleration udot at the current state under the held inputs (eq 2)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="vdot" valueReference="13" description="Measured (plant output `vdot`): Body acceleration vdot at the current state under the held inputs (eq 2)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="wdot" valueReference="14" description="Measured (plant output `wdot`): Body acceleration wdot at the current state under the held inputs (eq 2)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="rdot" valueReference="15" description="Measured (plant output `rdot`): Body acceleration rdot at the current state under the held inputs (eq 2)" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu[1]" valueReference="16" description="Measured (plant output `mu[1]`): Actual (measured) vectoring angle of propeller 1, in (-pi, pi]" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu[2]" valueReference="17" description="Measured (plant output `mu[2]`): Actual (measured) vectoring angle of propeller 2, in (-pi, pi]" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu[3]" valueReference="18" description="Measured (plant output `mu[3]`): Actual (measured) vectoring angle of propeller 3, in (-pi, pi]" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu[4]" valueReference="19" description="Measured (plant output `mu[4]`): Actual (measured) vectoring angle of propeller 4, in (-pi, pi]" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.e[1]" valueReference="20" description="Known efficiency loss of propeller 1 (fault detection and isolation): its thrust cone shrinks and the observer scales by 1 - e" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.e[2]" valueReference="21" description="Known efficiency loss of propeller 2 (fault detection and isolation): its thrust cone shrinks and the observer scales by 1 - e" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.e[3]" valueReference="22" description="Known efficiency loss of propeller 3 (fault detection and isolation): its thrust cone shrinks and the observer scales by 1 - e" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.e[4]" valueReference="23" description="Known efficiency loss of propeller 4 (fault detection and isolation): its thrust cone shrinks and the observer scales by 1 - e" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.stuck[1]" valueReference="24" description="Propeller 1 is known to be stuck at fault.mu_stuck[1]" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault.stuck[2]" valueReference="25" description="Propeller 2 is known to be stuck at fault.mu_stuck[2]" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault.stuck[3]" valueReference="26" description="Propeller 3 is known to be stuck at fault.mu_stuck[3]" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault.stuck[4]" valueReference="27" description="Propeller 4 is known to be stuck at fault.mu_stuck[4]" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault.mu_stuck[1]" valueReference="28" description="Known stuck angle of propeller 1 (used while fault.stuck[1])" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.mu_stuck[2]" valueReference="29" description="Known stuck angle of propeller 2 (used while fault.stuck[2])" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.mu_stuck[3]" valueReference="30" description="Known stuck angle of propeller 3 (used while fault.stuck[3])" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.mu_stuck[4]" valueReference="31" description="Known stuck angle of propeller 4 (used while fault.stuck[4])" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="allocator" valueReference="32" description="Allocation method; may be switched between steps" causality="parameter" variability="tunable">
      <Enumeration declaredType="AllocatorMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="compensation" valueReference="33" description="Fault compensation; may be switched between steps" causality="parameter" variability="tunable">
      <Enumeration declaredType="Compensation" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="yaw_mode" valueReference="34" description="Yaw command mode" causality="parameter" variability="fixed">
      <Enumeration declaredType="YawMode" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="kp[1]" valueReference="35" description="Proportional gain of eq (22) for x/u (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="kp[2]" valueReference="36" description="Proportional gain of eq (22) for y/v (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="kp[3]" valueReference="37" description="Proportional gain of eq (22) for z/w (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="kp[4]" valueReference="38" description="Proportional gain of eq (22) for psi/r (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s2" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="ki[1]" valueReference="39" description="Integral gain of eq (22) for x/u (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s3" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ki[2]" valueReference="40" description="Integral gain of eq (22) for y/v (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s3" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ki[3]" valueReference="41" description="Integral gain of eq (22) for z/w (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s3" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="ki[4]" valueReference="42" description="Integral gain of eq (22) for psi/r (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s3" min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="kd[1]" valueReference="43" description="Derivative gain of eq (22) for x/u (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="kd[2]" valueReference="44" description="Derivative gain of eq (22) for y/v (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="kd[3]" valueReference="45" description="Derivative gain of eq (22) for z/w (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="kd[4]" valueReference="46" description="Derivative gain of eq (22) for psi/r (paper, section 4.2.3); tunable" causality="parameter" variability="tunable">
      <Real unit="1/s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="P[1]" valueReference="47" description="Observer gain P of eq (18) for the thrust offset of propeller 1 (paper: 0.1)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="P[2]" valueReference="48" description="Observer gain P of eq (18) for the thrust offset of propeller 2 (paper: 0.1)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="P[3]" valueReference="49" description="Observer gain P of eq (18) for the thrust offset of propeller 3 (paper: 0.1)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="P[4]" valueReference="50" description="Observer gain P of eq (18) for the thrust offset of propeller 4 (paper: 0.1)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="observer_threshold" valueReference="51" description="Singular-value threshold of the observer's solve: directions of T S_f below it are frozen" causality="parameter" variability="fixed">
      <Real min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="w_alloc[1]" valueReference="52" description="Allocation weight W of axis Fx; tunable, not all zero" causality="parameter" variability="tunable">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="w_alloc[2]" valueReference="53" description="Allocation weight W of axis Fy; tunable, not all zero" causality="parameter" variability="tunable">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="w_alloc[3]" valueReference="54" description="Allocation weight W of axis Fz; tunable, not all zero" causality="parameter" variability="tunable">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="w_alloc[4]" valueReference="55" description="Allocation weight W of axis Mpsi; tunable, not all zero" causality="parameter" variability="tunable">
      <Real min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="Ts" valueReference="56" description="Controller sample period; masters should step the controller with h = Ts" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="fault_knowledge" valueReference="57" description="Where the fault knowledge comes from: told (the fault.* inputs and the paper's observer) or estimated (the fault identifier; no fault.* input is read)" causality="parameter" variability="fixed">
      <Enumeration declaredType="FaultKnowledge" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="accel_noise_assumed" valueReference="58" description="Accelerometer noise the fault identifier assumes (a weighting of each sample against the faults' drift; keep it at or above the actual noise)" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="1e-6" start="0.02"/>
    </ScalarVariable>
    <ScalarVariable name="excitation_budget" valueReference="59" description="Largest change of any propeller's force the identifier's null-space excitation may make with qp (0 turns it off; the net force is unchanged)" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="1.0"/>
    </ScalarVariable>
    <ScalarVariable name="m" valueReference="60" description="Mass m (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="72.0"/>
    </ScalarVariable>
    <ScalarVariable name="m11" valueReference="61" description="Added mass along x, m11 (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="10.8147"/>
    </ScalarVariable>
    <ScalarVariable name="m22" valueReference="62" description="Added mass along y, m22 (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="10.8147"/>
    </ScalarVariable>
    <ScalarVariable name="m33" valueReference="63" description="Added mass along z, m33 (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="38.9521"/>
    </ScalarVariable>
    <ScalarVariable name="m66" valueReference="64" description="Added yaw inertia m66 (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="Iz" valueReference="65" description="Yaw moment of inertia Iz (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="34.5941"/>
    </ScalarVariable>
    <ScalarVariable name="Rp" valueReference="66" description="Propeller arm Rp, enters T of eq 4 (Table 1) (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="2.81"/>
    </ScalarVariable>
    <ScalarVariable name="f_max" valueReference="67" description="Largest commanded thrust of one propeller (section 2.3) (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="68" description="Gravitational acceleration (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0.0" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="buoyancy" valueReference="69" description="Buoyancy B, upward (default m g: neutral) (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="706.32"/>
    </ScalarVariable>
    <ScalarVariable name="rho" valueReference="70" description="Air density (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="kg/m3" min="0.0" start="1.225"/>
    </ScalarVariable>
    <ScalarVariable name="cd_h" valueReference="71" description="Horizontal drag coefficient of the hull (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real min="0.0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="area_h" valueReference="72" description="Horizontal drag reference area (side silhouette) (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="m2" min="0.0" start="14.883797851206218"/>
    </ScalarVariable>
    <ScalarVariable name="cd_v" valueReference="73" description="Vertical drag coefficient of the hull (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real min="0.0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="area_v" valueReference="74" description="Vertical drag reference area (plan-view disc) (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="m2" min="0.0" start="24.806329752010367"/>
    </ScalarVariable>
    <ScalarVariable name="c_r1" valueReference="75" description="Linear yaw damping (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0.0" start="0.5393957843651835"/>
    </ScalarVariable>
    <ScalarVariable name="c_r2" valueReference="76" description="Quadratic yaw damping (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2" min="0.0" start="5.393957843651835"/>
    </ScalarVariable>
    <ScalarVariable name="f_cmd[1]" valueReference="77" description="Thrust command of propeller 1 (eq 26 or the qp allocator), in [0, f_max]" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_cmd[2]" valueReference="78" description="Thrust command of propeller 2 (eq 26 or the qp allocator), in [0, f_max]" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_cmd[3]" valueReference="79" description="Thrust command of propeller 3 (eq 26 or the qp allocator), in [0, f_max]" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="f_cmd[4]" valueReference="80" description="Thrust command of propeller 4 (eq 26 or the qp allocator), in [0, f_max]" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="mu_cmd[1]" valueReference="81" description="Vectoring-angle command of propeller 1 (eq 26), in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_cmd[2]" valueReference="82" description="Vectoring-angle command of propeller 2 (eq 26), in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_cmd[3]" valueReference="83" description="Vectoring-angle command of propeller 3 (eq 26), in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_cmd[4]" valueReference="84" description="Vectoring-angle command of propeller 4 (eq 26), in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat[1]" valueReference="85" description="Thrust-offset estimate of propeller 1 after this sample's observer update (eq 20)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat[2]" valueReference="86" description="Thrust-offset estimate of propeller 2 after this sample's observer update (eq 20)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat[3]" valueReference="87" description="Thrust-offset estimate of propeller 3 after this sample's observer update (eq 20)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat[4]" valueReference="88" description="Thrust-offset estimate of propeller 4 after this sample's observer update (eq 20)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="D[1]" valueReference="89" description="Estimated fault force of axis Fx (eq 21), with the measured angles" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="D[2]" valueReference="90" description="Estimated fault force of axis Fy (eq 21), with the measured angles" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="D[3]" valueReference="91" description="Estimated fault force of axis Fz (eq 21), with the measured angles" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="D[4]" valueReference="92" description="Estimated fault force of axis Mpsi (eq 21), with the measured angles" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="U[1]" valueReference="93" description="PID force of axis Fx in body axes (eq 23)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="U[2]" valueReference="94" description="PID force of axis Fy in body axes (eq 23)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="U[3]" valueReference="95" description="PID force of axis Fz in body axes (eq 23)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="U[4]" valueReference="96" description="PID force of axis Mpsi in body axes (eq 23)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="F_des[1]" valueReference="97" description="Demanded force of axis Fx handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F_des[2]" valueReference="98" description="Demanded force of axis Fy handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F_des[3]" valueReference="99" description="Demanded force of axis Fz handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="F_des[4]" valueReference="100" description="Demanded force of axis Mpsi handed to the allocator (eq 24: U - D with compensation = force)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="alloc_error" valueReference="101" description="Weighted allocation error sqrt((T y - F_des)' W (T y - F_des)) of the command" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="alloc_status" valueReference="102" description="How the allocation was obtained: 0 exact (qp, unconstrained optimum feasible), 1 solved (qp, Clarabel), 2 fallback (qp, scaled pinv after a solver failure), 3 pinv; -1 no sample yet" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="alloc_iterations" valueReference="103" description="Clarabel iterations of the allocation (0 for exact and pinv)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="saturated" valueReference="104" description="A thrust limit binds: a command was clipped or a thrust cone is active" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="dmu_meas[1]" valueReference="105" description="Measured angle offset of propeller 1: mu[1] minus the last angle command, wrapped (0 at the first sample)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dmu_meas[2]" valueReference="106" description="Measured angle offset of propeller 2: mu[2] minus the last angle command, wrapped (0 at the first sample)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dmu_meas[3]" valueReference="107" description="Measured angle offset of propeller 3: mu[3] minus the last angle command, wrapped (0 at the first sample)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dmu_meas[4]" valueReference="108" description="Measured angle offset of propeller 4: mu[4] minus the last angle command, wrapped (0 at the first sample)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="observer_sigma_min" valueReference="109" description="Smallest singular value of T S_f(mu) diag(1 - e) in the observer's solve; directions below observer_threshold are frozen (0 at the first sample, when nothing is observed yet)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat[1]" valueReference="110" description="Efficiency-loss estimate of propeller 1 (told: the fault.e input)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat[2]" valueReference="111" description="Efficiency-loss estimate of propeller 2 (told: the fault.e input)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat[3]" valueReference="112" description="Efficiency-loss estimate of propeller 3 (told: the fault.e input)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat[4]" valueReference="113" description="Efficiency-loss estimate of propeller 4 (told: the fault.e input)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="stuck_hat[1]" valueReference="114" description="Propeller 1 is taken as stuck (estimated: its measured angle does not follow its command)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="stuck_hat[2]" valueReference="115" description="Propeller 2 is taken as stuck (estimated: its measured angle does not follow its command)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="stuck_hat[3]" valueReference="116" description="Propeller 3 is taken as stuck (estimated: its measured angle does not follow its command)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="stuck_hat[4]" valueReference="117" description="Propeller 4 is taken as stuck (estimated: its measured angle does not follow its command)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="mu_stuck_hat[1]" valueReference="118" description="Stuck angle of propeller 1 while stuck_hat[1], else its measured angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_stuck_hat[2]" valueReference="119" description="Stuck angle of propeller 2 while stuck_hat[2], else its measured angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_stuck_hat[3]" valueReference="120" description="Stuck angle of propeller 3 while stuck_hat[3], else its measured angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="mu_stuck_hat[4]" valueReference="121" description="Stuck angle of propeller 4 while stuck_hat[4], else its measured angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="wind_hat_x" valueReference="122" description="Wind estimate along inertial x (0 when told: nothing is estimated of it)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_hat_y" valueReference="123" description="Wind estimate along inertial y (0 when told: nothing is estimated of it)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_hat_z" valueReference="124" description="Wind estimate along inertial z (0 when told: nothing is estimated of it)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_std[1]" valueReference="125" description="Standard deviation of d_hat[1], at most the identifier's prior (5 N): at the prior nothing is known of it (told: the observer gives none, the prior)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_std[2]" valueReference="126" description="Standard deviation of d_hat[2], at most the identifier's prior (5 N): at the prior nothing is known of it (told: the observer gives none, the prior)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_std[3]" valueReference="127" description="Standard deviation of d_hat[3], at most the identifier's prior (5 N): at the prior nothing is known of it (told: the observer gives none, the prior)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="d_hat_std[4]" valueReference="128" description="Standard deviation of d_hat[4], at most the identifier's prior (5 N): at the prior nothing is known of it (told: the observer gives none, the prior)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="e_hat_std[1]" valueReference="129" description="Standard deviation of e_hat[1], at most the prior (0.05): at the prior nothing is known of it (told: 0)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat_std[2]" valueReference="130" description="Standard deviation of e_hat[2], at most the prior (0.05): at the prior nothing is known of it (told: 0)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat_std[3]" valueReference="131" description="Standard deviation of e_hat[3], at most the prior (0.05): at the prior nothing is known of it (told: 0)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="e_hat_std[4]" valueReference="132" description="Standard deviation of e_hat[4], at most the prior (0.05): at the prior nothing is known of it (told: 0)" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="wind_hat_std_x" valueReference="133" description="Standard deviation of wind_hat_x, at most the prior (3 m/s horizontally, 0.5 m/s vertically)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_hat_std_y" valueReference="134" description="Standard deviation of wind_hat_y, at most the prior (3 m/s horizontally, 0.5 m/s vertically)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="wind_hat_std_z" valueReference="135" description="Standard deviation of wind_hat_z, at most the prior (3 m/s horizontally, 0.5 m/s vertically)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="stuck_evidence[1]" valueReference="136" description="Commanded angle travel that propeller 1's measured angle has not followed since it last moved (0 for a servo seen moving; told: 0)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="stuck_evidence[2]" valueReference="137" description="Commanded angle travel that propeller 2's measured angle has not followed since it last moved (0 for a servo seen moving; told: 0)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="stuck_evidence[3]" valueReference="138" description="Commanded angle travel that propeller 3's measured angle has not followed since it last moved (0 for a servo seen moving; told: 0)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="stuck_evidence[4]" valueReference="139" description="Commanded angle travel that propeller 4's measured angle has not followed since it last moved (0 for a servo seen moving; told: 0)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="alloc_solver_builds" valueReference="140" description="Clarabel solvers the qp allocator has built since instantiation: one at its first solver call, then one per change of the set of stuck propellers or floor cuts (0 with pinv)" causality="output" variability="discrete">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="reconfigure_enter_margin" valueReference="141" description="yaw_mode = reconfigure gives up the yaw setpoint when the steady demand's attainable margin at psi_c falls below this" causality="parameter" variability="fixed">
      <Real min="1.0" start="1.2"/>
    </ScalarVariable>
    <ScalarVariable name="reconfigure_exit_margin" valueReference="142" description="... and returns to psi_c when the margin there is back at or above this (at least reconfigure_enter_margin: the hysteresis)" causality="parameter" variability="fixed">
      <Real min="1.0" start="1.5"/>
    </ScalarVariable>
    <ScalarVariable name="heading_rate_max" valueReference="143" description="Largest rate of the yaw command with yaw_mode = reconfigure (setpoint yaw changes are followed at this rate too)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="reconfigure_demand_tau" valueReference="144" description="Time constant of the filters of the heading demand (the PID force) and of the closing speed" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="stalemate_time" valueReference="145" description="A demand unattainable at the commanded heading while the aerostat does not close on its target for this long is a stalemate: the heading rule engages" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="stalemate_closing_speed" valueReference="146" description="Closing speed on the target below which the aerostat counts as not closing" causality="parameter" variability="fixed">
      <Real unit="m/s" min="0.0" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="arrival_radius" valueReference="147" description="Within this distance of the target no stalemate is declared (a latched one stays until the setpoint moves) and an engaged rule holds its heading" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="2.0"/>
    </ScalarVariable>
    <ScalarVariable name="attainable_margin" valueReference="148" description="yaw_mode = reconfigure: margin of the steady demand (weight minus buoyancy, the believed wind's drag, the PID's integral force) at the commanded heading for the believed faults; above 1 the propellers can hold the aerostat at rest there. -1 in the other yaw modes (not computed); 0 before the first sample" causality="output" variability="continuous">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="reconfigured" valueReference="149" description="yaw_mode = reconfigure: the yaw setpoint is given up (unattainable demand at psi_c, or a stalemate)" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="stalemate" valueReference="150" description="A stalemate is latched (until the setpoint moves): the demand was unattainable and the aerostat did not close on its target for stalemate_time" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="psi_cmd" valueReference="151" description="The yaw the PID tracked this sample: psi_c, the bearing (toward_target) or the reconfigured heading (0 before the first sample)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="command_delay" valueReference="152" description="Samples between issuing a command and the first measurement that shows it, beyond the period it is held: 0 when the plant applies each command from the communication point where it is read (a Gauss-Seidel master at h = Ts), 1 under a Jacobi master such as Ecos or fmpy.ssp (the plant applies the command of the previous macro step). The observer, the identifier and the measured angle offsets pair each measurement with the command that acted; 0 to 8" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_rate_max" valueReference="153" description="Largest angular rate of each vectoring servo, &gt; 0; INF (the default) is the paper's instantaneous actuator (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.0" max="INF" start="INF"/>
    </ScalarVariable>
    <ScalarVariable name="servo_tau" valueReference="154" description="Time constant of each vectoring servo's first-order lag; 0 (the default) is no lag (the controller's nominal model)" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="turn_weight" valueReference="155" description="Weight of qp's penalty on angle change (the squared force component across each propeller's previous direction, N^-2 relative to the axis weights); 0 is off" causality="parameter" variability="fixed">
      <Real min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="turn_limited[1]" valueReference="156" description="qp: propeller 1's angle command turned by the full mu_rate_max Ts this sample, or was held because the rate allows no turn" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="turn_limited[2]" valueReference="157" description="qp: propeller 2's angle command turned by the full mu_rate_max Ts this sample, or was held because the rate allows no turn" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="turn_limited[3]" valueReference="158" description="qp: propeller 3's angle command turned by the full mu_rate_max Ts this sample, or was held because the rate allows no turn" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="turn_limited[4]" valueReference="159" description="qp: propeller 4's angle command turned by the full mu_rate_max Ts this sample, or was held because the rate allows no turn" causality="output" variability="discrete">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="reconfigure_yaw_priority" valueReference="160" description="yaw_mode = reconfigure multiplies the allocation weight of Mpsi (w_alloc[4]) by this, so that an unattainable demand still gets the yaw moment that turns the hull to the chosen heading" causality="parameter" variability="fixed">
      <Real min="1.0" start="100.0"/>
    </ScalarVariable>
    <ScalarVariable name="reconfigure_correction_force" valueReference="161" description="yaw_mode = reconfigure counts the steady demand as held at a heading only if the propellers can also add this much force in every horizontal direction (eight probes); 0 turns the reserve off" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="10.0"/>
    </ScalarVariable>
    <ScalarVariable name="allocator_code" valueReference="162" description="`allocator` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `allocator` in force; 1 = pinv, 2 = qp select that item and take precedence over `allocator`" causality="parameter" variability="tunable">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="compensation_code" valueReference="163" description="`compensation` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `compensation` in force; 1 = none, 2 = force, 3 = actuator select that item and take precedence over `compensation`" causality="parameter" variability="tunable">
      <Integer min="0" max="3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="yaw_mode_code" valueReference="164" description="`yaw_mode` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `yaw_mode` in force; 1 = fixed, 2 = toward_target, 3 = reconfigure select that item and take precedence over `yaw_mode`" causality="parameter" variability="fixed">
      <Integer min="0" max="3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="fault_knowledge_code" valueReference="165" description="`fault_knowledge` as an Integer, for masters that do not read Enumeration variables (Ecos, libcosim): 0 (the start) leaves `fault_knowledge` in force; 1 = told, 2 = estimated select that item and take precedence over `fault_knowledge`" causality="parameter" variability="fixed">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="78" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="79" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="80" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="82" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="83" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="85" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="86" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="87" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="88" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="89" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="90" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="91" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="92" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="93" dependencies="5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="94" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
      <Unknown index="95" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
      <Unknown index="96" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
      <Unknown index="97" dependencies="1 2 3 4 5 6 7 8 9 10 11 12"/>
      <Unknown index="98" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="99" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="100" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="101" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24"/>
      <Unknown index="102" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="103" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="104" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="105" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="106" dependencies="17"/>
      <Unknown index="107" dependencies="18"/>
      <Unknown index="108" dependencies="19"/>
      <Unknown index="109" dependencies="20"/>
      <Unknown index="110" dependencies="17 18 19 20 21 22 23 24"/>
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
      <Unknown index="149" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="150" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="151" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="152" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="157" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="158" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="159" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
      <Unknown index="160" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32"/>
    </Outputs>
    <InitialUnknowns>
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
      <Unknown index="149"/>
      <Unknown index="150"/>
      <Unknown index="151"/>
      <Unknown index="152"/>
      <Unknown index="157"/>
      <Unknown index="158"/>
      <Unknown index="159"/>
      <Unknown index="160"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
