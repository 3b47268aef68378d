<?xml version="1.0" encoding="UTF-8"?>
<!-- pam3.fmu: pam.fmu's model as an FMI 3.0 co-simulation FMU. The same variables, value
     references, causalities, units and defaults as modelDescription.xml (fmu/pam/pam_variables.c),
     in FMI 3.0's types; N_L and N_0 are structural parameters that size the profile arrays;
     a step may return early at the next PWM edge or front arrival (fmu/pam3/pam_fmi3_binding.c). -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="pam"
  instantiationToken="{56c23189-4105-42e9-8b23-c7ffb2d21c6d}"
  description="Pipeline and pneumatic artificial muscle with gas wave processes, PWM-driven (Kotkas, Donskoy et al., Energies 17, 3381, 2024): Model 1 (waves in pipeline and bladder) and Model 2 (lumped bladder)"
  author="pam.fmu developers"
  version="0.2.0"
  license="BSD-2-Clause"
  generationTool="hand-written"
  variableNamingConvention="flat">

  <CoSimulation
    modelIdentifier="pam3"
    needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canGetAndSetFMUState="true"
    canSerializeFMUState="true"
    providesDirectionalDerivatives="false"
    providesAdjointDerivatives="false"
    providesPerElementDependencies="false"
    canHandleVariableCommunicationStepSize="true"
    maxOutputDerivativeOrder="0"
    providesIntermediateUpdate="false"
    mightReturnEarlyFromDoStep="true"
    canReturnEarlyAfterIntermediateUpdate="false"
    hasEventMode="false"
    providesEvaluateDiscreteStates="false"/>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1e-5"/>
      <DisplayUnit name="MPa" factor="1e-6"/>
    </Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg/s"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="K"><BaseUnit K="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="m3/(s.Pa)"><BaseUnit kg="-1" m="4" s="1"/>
      <DisplayUnit name="dm3/(s.bar)" factor="1e8"/>
    </Unit>
    <Unit name="J/(kg.K)"><BaseUnit m="2" s="-2" K="-1"/></Unit>
    <Unit name="Pa.s"><BaseUnit kg="1" m="-1" s="-1"/></Unit>
  </UnitDefinitions>

  <TypeDefinitions>
    <EnumerationType name="ModelKind">
      <Item name="distributed" value="1" description="Model 1: waves in pipeline and bladder"/>
      <Item name="lumped" value="2" description="Model 2: waves in the pipeline, lumped bladder"/>
    </EnumerationType>
    <EnumerationType name="Waveform">
      <Item name="square" value="1" description="on-off valve: p_supply for the duty of each period, else p_A"/>
      <Item name="sine" value="2" description="eq. 30 of the paper; duty plays no part"/>
      <Item name="direct" value="3" description="valve outlet pressure equals p_supply"/>
    </EnumerationType>
    <EnumerationType name="Friction">
      <Item name="constant" value="1" description="constant lambda (Table 2)"/>
      <Item name="Reynolds" value="2" description="64/Re laminar, Blasius turbulent, linear blend 2300..4000"/>
      <Item name="unsteady" value="3" description="Reynolds plus the unsteady wall shear of the flow's history: Zielke laminar, Vardy-Brown turbulent (segmented lines)"/>
    </EnumerationType>
    <EnumerationType name="Capacitance">
      <Item name="isothermal" value="1" description="the paper: dp/dt = R*T_S/V*(net inflow)"/>
      <Item name="adiabatic" value="2" description="every dp/dt times k: small-signal wave speed sqrt(k*R*T_S)"/>
      <Item name="heat" value="3" description="heat exchange with an isothermal wall: isothermal at low frequency, adiabatic at high (segmented lines)"/>
    </EnumerationType>
    <EnumerationType name="Orifice">
      <Item name="paper" value="1" description="eqs. 21, 22, 27, 29: area A and resistance zeta, no choking"/>
      <Item name="ISO6358" value="2" description="sonic conductance C and critical pressure ratio b: choked below b"/>
    </EnumerationType>
    <EnumerationType name="Solver">
      <Item name="BDF" value="1" description="CVODE BDF, Newton iteration, analytic Jacobian"/>
      <Item name="Adams" value="2" description="CVODE Adams-Moulton, fixed-point iteration"/>
    </EnumerationType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="errors: rejected arguments and calls, solver failures"/>
    <Category name="logStatusWarning" description="warnings, among them CVODE's"/>
    <Category name="logEvents" description="discontinuities and solver restarts"/>
    <Category name="logSolver" description="CVODE statistics after each step"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="0.5" tolerance="1e-6" stepSize="1e-3"/>

  <ModelVariables>
    <Float64 name="time" valueReference="9" causality="independent" variability="continuous" description="simulation time"/>
    <Float64 name="p_supply" valueReference="0" causality="input" variability="continuous" unit="Pa" displayUnit="MPa" min="0" start="500000" description="compressor pressure, absolute (pS0); must be &gt; 0"/>
    <Float64 name="duty" valueReference="1" causality="input" variability="continuous" unit="1" min="0" max="1" start="0.5" description="PWM duty cycle, latched at each period start"/>
    <Float64 name="p2" valueReference="10" causality="output" variability="continuous" initial="calculated" unit="Pa" displayUnit="MPa" description="pressure at the bladder's closed end (p2* in Model 1, p in Model 2), absolute"/>
    <Float64 name="F2" valueReference="11" causality="output" variability="continuous" initial="calculated" unit="N" description="force pi*D0^2/4*p2 (eqs. 31, 32)"/>
    <Float64 name="pS" valueReference="12" causality="local" variability="continuous" initial="calculated" unit="Pa" displayUnit="MPa" description="valve outlet pressure (pipeline supply)"/>
    <Float64 name="p12" valueReference="13" causality="local" variability="continuous" initial="calculated" unit="Pa" displayUnit="MPa" description="pressure at the pipeline inlet end"/>
    <Float64 name="p22" valueReference="14" causality="local" variability="continuous" initial="calculated" unit="Pa" displayUnit="MPa" description="pressure at the pipeline outlet end"/>
    <Float64 name="p1" valueReference="15" causality="local" variability="continuous" initial="calculated" unit="Pa" displayUnit="MPa" description="pressure at the bladder inlet end (p in Model 2)"/>
    <Float64 name="v" valueReference="16" causality="local" variability="continuous" initial="calculated" unit="m/s" description="gas velocity in the pipeline"/>
    <Float64 name="v0" valueReference="17" causality="local" variability="continuous" initial="calculated" unit="m/s" description="gas velocity in the bladder (0 in Model 2)"/>
    <Float64 name="mL" valueReference="18" causality="local" variability="continuous" initial="calculated" unit="kg" description="gas mass in the pipeline"/>
    <Float64 name="m" valueReference="19" causality="local" variability="continuous" initial="calculated" unit="kg" description="gas mass in the bladder"/>
    <Float64 name="G_S" valueReference="20" causality="local" variability="continuous" initial="calculated" unit="kg/s" description="mass flow from the valve into the pipeline"/>
    <Float64 name="G_1" valueReference="21" causality="local" variability="continuous" initial="calculated" unit="kg/s" description="mass flow from the pipeline into the bladder"/>
    <Float64 name="m_in" valueReference="22" causality="local" variability="continuous" initial="calculated" unit="kg" description="gas mass delivered through the supply orifice since the start"/>
    <Enumeration name="model" valueReference="100" declaredType="ModelKind" causality="parameter" variability="fixed" initial="exact" start="1" description="1 distributed (Model 1), 2 lumped bladder (Model 2)"/>
    <Enumeration name="waveform" valueReference="101" declaredType="Waveform" causality="parameter" variability="fixed" initial="exact" start="1" description="valve outlet pressure: 1 square PWM, 2 sine (eq. 30), 3 direct"/>
    <Enumeration name="friction" valueReference="102" declaredType="Friction" causality="parameter" variability="fixed" initial="exact" start="1" description="1 constant lambda, 2 Reynolds-dependent, 3 that and the unsteady wall shear"/>
    <Boolean name="G_from_mL" valueReference="103" causality="parameter" variability="fixed" initial="exact" start="false" description="bladder mean flow from the pipeline mass, as eq. 24 prints"/>
    <UInt64 name="N_L" valueReference="104" causality="structuralParameter" variability="fixed" min="1" max="256" start="1" description="pipeline segments (1: the paper's Model 1 line); structural: the length of p_pipeline and v_pipeline"/>
    <UInt64 name="N_0" valueReference="105" causality="structuralParameter" variability="fixed" min="1" max="256" start="1" description="bladder segments (1: the paper's Model 1 bladder; Model 2 needs 1); structural: the length of p_bladder and v_bladder"/>
    <Enumeration name="capacitance" valueReference="106" declaredType="Capacitance" causality="parameter" variability="fixed" initial="exact" start="1" description="1 isothermal (the paper), 2 adiabatic small-signal, 3 heat exchange with the wall"/>
    <Enumeration name="solver" valueReference="107" declaredType="Solver" causality="parameter" variability="fixed" initial="exact" start="1" description="CVODE method: 1 BDF with Newton iteration, 2 Adams with fixed-point iteration"/>
    <Int32 name="max_order" valueReference="108" causality="parameter" variability="fixed" initial="exact" min="1" max="12" start="5" description="CVODE's maximum method order (BDF at most 5, Adams at most 12)"/>
    <Float64 name="n" valueReference="200" causality="parameter" variability="fixed" initial="exact" unit="Hz" min="0" max="100000" start="40" description="PWM frequency; must be &gt; 0 (at most 100 kHz)"/>
    <Float64 name="L" valueReference="201" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="2" description="pipeline length; must be &gt; 0"/>
    <Float64 name="D_L" valueReference="202" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.01" description="pipeline diameter; must be &gt; 0"/>
    <Float64 name="d" valueReference="203" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.008" description="pipeline inlet orifice diameter; must be &gt; 0"/>
    <Float64 name="zeta" valueReference="204" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="25" description="pipeline inlet orifice resistance coefficient; must be &gt; 0"/>
    <Float64 name="L0" valueReference="205" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="2" description="bladder initial length; must be &gt; 0"/>
    <Float64 name="D0" valueReference="206" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.01" description="bladder diameter; must be &gt; 0"/>
    <Float64 name="d1" valueReference="207" causality="parameter" variability="fixed" initial="exact" unit="m" min="0" start="0.008" description="PAM inlet orifice diameter; must be &gt; 0"/>
    <Float64 name="zeta1" valueReference="208" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="25" description="PAM inlet orifice resistance coefficient; must be &gt; 0"/>
    <Float64 name="R" valueReference="209" causality="parameter" variability="fixed" initial="exact" unit="J/(kg.K)" min="0" start="287" description="gas constant; must be &gt; 0"/>
    <Float64 name="k" valueReference="210" causality="parameter" variability="fixed" initial="exact" unit="1" min="1" start="1.4" description="polytropic coefficient"/>
    <Float64 name="T_S" valueReference="211" causality="parameter" variability="fixed" initial="exact" unit="K" min="0" start="293" description="gas temperature; must be &gt; 0"/>
    <Float64 name="c" valueReference="212" causality="parameter" variability="fixed" initial="exact" unit="m/s" min="0" start="340" description="speed of sound of the wave-front delay (eqs. 4, 23); must be &gt; 0"/>
    <Float64 name="lambda" valueReference="213" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="0.03" description="air friction coefficient (constant friction)"/>
    <Float64 name="p_A" valueReference="214" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" min="0" start="98000" description="atmospheric pressure, absolute; must be &gt; 0"/>
    <Float64 name="p_init" valueReference="215" causality="parameter" variability="fixed" initial="exact" unit="Pa" displayUnit="MPa" min="0" start="98000" description="initial pressure of every volume; must be &gt; 0"/>
    <Float64 name="mu" valueReference="216" causality="parameter" variability="fixed" initial="exact" unit="Pa.s" min="0" start="1.81e-05" description="dynamic viscosity of air (Reynolds friction); must be &gt; 0"/>
    <Float64 name="dp_reg" valueReference="217" causality="parameter" variability="fixed" initial="exact" unit="Pa" min="0" start="100" description="orifice regularisation band (docs/model.md, section 4); must be &gt; 0"/>
    <Float64 name="lumped_factor" valueReference="218" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="1" description="factor on R*T_S/V0 in Model 2 (the printed eq. 28 has 2); must be &gt; 0"/>
    <Float64 name="Pr" valueReference="219" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" start="0.71" description="Prandtl number of the gas (heat exchange with the wall); must be &gt; 0"/>
    <Enumeration name="orifice_S" valueReference="109" declaredType="Orifice" causality="parameter" variability="fixed" initial="exact" start="1" description="law of the supply orifice: 1 the paper's (d, zeta), 2 ISO 6358 (C_S, b_S)"/>
    <Enumeration name="orifice_1" valueReference="110" declaredType="Orifice" causality="parameter" variability="fixed" initial="exact" start="1" description="law of the PAM inlet orifice: 1 the paper's (d1, zeta1), 2 ISO 6358 (C_1, b_1)"/>
    <Float64 name="C_S" valueReference="220" causality="parameter" variability="fixed" initial="exact" unit="m3/(s.Pa)" min="0" start="2.924796154456364e-08" description="ISO 6358 sonic conductance of the supply orifice; must be &gt; 0"/>
    <Float64 name="b_S" valueReference="221" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" max="0.99" start="0" description="ISO 6358 critical pressure ratio of the supply orifice"/>
    <Float64 name="C_1" valueReference="222" causality="parameter" variability="fixed" initial="exact" unit="m3/(s.Pa)" min="0" start="2.924796154456364e-08" description="ISO 6358 sonic conductance of the PAM inlet orifice; must be &gt; 0"/>
    <Float64 name="b_1" valueReference="223" causality="parameter" variability="fixed" initial="exact" unit="1" min="0" max="0.99" start="0" description="ISO 6358 critical pressure ratio of the PAM inlet orifice"/>
    <Float64 name="t_open" valueReference="224" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0" description="valve opening time: the supply passage opens linearly over it (square PWM)"/>
    <Float64 name="t_close" valueReference="225" causality="parameter" variability="fixed" initial="exact" unit="s" min="0" start="0" description="valve closing time: the supply passage closes linearly over it (square PWM)"/>
    <Float64 name="p_pipeline" valueReference="30" causality="output" variability="continuous" initial="calculated" unit="Pa" displayUnit="MPa" description="pressure at the pipeline nodes 1..N_L, node i ending segment i (node 0 is p12), absolute">
      <Dimension valueReference="104"/>
    </Float64>
    <Float64 name="v_pipeline" valueReference="31" causality="output" variability="continuous" initial="calculated" unit="m/s" description="gas velocity in the pipeline segments 1..N_L">
      <Dimension valueReference="104"/>
    </Float64>
    <Float64 name="p_bladder" valueReference="32" causality="output" variability="continuous" initial="calculated" unit="Pa" displayUnit="MPa" description="pressure at the bladder nodes 1..N_0, node i ending segment i (node 0 is p1), absolute; Model 2: its one pressure p">
      <Dimension valueReference="105"/>
    </Float64>
    <Float64 name="v_bladder" valueReference="33" causality="output" variability="continuous" initial="calculated" unit="m/s" description="gas velocity in the bladder segments 1..N_0; Model 2: 0">
      <Dimension valueReference="105"/>
    </Float64>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="10"/>
    <Output valueReference="11"/>
    <Output valueReference="30"/>
    <Output valueReference="31"/>
    <Output valueReference="32"/>
    <Output valueReference="33"/>
    <InitialUnknown valueReference="10"/>
    <InitialUnknown valueReference="11"/>
    <InitialUnknown valueReference="30"/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
  </ModelStructure>

</fmiModelDescription>
