<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Aerostat" guid="{9a0548b4-a214-5990-b189-7cbf87554674}" description="Multi-vectored-propeller aerostat (Chen et al. 2022): 4-DOF dynamics, four vectored propellers and their actuator faults, RK4 inside each step" generationTool="aerostat-ftc fmu crate" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Aerostat" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" canNotUseMemoryManagementFunctions="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" providesDirectionalDerivative="false"/>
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
  </UnitDefinitions>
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
    <ScalarVariable name="f_cmd[1]" valueReference="0" description="Commanded thrust of propeller 1; the actuator clips it to [0, f_max]" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f_cmd[2]" valueReference="1" description="Commanded thrust of propeller 2; the actuator clips it to [0, f_max]" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f_cmd[3]" valueReference="2" description="Commanded thrust of propeller 3; the actuator clips it to [0, f_max]" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f_cmd[4]" valueReference="3" description="Commanded thrust of propeller 4; the actuator clips it to [0, f_max]" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_cmd[1]" valueReference="4" description="Commanded vectoring angle of propeller 1; wrapped to (-pi, pi], 0 pushes up" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_cmd[2]" valueReference="5" description="Commanded vectoring angle of propeller 2; wrapped to (-pi, pi], 0 pushes up" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_cmd[3]" valueReference="6" description="Commanded vectoring angle of propeller 3; wrapped to (-pi, pi], 0 pushes up" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu_cmd[4]" valueReference="7" description="Commanded vectoring angle of propeller 4; wrapped to (-pi, pi], 0 pushes up" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.df[1]" valueReference="8" description="Thrust offset fault of propeller 1 (eq 10), added to the clipped thrust" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.df[2]" valueReference="9" description="Thrust offset fault of propeller 2 (eq 10), added to the clipped thrust" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.df[3]" valueReference="10" description="Thrust offset fault of propeller 3 (eq 10), added to the clipped thrust" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.df[4]" valueReference="11" description="Thrust offset fault of propeller 4 (eq 10), added to the clipped thrust" causality="input" variability="continuous">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.dmu[1]" valueReference="12" description="Angle offset fault of propeller 1 (eq 10), ignored while stuck" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.dmu[2]" valueReference="13" description="Angle offset fault of propeller 2 (eq 10), ignored while stuck" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.dmu[3]" valueReference="14" description="Angle offset fault of propeller 3 (eq 10), ignored while stuck" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.dmu[4]" valueReference="15" description="Angle offset fault of propeller 4 (eq 10), ignored while stuck" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.e[1]" valueReference="16" description="Efficiency loss of propeller 1 (eq 12): fraction of thrust lost, 0 healthy" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.e[2]" valueReference="17" description="Efficiency loss of propeller 2 (eq 12): fraction of thrust lost, 0 healthy" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.e[3]" valueReference="18" description="Efficiency loss of propeller 3 (eq 12): fraction of thrust lost, 0 healthy" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.e[4]" valueReference="19" description="Efficiency loss of propeller 4 (eq 12): fraction of thrust lost, 0 healthy" causality="input" variability="continuous">
      <Real min="0.0" max="1.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.stuck[1]" valueReference="20" description="Propeller 1's vectoring angle is stuck at fault.mu_stuck (eq 12)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault.stuck[2]" valueReference="21" description="Propeller 2's vectoring angle is stuck at fault.mu_stuck (eq 12)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault.stuck[3]" valueReference="22" description="Propeller 3's vectoring angle is stuck at fault.mu_stuck (eq 12)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault.stuck[4]" valueReference="23" description="Propeller 4's vectoring angle is stuck at fault.mu_stuck (eq 12)" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="fault.mu_stuck[1]" valueReference="24" description="Angle at which propeller 1 is stuck while fault.stuck[1]" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.mu_stuck[2]" valueReference="25" description="Angle at which propeller 2 is stuck while fault.stuck[2]" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.mu_stuck[3]" valueReference="26" description="Angle at which propeller 3 is stuck while fault.stuck[3]" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="fault.mu_stuck[4]" valueReference="27" description="Angle at which propeller 4 is stuck while fault.stuck[4]" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="wind_x" valueReference="28" description="Wind velocity along inertial x (the drag acts on the airspeed)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="wind_y" valueReference="29" description="Wind velocity along inertial y (the drag acts on the airspeed)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="wind_z" valueReference="30" description="Wind velocity along inertial z (the drag acts on the airspeed)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="m" valueReference="31" description="Mass m (Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="72.0"/>
    </ScalarVariable>
    <ScalarVariable name="m11" valueReference="32" description="Added mass along x, m11 (Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="10.8147"/>
    </ScalarVariable>
    <ScalarVariable name="m22" valueReference="33" description="Added mass along y, m22 (Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="10.8147"/>
    </ScalarVariable>
    <ScalarVariable name="m33" valueReference="34" description="Added mass along z, m33 (Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0.0" start="38.9521"/>
    </ScalarVariable>
    <ScalarVariable name="m66" valueReference="35" description="Added yaw inertia m66 (Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="Iz" valueReference="36" description="Yaw moment of inertia Iz (Table 1)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0.0" start="34.5941"/>
    </ScalarVariable>
    <ScalarVariable name="Rp" valueReference="37" description="Propeller arm Rp, enters T of eq 4 (Table 1)" causality="parameter" variability="fixed">
      <Real unit="m" min="0.0" start="2.81"/>
    </ScalarVariable>
    <ScalarVariable name="f_max" valueReference="38" description="Largest commanded thrust of one propeller (section 2.3)" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="20.0"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="39" description="Gravitational acceleration" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0.0" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="buoyancy" valueReference="40" description="Buoyancy B, upward (default m g: neutral)" causality="parameter" variability="fixed">
      <Real unit="N" min="0.0" start="706.32"/>
    </ScalarVariable>
    <ScalarVariable name="rho" valueReference="41" description="Air density" causality="parameter" variability="fixed">
      <Real unit="kg/m3" min="0.0" start="1.225"/>
    </ScalarVariable>
    <ScalarVariable name="cd_h" valueReference="42" description="Horizontal drag coefficient of the hull" causality="parameter" variability="fixed">
      <Real min="0.0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="area_h" valueReference="43" description="Horizontal drag reference area (side silhouette)" causality="parameter" variability="fixed">
      <Real unit="m2" min="0.0" start="14.883797851206218"/>
    </ScalarVariable>
    <ScalarVariable name="cd_v" valueReference="44" description="Vertical drag coefficient of the hull" causality="parameter" variability="fixed">
      <Real min="0.0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="area_v" valueReference="45" description="Vertical drag reference area (plan-view disc)" causality="parameter" variability="fixed">
      <Real unit="m2" min="0.0" start="24.806329752010367"/>
    </ScalarVariable>
    <ScalarVariable name="c_r1" valueReference="46" description="Linear yaw damping" causality="parameter" variability="fixed">
      <Real unit="N.m.s" min="0.0" start="0.5393957843651835"/>
    </ScalarVariable>
    <ScalarVariable name="c_r2" valueReference="47" description="Quadratic yaw damping" causality="parameter" variability="fixed">
      <Real unit="N.m.s2" min="0.0" start="5.393957843651835"/>
    </ScalarVariable>
    <ScalarVariable name="h_int" valueReference="48" description="Internal RK4 step inside each communication step" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="x0" valueReference="49" description="Initial value of North position x (inertial, z down)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="y0" valueReference="50" description="Initial value of East position y (inertial)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="z0" valueReference="51" description="Initial value of Down position z (inertial; negative is up)" causality="parameter" variability="fixed">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="psi0" valueReference="52" description="Initial value of Yaw angle psi" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="u0" valueReference="53" description="Initial value of Surge velocity u (body)" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="v0" valueReference="54" description="Initial value of Sway velocity v (body)" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="w0" valueReference="55" description="Initial value of Heave velocity w (body, down)" causality="parameter" variability="fixed">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="r0" valueReference="56" description="Initial value of Yaw rate r" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="accel_noise" valueReference="57" description="Standard deviation of white noise on the measured accelerations udot, vdot, wdot (m/s2) and rdot (rad/s2), one sample per step; 0 is a perfect accelerometer" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="noise_seed" valueReference="58" description="Seed of the accelerometer noise (the same seed gives the same noise)" causality="parameter" variability="fixed">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="59" description="North position x (inertial, z down)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="60" description="East position y (inertial)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="z" valueReference="61" description="Down position z (inertial; negative is up)" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="psi" valueReference="62" description="Yaw angle psi" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="63" description="Surge velocity u (body)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="v" valueReference="64" description="Sway velocity v (body)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="w" valueReference="65" description="Heave velocity w (body, down)" causality="output" variability="continuous">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="r" valueReference="66" description="Yaw rate r" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="udot" valueReference="67" description="Body acceleration udot at the current state under the held inputs (eq 2)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="vdot" valueReference="68" description="Body acceleration vdot at the current state under the held inputs (eq 2)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="wdot" valueReference="69" description="Body acceleration wdot at the current state under the held inputs (eq 2)" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="rdot" valueReference="70" description="Body acceleration rdot at the current state under the held inputs (eq 2)" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <ScalarVariable name="f[1]" valueReference="71" description="Actual thrust of propeller 1: (1 - e)(f + df)" causality="output" variability="continuous">
      <Real unit="N" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[2]" valueReference="72" description="Actual thrust of propeller 2: (1 - e)(f + df)" causality="output" variability="continuous">
      <Real unit="N" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[3]" valueReference="73" description="Actual thrust of propeller 3: (1 - e)(f + df)" causality="output" variability="continuous">
      <Real unit="N" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="f[4]" valueReference="74" description="Actual thrust of propeller 4: (1 - e)(f + df)" causality="output" variability="continuous">
      <Real unit="N" min="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="mu[1]" valueReference="75" description="Actual (measured) vectoring angle of propeller 1, in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="mu[2]" valueReference="76" description="Actual (measured) vectoring angle of propeller 2, in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="mu[3]" valueReference="77" description="Actual (measured) vectoring angle of propeller 3, in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="mu[4]" valueReference="78" description="Actual (measured) vectoring angle of propeller 4, in (-pi, pi]" causality="output" variability="continuous">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793"/>
    </ScalarVariable>
    <ScalarVariable name="fH[1]" valueReference="79" description="Actual horizontal indirect force of propeller 1 (eq 3)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fH[2]" valueReference="80" description="Actual horizontal indirect force of propeller 2 (eq 3)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fH[3]" valueReference="81" description="Actual horizontal indirect force of propeller 3 (eq 3)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fH[4]" valueReference="82" description="Actual horizontal indirect force of propeller 4 (eq 3)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fV[1]" valueReference="83" description="Actual vertical indirect force of propeller 1 (eq 3; negative is up)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fV[2]" valueReference="84" description="Actual vertical indirect force of propeller 2 (eq 3; negative is up)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fV[3]" valueReference="85" description="Actual vertical indirect force of propeller 3 (eq 3; negative is up)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="fV[4]" valueReference="86" description="Actual vertical indirect force of propeller 4 (eq 3; negative is up)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Fx" valueReference="87" description="Actual direct force Fx = T [fH; fV] (eq 4)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Fy" valueReference="88" description="Actual direct force Fy = T [fH; fV] (eq 4)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Fz" valueReference="89" description="Actual direct force Fz = T [fH; fV] (eq 4)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Mpsi" valueReference="90" description="Actual direct force Mpsi = T [fH; fV] (eq 4)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="dfH[1]" valueReference="91" description="Horizontal fault force of propeller 1: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfH[2]" valueReference="92" description="Horizontal fault force of propeller 2: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfH[3]" valueReference="93" description="Horizontal fault force of propeller 3: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfH[4]" valueReference="94" description="Horizontal fault force of propeller 4: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfV[1]" valueReference="95" description="Vertical fault force of propeller 1: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfV[2]" valueReference="96" description="Vertical fault force of propeller 2: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfV[3]" valueReference="97" description="Vertical fault force of propeller 3: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dfV[4]" valueReference="98" description="Vertical fault force of propeller 4: actual minus nominal (eq 9)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dFx" valueReference="99" description="Direct fault force dFx: actual minus nominal (eq 14, 16)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dFy" valueReference="100" description="Direct fault force dFy: actual minus nominal (eq 14, 16)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dFz" valueReference="101" description="Direct fault force dFz: actual minus nominal (eq 14, 16)" causality="output" variability="continuous">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="dMpsi" valueReference="102" description="Direct fault force dMpsi: actual minus nominal (eq 14, 16)" causality="output" variability="continuous">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="mu_rate_max" valueReference="103" description="Largest angular rate of each vectoring servo, &gt; 0; INF (the default) is the paper's instantaneous actuator" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0.0" max="INF" start="INF"/>
    </ScalarVariable>
    <ScalarVariable name="servo_tau" valueReference="104" description="Time constant of each vectoring servo's first-order lag; 0 (the default) is no lag" causality="parameter" variability="fixed">
      <Real unit="s" min="0.0" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31"/>
      <Unknown index="69" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31"/>
      <Unknown index="70" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31"/>
      <Unknown index="71" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31"/>
      <Unknown index="72" dependencies="1 5 9 13 17 21 25"/>
      <Unknown index="73" dependencies="2 6 10 14 18 22 26"/>
      <Unknown index="74" dependencies="3 7 11 15 19 23 27"/>
      <Unknown index="75" dependencies="4 8 12 16 20 24 28"/>
      <Unknown index="76" dependencies="1 5 9 13 17 21 25"/>
      <Unknown index="77" dependencies="2 6 10 14 18 22 26"/>
      <Unknown index="78" dependencies="3 7 11 15 19 23 27"/>
      <Unknown index="79" dependencies="4 8 12 16 20 24 28"/>
      <Unknown index="80" dependencies="1 5 9 13 17 21 25"/>
      <Unknown index="81" dependencies="2 6 10 14 18 22 26"/>
      <Unknown index="82" dependencies="3 7 11 15 19 23 27"/>
      <Unknown index="83" dependencies="4 8 12 16 20 24 28"/>
      <Unknown index="84" dependencies="1 5 9 13 17 21 25"/>
      <Unknown index="85" dependencies="2 6 10 14 18 22 26"/>
      <Unknown index="86" dependencies="3 7 11 15 19 23 27"/>
      <Unknown index="87" dependencies="4 8 12 16 20 24 28"/>
      <Unknown index="88" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28"/>
      <Unknown index="89" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28"/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28"/>
      <Unknown index="91" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28"/>
      <Unknown index="92" dependencies="1 5 9 13 17 21 25"/>
      <Unknown index="93" dependencies="2 6 10 14 18 22 26"/>
      <Unknown index="94" dependencies="3 7 11 15 19 23 27"/>
      <Unknown index="95" dependencies="4 8 12 16 20 24 28"/>
      <Unknown index="96" dependencies="1 5 9 13 17 21 25"/>
      <Unknown index="97" dependencies="2 6 10 14 18 22 26"/>
      <Unknown index="98" dependencies="3 7 11 15 19 23 27"/>
      <Unknown index="99" dependencies="4 8 12 16 20 24 28"/>
      <Unknown index="100" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28"/>
      <Unknown index="101" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28"/>
      <Unknown index="102" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28"/>
      <Unknown index="103" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
      <Unknown index="74"/>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
