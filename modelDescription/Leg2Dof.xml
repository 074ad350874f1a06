<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Leg2Dof" guid="{91833cb9-f30a-8f2a-9aa4-9e975d1bc2a6}" description="2-DOF human-robot leg (Eq 55 of Liang et al. 2024) with a virtual patient that applies the interaction force at the robot end, driven by a scenario." generationTool="rehab-fmu" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Leg2Dof" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="tau1" valueReference="0" description="actuation torque, hip" causality="input" variability="continuous">
      <Real unit="N.m" start="78.61591142424116"/>
    </ScalarVariable>
    <ScalarVariable name="tau2" valueReference="1" description="actuation torque, knee" causality="input" variability="continuous">
      <Real unit="N.m" start="27.186269475601097"/>
    </ScalarVariable>
    <ScalarVariable name="q_des1" valueReference="2" description="target hip angle the virtual patient sees" causality="input" variability="continuous">
      <Real unit="rad" start="0.2617993877991494"/>
    </ScalarVariable>
    <ScalarVariable name="q_des2" valueReference="3" description="target knee angle the virtual patient sees" causality="input" variability="continuous">
      <Real unit="rad" start="-1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="dq_des1" valueReference="4" description="target hip speed the virtual patient sees" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dq_des2" valueReference="5" description="target knee speed the virtual patient sees" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.21932454224643017"/>
    </ScalarVariable>
    <ScalarVariable name="q1" valueReference="6" description="measured hip angle from the horizontal (Eq 55), with the sensor noise and delay" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q2" valueReference="7" description="measured knee angle relative to the thigh (Eq 55), with the sensor noise and delay" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dq1" valueReference="8" description="measured hip speed, with the sensor noise and delay" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dq2" valueReference="9" description="measured knee speed, with the sensor noise and delay" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="Fh_x" valueReference="10" description="interaction force of the patient at the robot end, x; sampled at each communication point and held over the step (delayed with the joint sensors)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="Fh_y" valueReference="11" description="interaction force of the patient at the robot end, y; sampled at each communication point and held over the step (delayed with the joint sensors)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="x" valueReference="12" description="end point x = l1 cos q1 + l2 cos(q1+q2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="13" description="end point y = l1 sin q1 + l2 sin(q1+q2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="m1" valueReference="14" description="thigh mass" causality="parameter" variability="fixed">
      <Real unit="kg" min="0" start="8"/>
    </ScalarVariable>
    <ScalarVariable name="m2" valueReference="15" description="calf mass" causality="parameter" variability="fixed">
      <Real unit="kg" min="0" start="8"/>
    </ScalarVariable>
    <ScalarVariable name="l1" valueReference="16" description="thigh length" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="l2" valueReference="17" description="calf length" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="lc1" valueReference="18" description="hip to thigh centre of mass" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="lc2" valueReference="19" description="knee to calf centre of mass" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="20" description="acceleration of gravity" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="I1c" valueReference="21" description="thigh inertia about its centre of mass (Eq 55: 0, point masses)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="I2c" valueReference="22" description="calf inertia about its centre of mass (Eq 55: 0, point masses)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="b1" valueReference="23" description="viscous damping of the hip" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="b2" valueReference="24" description="viscous damping of the knee" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="fc1" valueReference="25" description="Coulomb friction of the hip, fc1 tanh(dq1/fc_speed)" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="fc2" valueReference="26" description="Coulomb friction of the knee, fc2 tanh(dq2/fc_speed)" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="fc_speed" valueReference="27" description="speed over which the Coulomb friction rises to its full value" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0" start="0.01"/>
    </ScalarVariable>
    <ScalarVariable name="k1" valueReference="28" description="passive elastic moment of the hip, -k1 (q1 - q1_rest)" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="k2" valueReference="29" description="passive elastic moment of the knee, -k2 (q2 - q2_rest)" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q1_rest" valueReference="30" description="hip angle where the passive moment vanishes" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.5235987755982989"/>
    </ScalarVariable>
    <ScalarVariable name="q2_rest" valueReference="31" description="knee angle where the passive moment vanishes" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.0471975511965979"/>
    </ScalarVariable>
    <ScalarVariable name="noise_q" valueReference="32" description="standard deviation of the Gaussian noise on the measured angles q1, q2" causality="parameter" variability="fixed">
      <Real unit="rad" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="noise_dq" valueReference="33" description="standard deviation of the Gaussian noise on the measured speeds dq1, dq2" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="noise_seed" valueReference="34" description="seed of the sensor noise (the same seed gives the same noise)" causality="parameter" variability="fixed">
      <Integer start="1"/>
    </ScalarVariable>
    <ScalarVariable name="delay_steps" valueReference="35" description="sensor delay in communication steps (0 to 1000): the outputs q, dq, Fh are those of that many steps ago" causality="parameter" variability="fixed">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q1_0" valueReference="36" description="initial hip angle (7 pi/36)" causality="parameter" variability="fixed">
      <Real unit="rad" start="0.6108652381980153"/>
    </ScalarVariable>
    <ScalarVariable name="q2_0" valueReference="37" description="initial knee angle (-13 pi/36)" causality="parameter" variability="fixed">
      <Real unit="rad" start="-1.1344640137963142"/>
    </ScalarVariable>
    <ScalarVariable name="max_substep" valueReference="38" description="longest RK4 sub-step inside a communication step" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0.00025"/>
    </ScalarVariable>
    <ScalarVariable name="scenario" valueReference="39" description="virtual patient scenario: paper, passive, weak, strong, or a file &lt;name&gt;.toml in resources/" causality="parameter" variability="fixed">
      <String start="paper"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
