<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Leg2Dof" instantiationToken="{91833cb9-f30a-8f2a-9aa4-9e975d1bc2a6}" description="2-DOF human-robot leg (Eq 55 of Liang et al. 2024) with a virtual patient that applies the interaction force at the robot end, driven by a scenario." generationTool="rehab-fmu" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="Leg2Dof" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad3">
      <BaseUnit kg="1" m="2" s="-1" rad="-3"/>
    </Unit>
    <Unit name="N.m/rad3">
      <BaseUnit kg="1" m="2" s="-2" rad="-3"/>
    </Unit>
    <Unit name="N.m.s4/rad3">
      <BaseUnit kg="1" m="2" s="2" rad="-3"/>
    </Unit>
    <Unit name="N.m.s2/rad3">
      <BaseUnit kg="1" m="2" rad="-3"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="none: the leg logs no events"/>
    <Category name="logStatusWarning" description="calls answered with a warning"/>
    <Category name="logStatusError" description="calls answered with an error"/>
    <Category name="logStatusFatal" description="calls answered with a fatal error"/>
    <Category name="logAll" description="every log line, including call traces"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="280" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="40" description="simulation time, the independent variable" causality="independent" variability="continuous"/>
    <Float64 name="tau1" valueReference="0" description="actuation torque, hip" causality="input" variability="continuous" unit="N.m" start="78.61591142424116"/>
    <Float64 name="tau2" valueReference="1" description="actuation torque, knee" causality="input" variability="continuous" unit="N.m" start="27.186269475601097"/>
    <Float64 name="q_des1" valueReference="2" description="target hip angle the virtual patient sees" causality="input" variability="continuous" unit="rad" start="0.2617993877991494"/>
    <Float64 name="q_des2" valueReference="3" description="target knee angle the virtual patient sees" causality="input" variability="continuous" unit="rad" start="-1.0471975511965976"/>
    <Float64 name="dq_des1" valueReference="4" description="target hip speed the virtual patient sees" causality="input" variability="continuous" unit="rad/s" start="0"/>
    <Float64 name="dq_des2" valueReference="5" description="target knee speed the virtual patient sees" causality="input" variability="continuous" unit="rad/s" start="0.21932454224643017"/>
    <Float64 name="q1" valueReference="6" description="measured hip angle from the horizontal (Eq 55), with the sensor noise and delay" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="q2" valueReference="7" description="measured knee angle relative to the thigh (Eq 55), with the sensor noise and delay" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="dq1" valueReference="8" description="measured hip speed, with the sensor noise and delay" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="dq2" valueReference="9" description="measured knee speed, with the sensor noise and delay" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="Fh_x" valueReference="10" description="interaction force of the patient at the robot end, x; sampled at each communication point and held over the step (delayed with the joint sensors)" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="Fh_y" valueReference="11" description="interaction force of the patient at the robot end, y; sampled at each communication point and held over the step (delayed with the joint sensors)" causality="output" variability="discrete" initial="calculated" unit="N"/>
    <Float64 name="x" valueReference="12" description="end point x = l1 cos q1 + l2 cos(q1+q2)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="y" valueReference="13" description="end point y = l1 sin q1 + l2 sin(q1+q2)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="m1" valueReference="14" description="thigh mass" causality="parameter" variability="fixed" unit="kg" min="0" start="8"/>
    <Float64 name="m2" valueReference="15" description="calf mass" causality="parameter" variability="fixed" unit="kg" min="0" start="8"/>
    <Float64 name="l1" valueReference="16" description="thigh length" causality="parameter" variability="fixed" unit="m" min="0" start="0.5"/>
    <Float64 name="l2" valueReference="17" description="calf length" causality="parameter" variability="fixed" unit="m" min="0" start="0.6"/>
    <Float64 name="lc1" valueReference="18" description="hip to thigh centre of mass" causality="parameter" variability="fixed" unit="m" min="0" start="0.3"/>
    <Float64 name="lc2" valueReference="19" description="knee to calf centre of mass" causality="parameter" variability="fixed" unit="m" min="0" start="0.4"/>
    <Float64 name="g" valueReference="20" description="acceleration of gravity" causality="parameter" variability="fixed" unit="m/s2" min="0" start="9.81"/>
    <Float64 name="I1c" valueReference="21" description="thigh inertia about its centre of mass (Eq 55: 0, point masses)" causality="parameter" variability="fixed" unit="kg.m2" min="0" start="0"/>
    <Float64 name="I2c" valueReference="22" description="calf inertia about its centre of mass (Eq 55: 0, point masses)" causality="parameter" variability="fixed" unit="kg.m2" min="0" start="0"/>
    <Float64 name="b1" valueReference="23" description="viscous damping of the hip" causality="parameter" variability="fixed" unit="N.m.s/rad" min="0" start="0"/>
    <Float64 name="b2" valueReference="24" description="viscous damping of the knee" causality="parameter" variability="fixed" unit="N.m.s/rad" min="0" start="0"/>
    <Float64 name="fc1" valueReference="25" description="Coulomb friction of the hip, fc1 tanh(dq1/fc_speed)" causality="parameter" variability="fixed" unit="N.m" min="0" start="0"/>
    <Float64 name="fc2" valueReference="26" description="Coulomb friction of the knee, fc2 tanh(dq2/fc_speed)" causality="parameter" variability="fixed" unit="N.m" min="0" start="0"/>
    <Float64 name="fc_speed" valueReference="27" description="speed over which the Coulomb friction rises to its full value" causality="parameter" variability="fixed" unit="rad/s" min="0" start="0.01"/>
    <Float64 name="k1" valueReference="28" description="passive elastic moment of the hip, -k1 (q1 - q1_rest)" causality="parameter" variability="fixed" unit="N.m/rad" min="0" start="0"/>
    <Float64 name="k2" valueReference="29" description="passive elastic moment of the knee, -k2 (q2 - q2_rest)" causality="parameter" variability="fixed" unit="N.m/rad" min="0" start="0"/>
    <Float64 name="q1_rest" valueReference="30" description="hip angle where the passive moment vanishes" causality="parameter" variability="fixed" unit="rad" start="0.5235987755982989"/>
    <Float64 name="q2_rest" valueReference="31" description="knee angle where the passive moment vanishes" causality="parameter" variability="fixed" unit="rad" start="-1.0471975511965979"/>
    <Float64 name="noise_q" valueReference="32" description="standard deviation of the Gaussian noise on the measured angles q1, q2" causality="parameter" variability="fixed" unit="rad" min="0" start="0"/>
    <Float64 name="noise_dq" valueReference="33" description="standard deviation of the Gaussian noise on the measured speeds dq1, dq2" causality="parameter" variability="fixed" unit="rad/s" min="0" start="0"/>
    <Int32 name="noise_seed" valueReference="34" description="seed of the sensor noise (the same seed gives the same noise)" causality="parameter" variability="fixed" start="1"/>
    <Int32 name="delay_steps" valueReference="35" description="sensor delay in communication steps (0 to 1000): the outputs q, dq, Fh are those of that many steps ago" causality="parameter" variability="fixed" start="0"/>
    <Float64 name="q1_0" valueReference="36" description="initial hip angle (7 pi/36)" causality="parameter" variability="fixed" unit="rad" start="0.6108652381980153"/>
    <Float64 name="q2_0" valueReference="37" description="initial knee angle (-13 pi/36)" causality="parameter" variability="fixed" unit="rad" start="-1.1344640137963142"/>
    <Float64 name="max_substep" valueReference="38" description="longest RK4 sub-step inside a communication step" causality="parameter" variability="fixed" unit="s" min="0" start="0.00025"/>
    <String name="scenario" valueReference="39" description="virtual patient scenario: paper, passive, weak, strong, or a file &lt;name&gt;.toml in resources/" causality="parameter" variability="fixed">
      <Start value="paper"/>
    </String>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
  </ModelStructure>
</fmiModelDescription>
