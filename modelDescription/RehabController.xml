<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="RehabController" guid="{02c181e5-1474-8d48-be5e-996da94b4724}" description="Multi-mode adaptive controller for a lower-limb rehabilitation robot (Liang et al. 2024): robot-dominant, patient-dominant and safety-stop modes. Samples its inputs at the start of each step and holds tau over the step." generationTool="rehab-fmu" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="RehabController" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Category name="logEvents" description="mode switches, cycle evaluations, supervisor stops"/>
    <Category name="logStatusWarning" description="calls answered with a warning"/>
    <Category name="logStatusError" description="calls answered with an error"/>
    <Category name="logStatusFatal" description="calls answered with a fatal error"/>
    <Category name="logAll" description="every log line, including call traces"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="280" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="q1" valueReference="0" description="measured hip angle (from the horizontal)" causality="input" variability="continuous">
      <Real unit="rad" start="0.6108652381980153"/>
    </ScalarVariable>
    <ScalarVariable name="q2" valueReference="1" description="measured knee angle (relative to the thigh)" causality="input" variability="continuous">
      <Real unit="rad" start="-1.1344640137963142"/>
    </ScalarVariable>
    <ScalarVariable name="dq1" valueReference="2" description="measured hip speed" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dq2" valueReference="3" description="measured knee speed" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Fh_x" valueReference="4" description="interaction force at the robot end, x (sagittal plane)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Fh_y" valueReference="5" description="interaction force at the robot end, y (sagittal plane)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="resume" valueReference="6" description="request to leave a safety-stop by returning to the path at limited speed" causality="input" variability="discrete">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="tau1" valueReference="7" description="actuation torque tau_r, hip (Eq 3), held over the step" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau2" valueReference="8" description="actuation torque tau_r, knee (Eq 3), held over the step" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="q_des1" valueReference="9" description="desired hip angle (Eq 56, or the trajectory table&apos;s spline)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="q_des2" valueReference="10" description="desired knee angle (Eq 56, or the trajectory table&apos;s spline)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="dq_des1" valueReference="11" description="desired hip speed (Eq 56, or the trajectory table&apos;s spline)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dq_des2" valueReference="12" description="desired knee speed (Eq 56, or the trajectory table&apos;s spline)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="alpha" valueReference="13" description="robot-patient mode shift factor (Eq 9-10)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="beta" valueReference="14" description="stop mode shift factor (Eq 8, gentle exit)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="15" description="0 safety-stop, 1 robot-dominant, 2 patient-dominant" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="cycle" valueReference="16" description="task cycle index j, from 1" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <ScalarVariable name="r_par" valueReference="17" description="force evaluation along the path of the last completed cycle (Eq 4)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="r_ort" valueReference="18" description="force evaluation across the path of the last completed cycle (Eq 5)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <ScalarVariable name="eta" valueReference="19" description="assistance factor eta_j (Eq 14)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="gamma" valueReference="20" description="iterative learning factor gamma_j (Eq 17), kept in (-1, 1)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="e_norm" valueReference="21" description="tracking error norm |q_d - q|" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="lambda_min_L" valueReference="22" description="smallest eigenvalue of the sliding gain L" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <ScalarVariable name="lambda_max_L" valueReference="23" description="largest eigenvalue of the sliding gain L" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <ScalarVariable name="K_norm" valueReference="24" description="Frobenius norm of the learned stiffness K(t) (Eq 16)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="D_norm" valueReference="25" description="Frobenius norm of the learned damping D(t) (Eq 16)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <ScalarVariable name="tauc_norm" valueReference="26" description="norm of the compensation torque tau_c" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="dq_h1" valueReference="27" description="admittance speed q_dot_h, hip (Eq 20)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dq_h2" valueReference="28" description="admittance speed q_dot_h, knee (Eq 20)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dq_ref1" valueReference="29" description="reference speed q_dot_ref, hip" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="dq_ref2" valueReference="30" description="reference speed q_dot_ref, knee" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="supervisor_stop" valueReference="31" description="true while the safety supervisor holds the robot in safety-stop" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="a" valueReference="32" description="safety-stop threshold on |e| (Eq 8)" causality="parameter" variability="tunable">
      <Real unit="rad" min="0" max="3.141592653589793" start="0.2617993877991494"/>
    </ScalarVariable>
    <ScalarVariable name="b" valueReference="33" description="lower edge of beta&apos;s band (Eq 8), b &lt; a" causality="parameter" variability="tunable">
      <Real unit="rad" min="0" max="3.141592653589793" start="0.17453292519943295"/>
    </ScalarVariable>
    <ScalarVariable name="c" valueReference="34" description="r_par above which the patient leads (Eq 9)" causality="parameter" variability="tunable">
      <Real unit="N" min="-2000" max="2000" start="-0.1"/>
    </ScalarVariable>
    <ScalarVariable name="d" valueReference="35" description="r_par below which the robot leads fully (Eq 9), d &lt; c" causality="parameter" variability="tunable">
      <Real unit="N" min="-2000" max="2000" start="-0.4"/>
    </ScalarVariable>
    <ScalarVariable name="T_smo" valueReference="36" description="smoothing time of alpha (Eq 10)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="1.7"/>
    </ScalarVariable>
    <ScalarVariable name="r_par_min" valueReference="37" description="lower r_par bound of Eq 15" causality="parameter" variability="tunable">
      <Real unit="N" min="-2000" max="2000" start="-2"/>
    </ScalarVariable>
    <ScalarVariable name="r_par_max" valueReference="38" description="upper r_par bound of Eq 15" causality="parameter" variability="tunable">
      <Real unit="N" min="-2000" max="2000" start="-1"/>
    </ScalarVariable>
    <ScalarVariable name="eta_up" valueReference="39" description="eta when r_par &lt; r_par_min (Eq 57)" causality="parameter" variability="fixed">
      <Real unit="1" min="0" max="1" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="eta_down" valueReference="40" description="eta when r_par &gt; r_par_max (Eq 57)" causality="parameter" variability="fixed">
      <Real unit="1" min="-1" max="0" start="-0.2"/>
    </ScalarVariable>
    <ScalarVariable name="r_ort_min" valueReference="41" description="lower |r_ort| bound of Eq 17" causality="parameter" variability="tunable">
      <Real unit="N" min="0" max="2000" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="r_ort_max" valueReference="42" description="upper |r_ort| bound of Eq 17" causality="parameter" variability="tunable">
      <Real unit="N" min="0" max="2000" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="zeta_up" valueReference="43" description="zeta when |r_ort| &lt; r_ort_min (Eq 58)" causality="parameter" variability="fixed">
      <Real unit="1" min="0" max="1" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="zeta_down" valueReference="44" description="zeta when |r_ort| &gt; r_ort_max (Eq 58)" causality="parameter" variability="fixed">
      <Real unit="1" min="-1" max="0" start="-0.3"/>
    </ScalarVariable>
    <ScalarVariable name="T" valueReference="45" description="task period of Eq 56 (with a trajectory table the task period is the table&apos;s, or trajectory_period: output task_period)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="s_min" valueReference="46" description="s_min of Eq 22" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0" start="0.008"/>
    </ScalarVariable>
    <ScalarVariable name="theta_c" valueReference="47" description="theta_c of Eq 23, in (0, pi/2)" causality="parameter" variability="fixed">
      <Real unit="rad" min="0" max="1.5707963267948966" start="1.3962634015954636"/>
    </ScalarVariable>
    <ScalarVariable name="r1_par" valueReference="48" description="r_1^par, the evaluation of cycle 1 (Table 1)" causality="parameter" variability="fixed">
      <Real unit="N" min="-2000" max="2000" start="-1"/>
    </ScalarVariable>
    <ScalarVariable name="r1_ort" valueReference="49" description="r_1^ort, the evaluation of cycle 1 (Table 1)" causality="parameter" variability="fixed">
      <Real unit="N" min="-2000" max="2000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="m1" valueReference="50" description="thigh mass (reference term model)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0" start="8"/>
    </ScalarVariable>
    <ScalarVariable name="m2" valueReference="51" description="calf mass (reference term model)" causality="parameter" variability="fixed">
      <Real unit="kg" min="0" start="8"/>
    </ScalarVariable>
    <ScalarVariable name="l1" valueReference="52" description="thigh length" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="l2" valueReference="53" description="calf length" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.6"/>
    </ScalarVariable>
    <ScalarVariable name="lc1" valueReference="54" description="hip to thigh centre of mass" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="lc2" valueReference="55" description="knee to calf centre of mass" causality="parameter" variability="fixed">
      <Real unit="m" min="0" start="0.4"/>
    </ScalarVariable>
    <ScalarVariable name="g" valueReference="56" description="acceleration of gravity" causality="parameter" variability="fixed">
      <Real unit="m/s2" min="0" start="9.81"/>
    </ScalarVariable>
    <ScalarVariable name="qd_offset1" valueReference="57" description="Eq 56: q_d1 = qd_offset1 - qd_amp1 cos(qd_omega t)" causality="parameter" variability="fixed">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.5235987755982988"/>
    </ScalarVariable>
    <ScalarVariable name="qd_offset2" valueReference="58" description="Eq 56: q_d2 = qd_offset2 + qd_amp2 sin(qd_omega t)" causality="parameter" variability="fixed">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="-1.0471975511965976"/>
    </ScalarVariable>
    <ScalarVariable name="qd_amp1" valueReference="59" description="Eq 56 amplitude, hip" causality="parameter" variability="fixed">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.2617993877991494"/>
    </ScalarVariable>
    <ScalarVariable name="qd_amp2" valueReference="60" description="Eq 56 amplitude, knee" causality="parameter" variability="fixed">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.3490658503988659"/>
    </ScalarVariable>
    <ScalarVariable name="qd_omega" valueReference="61" description="Eq 56 angular frequency" causality="parameter" variability="fixed">
      <Real unit="rad/s" start="0.6283185307179586"/>
    </ScalarVariable>
    <ScalarVariable name="ts" valueReference="62" description="controller sample time: resolution of the learning buffers (T must be a whole number of ts)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="gamma_margin" valueReference="63" description="gamma_j is kept in [-1 + margin, 1 - margin] (beyond the paper)" causality="parameter" variability="fixed">
      <Real unit="1" min="0" max="1" start="0.05"/>
    </ScalarVariable>
    <ScalarVariable name="L_max" valueReference="64" description="bound on lambda_max(L); default m_min/(2 ts) from the smallest inertia (beyond the paper)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0" start="55.05448013755121"/>
    </ScalarVariable>
    <ScalarVariable name="T_beta" valueReference="65" description="time over which beta leaves 1 at the end of a stop (beyond the paper)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="T_brake" valueReference="66" description="time over which q_dot_ref is braked to 0 when a stop begins (beyond the paper)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max" valueReference="67" description="supervisor: per-joint torque limit" causality="parameter" variability="tunable">
      <Real unit="N.m" min="0" start="200"/>
    </ScalarVariable>
    <ScalarVariable name="q1_min" valueReference="68" description="supervisor: hip range, lower" causality="parameter" variability="fixed">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="-0.5235987755982988"/>
    </ScalarVariable>
    <ScalarVariable name="q1_max" valueReference="69" description="supervisor: hip range, upper" causality="parameter" variability="fixed">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="1.9198621771937625"/>
    </ScalarVariable>
    <ScalarVariable name="q2_min" valueReference="70" description="supervisor: knee range, lower" causality="parameter" variability="fixed">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="-2.6179938779914944"/>
    </ScalarVariable>
    <ScalarVariable name="q2_max" valueReference="71" description="supervisor: knee range, upper" causality="parameter" variability="fixed">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="-0.08726646259971647"/>
    </ScalarVariable>
    <ScalarVariable name="dq_max" valueReference="72" description="supervisor: per-joint speed limit" causality="parameter" variability="tunable">
      <Real unit="rad/s" min="0" start="3"/>
    </ScalarVariable>
    <ScalarVariable name="Fh_max" valueReference="73" description="supervisor: interaction force limit" causality="parameter" variability="tunable">
      <Real unit="N" min="0" max="2000" start="150"/>
    </ScalarVariable>
    <ScalarVariable name="resume_speed" valueReference="74" description="speed of the return to the path after resume" causality="parameter" variability="fixed">
      <Real unit="rad/s" min="0" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="I1c" valueReference="75" description="thigh inertia about its centre of mass (reference term model; Eq 55: 0)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="I2c" valueReference="76" description="calf inertia about its centre of mass (reference term model; Eq 55: 0)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Gamma_inertia" valueReference="77" description="adaptation gain of the inertial estimates theta_hat1-3 (0: not adapted)" causality="parameter" variability="fixed">
      <Real unit="N.m.s4/rad3" min="0" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="Gamma_gravity" valueReference="78" description="adaptation gain of the gravity estimates theta_hat4-5" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="0" start="800"/>
    </ScalarVariable>
    <ScalarVariable name="Gamma_friction" valueReference="79" description="adaptation gain of the viscous friction estimates theta_hat6-7" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad3" min="0" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="Gamma_stiffness" valueReference="80" description="adaptation gain of the joint stiffness estimates theta_hat8-9" causality="parameter" variability="fixed">
      <Real unit="N.m/rad3" min="0" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="Gamma_offset" valueReference="81" description="adaptation gain of the constant joint torque estimates theta_hat10-11" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="0" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="theta_ratio_min" valueReference="82" description="theta_hat1-5 stay at or above this ratio of their nominal values, in (0, 1]" causality="parameter" variability="fixed">
      <Real unit="1" min="0" max="1" start="0.5"/>
    </ScalarVariable>
    <ScalarVariable name="theta_ratio_max" valueReference="83" description="theta_hat1-5 stay at or below this ratio of their nominal values, &gt;= 1" causality="parameter" variability="fixed">
      <Real unit="1" min="1" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="friction_max" valueReference="84" description="upper bound of the viscous friction estimates (lower bound 0)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" min="0" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="stiffness_max" valueReference="85" description="upper bound of the joint stiffness estimates (lower bound 0)" causality="parameter" variability="fixed">
      <Real unit="N.m/rad" min="0" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="offset_max" valueReference="86" description="bound on the magnitude of the constant joint torque estimates" causality="parameter" variability="fixed">
      <Real unit="N.m" min="0" start="30"/>
    </ScalarVariable>
    <ScalarVariable name="hold_lambda" valueReference="87" description="position gain of the stop&apos;s hold: q_dot_ref = q_dot_brake + hold_lambda (q_hold - q)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0" start="40"/>
    </ScalarVariable>
    <ScalarVariable name="hold_bandwidth" valueReference="88" description="speed-loop bandwidth of the hold: L = hold_bandwidth * M_hat(q) in a stop; &gt; hold_lambda, &lt;= 1/(4 ts); lowered to 0.5/(loop delay) on a slow loop" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="observer_gain" valueReference="89" description="bandwidth of the momentum observer of the torque the estimated model does not explain (cancelled in patient-dominant mode), &lt;= 1/(2 ts)" causality="parameter" variability="fixed">
      <Real unit="1/s" min="0" start="60"/>
    </ScalarVariable>
    <ScalarVariable name="release_force" valueReference="90" description="with adapt, no safety-stop is left while |Fh| exceeds this (a push that caused it goes on)" causality="parameter" variability="tunable">
      <Real unit="N" min="0" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="stop_hysteresis" valueReference="91" description="with adapt, a stop of Eq 8 begins at |e| &gt;= a + stop_hysteresis (and ends at |e| &lt; a), so that sensor noise cannot flicker it" causality="parameter" variability="fixed">
      <Real unit="rad" min="0" start="0.001"/>
    </ScalarVariable>
    <ScalarVariable name="L0_11" valueReference="92" description="L0, initial sliding gain (Table 1), symmetric positive definite" causality="parameter" variability="tunable">
      <Real unit="N.m.s/rad" start="4"/>
    </ScalarVariable>
    <ScalarVariable name="L0_12" valueReference="93" description="L0, initial sliding gain (Table 1), symmetric positive definite" causality="parameter" variability="tunable">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="L0_21" valueReference="94" description="L0, initial sliding gain (Table 1), symmetric positive definite" causality="parameter" variability="tunable">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="L0_22" valueReference="95" description="L0, initial sliding gain (Table 1), symmetric positive definite" causality="parameter" variability="tunable">
      <Real unit="N.m.s/rad" start="4"/>
    </ScalarVariable>
    <ScalarVariable name="Q_K_11" valueReference="96" description="Q_K, stiffness learning rate (Eq 16)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad3" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="Q_K_12" valueReference="97" description="Q_K, stiffness learning rate (Eq 16)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Q_K_21" valueReference="98" description="Q_K, stiffness learning rate (Eq 16)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Q_K_22" valueReference="99" description="Q_K, stiffness learning rate (Eq 16)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad3" start="50"/>
    </ScalarVariable>
    <ScalarVariable name="Q_D_11" valueReference="100" description="Q_D, damping learning rate (Eq 16)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2/rad3" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="Q_D_12" valueReference="101" description="Q_D, damping learning rate (Eq 16)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2/rad3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Q_D_21" valueReference="102" description="Q_D, damping learning rate (Eq 16)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2/rad3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Q_D_22" valueReference="103" description="Q_D, damping learning rate (Eq 16)" causality="parameter" variability="fixed">
      <Real unit="N.m.s2/rad3" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="Q_tauc_11" valueReference="104" description="Q_tauc, compensation learning rate (Eq 16), applied to s in N.m per rad/s" causality="parameter" variability="fixed">
      <Real unit="1" start="30"/>
    </ScalarVariable>
    <ScalarVariable name="Q_tauc_12" valueReference="105" description="Q_tauc, compensation learning rate (Eq 16), applied to s in N.m per rad/s" causality="parameter" variability="fixed">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Q_tauc_21" valueReference="106" description="Q_tauc, compensation learning rate (Eq 16), applied to s in N.m per rad/s" causality="parameter" variability="fixed">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="Q_tauc_22" valueReference="107" description="Q_tauc, compensation learning rate (Eq 16), applied to s in N.m per rad/s" causality="parameter" variability="fixed">
      <Real unit="1" start="30"/>
    </ScalarVariable>
    <ScalarVariable name="M_im_11" valueReference="108" description="M_im, admittance inertia (Eq 20)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="120"/>
    </ScalarVariable>
    <ScalarVariable name="M_im_12" valueReference="109" description="M_im, admittance inertia (Eq 20)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="M_im_21" valueReference="110" description="M_im, admittance inertia (Eq 20)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="M_im_22" valueReference="111" description="M_im, admittance inertia (Eq 20)" causality="parameter" variability="fixed">
      <Real unit="kg.m2" start="60"/>
    </ScalarVariable>
    <ScalarVariable name="B_im_11" valueReference="112" description="B_im, admittance damping (Eq 20)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="60"/>
    </ScalarVariable>
    <ScalarVariable name="B_im_12" valueReference="113" description="B_im, admittance damping (Eq 20)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="B_im_21" valueReference="114" description="B_im, admittance damping (Eq 20)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="B_im_22" valueReference="115" description="B_im, admittance damping (Eq 20)" causality="parameter" variability="fixed">
      <Real unit="N.m.s/rad" start="30"/>
    </ScalarVariable>
    <ScalarVariable name="A_11" valueReference="116" description="A, error gain of q_dot_ref (Eq 3)" causality="parameter" variability="fixed">
      <Real unit="1/s" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="A_12" valueReference="117" description="A, error gain of q_dot_ref (Eq 3)" causality="parameter" variability="fixed">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="A_21" valueReference="118" description="A, error gain of q_dot_ref (Eq 3)" causality="parameter" variability="fixed">
      <Real unit="1/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="A_22" valueReference="119" description="A, error gain of q_dot_ref (Eq 3)" causality="parameter" variability="fixed">
      <Real unit="1/s" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="tau_dist1" valueReference="120" description="torque on the hip that the estimated model does not explain (momentum observer); cancelled in patient-dominant mode" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau_dist2" valueReference="121" description="torque on the knee that the estimated model does not explain (momentum observer); cancelled in patient-dominant mode" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="theta_hat1" valueReference="122" description="I1c + m1 lc1^2 + I2c + m2 (l1^2 + lc2^2)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <ScalarVariable name="theta_hat2" valueReference="123" description="m2 l1 lc2 (inertial coupling)" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <ScalarVariable name="theta_hat3" valueReference="124" description="I2c + m2 lc2^2" causality="output" variability="discrete" initial="calculated">
      <Real unit="kg.m2"/>
    </ScalarVariable>
    <ScalarVariable name="theta_hat4" valueReference="125" description="(m1 lc1 + m2 l1) g (gravity, hip)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="theta_hat5" valueReference="126" description="m2 lc2 g (gravity, knee)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="theta_hat6" valueReference="127" description="viscous friction b1, hip" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_hat7" valueReference="128" description="viscous friction b2, knee" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m.s/rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_hat8" valueReference="129" description="passive joint stiffness k1, hip" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_hat9" valueReference="130" description="passive joint stiffness k2, knee" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m/rad"/>
    </ScalarVariable>
    <ScalarVariable name="theta_hat10" valueReference="131" description="constant joint torque o1, hip" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="theta_hat11" valueReference="132" description="constant joint torque o2, knee" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="adapt" valueReference="133" description="estimate the leg&apos;s model online, hold the posture in every stop and cancel the torque the model misses in patient-dominant mode (true); false: the paper&apos;s law, whose stop only damps" causality="parameter" variability="fixed">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="D_learning_consistent" valueReference="134" description="learn D from s*edot^T (consistent with D multiplying edot in Eq 3) instead of Eq 16&apos;s s*e^T (default false: the paper)" causality="parameter" variability="fixed">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="loop_delay" valueReference="135" description="delay of the measured inputs beyond the communication step (a sensor&apos;s, a network&apos;s): the hold, the estimation, the observer, L_max and the learning rates keep their phase margin for loop_delay + 1.5 h (h the communication step); a delay left undeclared is found from the oscillation it causes" causality="parameter" variability="fixed">
      <Real unit="s" min="0" max="0.5" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="loop_delay_used" valueReference="136" description="the loop delay the hold, the estimation and L_max respect now: loop_delay + 1.5 h, or the delay an oscillation of the loop showed if that is longer" causality="output" variability="discrete" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="trajectory" valueReference="137" description="desired trajectory: &quot;&quot; for Eq 56, or a CSV file of one period (header t,q1,q2 in s and rad; t rising from 0; the last row closes the period), a file in resources/ (gait.csv, knee_flexion.csv) or an absolute path; interpolated by a periodic C2 cubic spline" causality="parameter" variability="fixed">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="trajectory_period" valueReference="138" description="the task period a trajectory table is run at, time-scaled (slower or faster training); 0: the table&apos;s own period, its last t. Must be 0 with trajectory = &quot;&quot; (Eq 56)" causality="parameter" variability="fixed">
      <Real unit="s" min="0" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="task_period" valueReference="139" description="the task period in force: T on Eq 56, the trajectory table&apos;s period (its last t, or trajectory_period) otherwise" causality="output" variability="discrete" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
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
      <Unknown index="137" dependencies=""/>
      <Unknown index="140" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="11"/>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="17"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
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
      <Unknown index="137"/>
      <Unknown index="140"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
