<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Aerostat" instantiationToken="{3f41a61e-8e9e-1e02-ee25-db23d0f3e9b9}" description="Multi-vectored-propeller aerostat (Chen et al. 2022): 4-DOF dynamics, four vectored propellers and their actuator faults, RK4 inside each step" generationTool="aerostat-ftc fmu crate (FMI 3.0 through fmi-export)" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="Aerostat" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="false" canSerializeFMUState="false" canBeInstantiatedOnlyOncePerProcess="false" hasEventMode="false" providesIntermediateUpdate="false" canReturnEarlyAfterIntermediateUpdate="false" providesEvaluateDiscreteStates="false"/>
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
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="s" unit="s"/>
    <Float64Type name="N" unit="N"/>
    <Float64Type name="rad" unit="rad"/>
    <Float64Type name="m/s" unit="m/s"/>
    <Float64Type name="kg" unit="kg"/>
    <Float64Type name="kg.m2" unit="kg.m2"/>
    <Float64Type name="m" unit="m"/>
    <Float64Type name="m/s2" unit="m/s2"/>
    <Float64Type name="kg/m3" unit="kg/m3"/>
    <Float64Type name="m2" unit="m2"/>
    <Float64Type name="N.m.s" unit="N.m.s"/>
    <Float64Type name="N.m.s2" unit="N.m.s2"/>
    <Float64Type name="rad/s" unit="rad/s"/>
    <Float64Type name="rad/s2" unit="rad/s2"/>
    <Float64Type name="N.m" unit="N.m"/>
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
    <Float64 name="f_cmd" valueReference="1" description="Commanded thrust of propeller i; the actuator clips it to [0, f_max]" causality="input" variability="continuous" declaredType="N" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="mu_cmd" valueReference="2" description="Commanded vectoring angle of propeller i; wrapped to (-pi, pi], 0 pushes up" causality="input" variability="continuous" declaredType="rad" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fault.df" valueReference="3" description="Thrust offset fault of propeller i (eq 10), added to the clipped thrust" causality="input" variability="continuous" declaredType="N" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fault.dmu" valueReference="4" description="Angle offset fault of propeller i (eq 10), ignored while stuck" causality="input" variability="continuous" declaredType="rad" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fault.e" valueReference="5" description="Efficiency loss of propeller i (eq 12): fraction of thrust lost, 0 healthy" causality="input" variability="continuous" min="0.0" max="1.0" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Boolean name="fault.stuck" valueReference="6" description="Propeller i's vectoring angle is stuck at fault.mu_stuck (eq 12)" causality="input" variability="discrete" start="false false false false">
      <Dimension start="4"/>
    </Boolean>
    <Float64 name="fault.mu_stuck" valueReference="7" description="Angle at which propeller i is stuck while fault.stuck[i]" causality="input" variability="continuous" declaredType="rad" start="0.0 0.0 0.0 0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="wind_x" valueReference="8" description="Wind velocity along inertial x (the drag acts on the airspeed)" causality="input" variability="continuous" declaredType="m/s" start="0.0"/>
    <Float64 name="wind_y" valueReference="9" description="Wind velocity along inertial y (the drag acts on the airspeed)" causality="input" variability="continuous" declaredType="m/s" start="0.0"/>
    <Float64 name="wind_z" valueReference="10" description="Wind velocity along inertial z (the drag acts on the airspeed)" causality="input" variability="continuous" declaredType="m/s" start="0.0"/>
    <Float64 name="m" valueReference="11" description="Mass m (Table 1)" causality="parameter" variability="fixed" declaredType="kg" min="0.0" start="72.0"/>
    <Float64 name="m11" valueReference="12" description="Added mass along x, m11 (Table 1)" causality="parameter" variability="fixed" declaredType="kg" min="0.0" start="10.8147"/>
    <Float64 name="m22" valueReference="13" description="Added mass along y, m22 (Table 1)" causality="parameter" variability="fixed" declaredType="kg" min="0.0" start="10.8147"/>
    <Float64 name="m33" valueReference="14" description="Added mass along z, m33 (Table 1)" causality="parameter" variability="fixed" declaredType="kg" min="0.0" start="38.9521"/>
    <Float64 name="m66" valueReference="15" description="Added yaw inertia m66 (Table 1)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0.0" start="0.0"/>
    <Float64 name="Iz" valueReference="16" description="Yaw moment of inertia Iz (Table 1)" causality="parameter" variability="fixed" declaredType="kg.m2" min="0.0" start="34.5941"/>
    <Float64 name="Rp" valueReference="17" description="Propeller arm Rp, enters T of eq 4 (Table 1)" causality="parameter" variability="fixed" declaredType="m" min="0.0" start="2.81"/>
    <Float64 name="f_max" valueReference="18" description="Largest commanded thrust of one propeller (section 2.3)" causality="parameter" variability="fixed" declaredType="N" min="0.0" start="20.0"/>
    <Float64 name="g" valueReference="19" description="Gravitational acceleration" causality="parameter" variability="fixed" declaredType="m/s2" min="0.0" start="9.81"/>
    <Float64 name="buoyancy" valueReference="20" description="Buoyancy B, upward (default m g: neutral)" causality="parameter" variability="fixed" declaredType="N" min="0.0" start="706.32"/>
    <Float64 name="rho" valueReference="21" description="Air density" causality="parameter" variability="fixed" declaredType="kg/m3" min="0.0" start="1.225"/>
    <Float64 name="cd_h" valueReference="22" description="Horizontal drag coefficient of the hull" causality="parameter" variability="fixed" min="0.0" start="0.3"/>
    <Float64 name="area_h" valueReference="23" description="Horizontal drag reference area (side silhouette)" causality="parameter" variability="fixed" declaredType="m2" min="0.0" start="14.883797851206218"/>
    <Float64 name="cd_v" valueReference="24" description="Vertical drag coefficient of the hull" causality="parameter" variability="fixed" min="0.0" start="0.3"/>
    <Float64 name="area_v" valueReference="25" description="Vertical drag reference area (plan-view disc)" causality="parameter" variability="fixed" declaredType="m2" min="0.0" start="24.806329752010367"/>
    <Float64 name="c_r1" valueReference="26" description="Linear yaw damping" causality="parameter" variability="fixed" declaredType="N.m.s" min="0.0" start="0.5393957843651835"/>
    <Float64 name="c_r2" valueReference="27" description="Quadratic yaw damping" causality="parameter" variability="fixed" declaredType="N.m.s2" min="0.0" start="5.393957843651835"/>
    <Float64 name="h_int" valueReference="28" description="Internal RK4 step inside each communication step" causality="parameter" variability="fixed" declaredType="s" min="0.0" start="0.001"/>
    <Float64 name="x0" valueReference="29" description="Initial value of North position x (inertial, z down)" causality="parameter" variability="fixed" declaredType="m" start="0.0"/>
    <Float64 name="y0" valueReference="30" description="Initial value of East position y (inertial)" causality="parameter" variability="fixed" declaredType="m" start="0.0"/>
    <Float64 name="z0" valueReference="31" description="Initial value of Down position z (inertial; negative is up)" causality="parameter" variability="fixed" declaredType="m" start="0.0"/>
    <Float64 name="psi0" valueReference="32" description="Initial value of Yaw angle psi" causality="parameter" variability="fixed" declaredType="rad" start="0.0"/>
    <Float64 name="u0" valueReference="33" description="Initial value of Surge velocity u (body)" causality="parameter" variability="fixed" declaredType="m/s" start="0.0"/>
    <Float64 name="v0" valueReference="34" description="Initial value of Sway velocity v (body)" causality="parameter" variability="fixed" declaredType="m/s" start="0.0"/>
    <Float64 name="w0" valueReference="35" description="Initial value of Heave velocity w (body, down)" causality="parameter" variability="fixed" declaredType="m/s" start="0.0"/>
    <Float64 name="r0" valueReference="36" description="Initial value of Yaw rate r" causality="parameter" variability="fixed" declaredType="rad/s" start="0.0"/>
    <Float64 name="accel_noise" valueReference="37" description="Standard deviation of white noise on the measured accelerations udot, vdot, wdot (m/s2) and rdot (rad/s2), one sample per step; 0 is a perfect accelerometer" causality="parameter" variability="fixed" declaredType="m/s2" min="0.0" start="0.0"/>
    <Int32 name="noise_seed" valueReference="38" description="Seed of the accelerometer noise (the same seed gives the same noise)" causality="parameter" variability="fixed" start="1"/>
    <Float64 name="x" valueReference="39" description="North position x (inertial, z down)" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="y" valueReference="40" description="East position y (inertial)" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="z" valueReference="41" description="Down position z (inertial; negative is up)" causality="output" variability="continuous" declaredType="m"/>
    <Float64 name="psi" valueReference="42" description="Yaw angle psi" causality="output" variability="continuous" declaredType="rad"/>
    <Float64 name="u" valueReference="43" description="Surge velocity u (body)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="v" valueReference="44" description="Sway velocity v (body)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="w" valueReference="45" description="Heave velocity w (body, down)" causality="output" variability="continuous" declaredType="m/s"/>
    <Float64 name="r" valueReference="46" description="Yaw rate r" causality="output" variability="continuous" declaredType="rad/s"/>
    <Float64 name="udot" valueReference="47" description="Body acceleration udot at the current state under the held inputs (eq 2)" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="vdot" valueReference="48" description="Body acceleration vdot at the current state under the held inputs (eq 2)" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="wdot" valueReference="49" description="Body acceleration wdot at the current state under the held inputs (eq 2)" causality="output" variability="continuous" declaredType="m/s2"/>
    <Float64 name="rdot" valueReference="50" description="Body acceleration rdot at the current state under the held inputs (eq 2)" causality="output" variability="continuous" declaredType="rad/s2"/>
    <Float64 name="f" valueReference="51" description="Actual thrust of propeller i: (1 - e)(f + df)" causality="output" variability="continuous" declaredType="N" min="0.0">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="mu" valueReference="52" description="Actual (measured) vectoring angle of propeller i, in (-pi, pi]" causality="output" variability="continuous" declaredType="rad" min="-3.141592653589793" max="3.141592653589793">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fH" valueReference="53" description="Actual horizontal indirect force of propeller i (eq 3)" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="fV" valueReference="54" description="Actual vertical indirect force of propeller i (eq 3; negative is up)" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="Fx" valueReference="55" description="Actual direct force Fx = T [fH; fV] (eq 4)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="Fy" valueReference="56" description="Actual direct force Fy = T [fH; fV] (eq 4)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="Fz" valueReference="57" description="Actual direct force Fz = T [fH; fV] (eq 4)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="Mpsi" valueReference="58" description="Actual direct force Mpsi = T [fH; fV] (eq 4)" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="dfH" valueReference="59" description="Horizontal fault force of propeller i: actual minus nominal (eq 9)" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="dfV" valueReference="60" description="Vertical fault force of propeller i: actual minus nominal (eq 9)" causality="output" variability="continuous" declaredType="N">
      <Dimension start="4"/>
    </Float64>
    <Float64 name="dFx" valueReference="61" description="Direct fault force dFx: actual minus nominal (eq 14, 16)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="dFy" valueReference="62" description="Direct fault force dFy: actual minus nominal (eq 14, 16)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="dFz" valueReference="63" description="Direct fault force dFz: actual minus nominal (eq 14, 16)" causality="output" variability="continuous" declaredType="N"/>
    <Float64 name="dMpsi" valueReference="64" description="Direct fault force dMpsi: actual minus nominal (eq 14, 16)" causality="output" variability="continuous" declaredType="N.m"/>
    <Float64 name="mu_rate_max" valueReference="65" description="Largest angular rate of each vectoring servo, &gt; 0; INF (the default) is the paper's instantaneous actuator" causality="parameter" variability="fixed" declaredType="rad/s" min="0.0" max="INF" start="INF"/>
    <Float64 name="servo_tau" valueReference="66" description="Time constant of each vectoring servo's first-order lag; 0 (the default) is no lag" causality="parameter" variability="fixed" declaredType="s" min="0.0" start="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="39" dependencies=""/>
    <Output valueReference="40" dependencies=""/>
    <Output valueReference="41" dependencies=""/>
    <Output valueReference="42" dependencies=""/>
    <Output valueReference="43" dependencies=""/>
    <Output valueReference="44" dependencies=""/>
    <Output valueReference="45" dependencies=""/>
    <Output valueReference="46" dependencies=""/>
    <Output valueReference="47" dependencies="1 2 3 4 5 6 7 8 9 10"/>
    <Output valueReference="48" dependencies="1 2 3 4 5 6 7 8 9 10"/>
    <Output valueReference="49" dependencies="1 2 3 4 5 6 7 8 9 10"/>
    <Output valueReference="50" dependencies="1 2 3 4 5 6 7 8 9 10"/>
    <Output valueReference="51" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="52" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="53" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="54" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="55" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="56" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="57" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="58" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="59" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="60" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="61" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="62" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="63" dependencies="1 2 3 4 5 6 7"/>
    <Output valueReference="64" dependencies="1 2 3 4 5 6 7"/>
    <InitialUnknown valueReference="39"/>
    <InitialUnknown valueReference="40"/>
    <InitialUnknown valueReference="41"/>
    <InitialUnknown valueReference="42"/>
    <InitialUnknown valueReference="43"/>
    <InitialUnknown valueReference="44"/>
    <InitialUnknown valueReference="45"/>
    <InitialUnknown valueReference="46"/>
    <InitialUnknown valueReference="47"/>
    <InitialUnknown valueReference="48"/>
    <InitialUnknown valueReference="49"/>
    <InitialUnknown valueReference="50"/>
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
  </ModelStructure>
</fmiModelDescription>
