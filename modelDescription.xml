<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="pam"
  guid="{5b0d3c52-8f1e-4a57-9e2c-7d4a1f6b3e90}"
  description="Pipeline and pneumatic artificial muscle with gas wave processes, PWM-driven (Kotkas, Donskoy et al., Energies 17, 3381, 2024): Model 1 (waves in pipeline and bladder) and Model 2 (lumped bladder)"
  author="pam.fmu developers"
  version="0.2.0"
  license="BSD-2-Clause"
  generationTool="hand-written"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="pam"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true"
    canSerializeFMUstate="true"
    providesDirectionalDerivative="false">
    <SourceFiles>
      <File name="cvode_solver.c"/>
      <File name="fmi2_glue.c"/>
      <File name="fmi2_log.c"/>
      <File name="fmi2_rules.c"/>
      <File name="fmi2_state.c"/>
      <File name="fmi2_status.c"/>
      <File name="fmi2_values.c"/>
      <File name="fmu_glue.c"/>
      <File name="fmu_state.c"/>
      <File name="fmu_table.c"/>
      <File name="pam_flow_laws.c"/>
      <File name="pam_fmu.c"/>
      <File name="pam_geometry.c"/>
      <File name="pam_kernels.c"/>
      <File name="pam_layout.c"/>
      <File name="pam_lines.c"/>
      <File name="pam_lines_jacobian.c"/>
      <File name="pam_model.c"/>
      <File name="pam_model1.c"/>
      <File name="pam_model2.c"/>
      <File name="pam_params.c"/>
      <File name="pam_pipeline.c"/>
      <File name="pam_unit.c"/>
      <File name="pam_valve.c"/>
      <File name="pam_variables.c"/>
      <File name="pam_wall.c"/>
      <!-- CVODE 6.4.1 from Debian's source package, the files the binary links -->
      <File name="sundials_src/cvode.c"/>
      <File name="sundials_src/cvode_io.c"/>
      <File name="sundials_src/cvode_ls.c"/>
      <File name="sundials_src/cvode_nls.c"/>
      <File name="sundials_src/cvode_proj.c"/>
      <File name="sundials_src/nvector_serial.c"/>
      <File name="sundials_src/sundials_band.c"/>
      <File name="sundials_src/sundials_context.c"/>
      <File name="sundials_src/sundials_dense.c"/>
      <File name="sundials_src/sundials_linearsolver.c"/>
      <File name="sundials_src/sundials_logger.c"/>
      <File name="sundials_src/sundials_math.c"/>
      <File name="sundials_src/sundials_matrix.c"/>
      <File name="sundials_src/sundials_nonlinearsolver.c"/>
      <File name="sundials_src/sundials_nvector.c"/>
      <File name="sundials_src/sundials_nvector_senswrapper.c"/>
      <File name="sundials_src/sunlinsol_band.c"/>
      <File name="sundials_src/sunlinsol_dense.c"/>
      <File name="sundials_src/sunmatrix_band.c"/>
      <File name="sundials_src/sunmatrix_dense.c"/>
      <File name="sundials_src/sunnonlinsol_fixedpoint.c"/>
      <File name="sundials_src/sunnonlinsol_newton.c"/>
    </SourceFiles>
  </CoSimulation>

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
    <SimpleType name="ModelKind">
      <Enumeration>
        <Item name="distributed" value="1" description="Model 1: waves in pipeline and bladder"/>
        <Item name="lumped" value="2" description="Model 2: waves in the pipeline, lumped bladder"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Waveform">
      <Enumeration>
        <Item name="square" value="1" description="on-off valve: p_supply for the duty of each period, else p_A"/>
        <Item name="sine" value="2" description="eq. 30 of the paper; duty plays no part"/>
        <Item name="direct" value="3" description="valve outlet pressure equals p_supply"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Friction">
      <Enumeration>
        <Item name="constant" value="1" description="constant lambda (Table 2)"/>
        <Item name="Reynolds" value="2" description="64/Re laminar, Blasius turbulent, linear blend 2300..4000"/>
        <Item name="unsteady" value="3" description="Reynolds plus the unsteady wall shear of the flow's history: Zielke laminar, Vardy-Brown turbulent (segmented lines)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Capacitance">
      <Enumeration>
        <Item name="isothermal" value="1" description="the paper: dp/dt = R*T_S/V*(net inflow)"/>
        <Item name="adiabatic" value="2" description="every dp/dt times k: small-signal wave speed sqrt(k*R*T_S)"/>
        <Item name="heat" value="3" description="heat exchange with an isothermal wall: isothermal at low frequency, adiabatic at high (segmented lines)"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Orifice">
      <Enumeration>
        <Item name="paper" value="1" description="eqs. 21, 22, 27, 29: area A and resistance zeta, no choking"/>
        <Item name="ISO6358" value="2" description="sonic conductance C and critical pressure ratio b: choked below b"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Solver">
      <Enumeration>
        <Item name="BDF" value="1" description="CVODE BDF, Newton iteration, analytic Jacobian"/>
        <Item name="Adams" value="2" description="CVODE Adams-Moulton, fixed-point iteration"/>
      </Enumeration>
    </SimpleType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="errors: rejected arguments and calls, solver failures"/>
    <Category name="logStatusWarning" description="warnings, among them CVODE's"/>
    <Category name="logEvents" description="discontinuities and solver restarts"/>
    <Category name="logSolver" description="CVODE statistics after each step"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="0.5" tolerance="1e-6" stepSize="1e-3"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="p_supply" valueReference="0" causality="input" variability="continuous" description="compressor pressure, absolute (pS0); must be > 0">
      <Real unit="Pa" displayUnit="MPa" min="0" start="500000"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="duty" valueReference="1" causality="input" variability="continuous" description="PWM duty cycle, latched at each period start">
      <Real unit="1" min="0" max="1" start="0.5"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="p2" valueReference="10" causality="output" variability="continuous" initial="calculated" description="pressure at the bladder's closed end (p2* in Model 1, p in Model 2), absolute">
      <Real unit="Pa" displayUnit="MPa"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="F2" valueReference="11" causality="output" variability="continuous" initial="calculated" description="force pi*D0^2/4*p2 (eqs. 31, 32)">
      <Real unit="N"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="pS" valueReference="12" causality="local" variability="continuous" initial="calculated" description="valve outlet pressure (pipeline supply)">
      <Real unit="Pa" displayUnit="MPa"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="p12" valueReference="13" causality="local" variability="continuous" initial="calculated" description="pressure at the pipeline inlet end">
      <Real unit="Pa" displayUnit="MPa"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="p22" valueReference="14" causality="local" variability="continuous" initial="calculated" description="pressure at the pipeline outlet end">
      <Real unit="Pa" displayUnit="MPa"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="p1" valueReference="15" causality="local" variability="continuous" initial="calculated" description="pressure at the bladder inlet end (p in Model 2)">
      <Real unit="Pa" displayUnit="MPa"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="v" valueReference="16" causality="local" variability="continuous" initial="calculated" description="gas velocity in the pipeline">
      <Real unit="m/s"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="v0" valueReference="17" causality="local" variability="continuous" initial="calculated" description="gas velocity in the bladder (0 in Model 2)">
      <Real unit="m/s"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="mL" valueReference="18" causality="local" variability="continuous" initial="calculated" description="gas mass in the pipeline">
      <Real unit="kg"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="m" valueReference="19" causality="local" variability="continuous" initial="calculated" description="gas mass in the bladder">
      <Real unit="kg"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="G_S" valueReference="20" causality="local" variability="continuous" initial="calculated" description="mass flow from the valve into the pipeline">
      <Real unit="kg/s"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="G_1" valueReference="21" causality="local" variability="continuous" initial="calculated" description="mass flow from the pipeline into the bladder">
      <Real unit="kg/s"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="m_in" valueReference="22" causality="local" variability="continuous" initial="calculated" description="gas mass delivered through the supply orifice since the start">
      <Real unit="kg"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="model" valueReference="100" causality="parameter" variability="fixed" initial="exact" description="1 distributed (Model 1), 2 lumped bladder (Model 2)">
      <Enumeration declaredType="ModelKind" start="1"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="waveform" valueReference="101" causality="parameter" variability="fixed" initial="exact" description="valve outlet pressure: 1 square PWM, 2 sine (eq. 30), 3 direct">
      <Enumeration declaredType="Waveform" start="1"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="friction" valueReference="102" causality="parameter" variability="fixed" initial="exact" description="1 constant lambda, 2 Reynolds-dependent, 3 that and the unsteady wall shear">
      <Enumeration declaredType="Friction" start="1"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="G_from_mL" valueReference="103" causality="parameter" variability="fixed" initial="exact" description="bladder mean flow from the pipeline mass, as eq. 24 prints">
      <Boolean start="false"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="N_L" valueReference="104" causality="parameter" variability="fixed" initial="exact" description="pipeline segments (1: the paper's Model 1 line)">
      <Integer min="1" max="256" start="1"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="N_0" valueReference="105" causality="parameter" variability="fixed" initial="exact" description="bladder segments (1: the paper's Model 1 bladder; Model 2 needs 1)">
      <Integer min="1" max="256" start="1"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="capacitance" valueReference="106" causality="parameter" variability="fixed" initial="exact" description="1 isothermal (the paper), 2 adiabatic small-signal, 3 heat exchange with the wall">
      <Enumeration declaredType="Capacitance" start="1"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="solver" valueReference="107" causality="parameter" variability="fixed" initial="exact" description="CVODE method: 1 BDF with Newton iteration, 2 Adams with fixed-point iteration">
      <Enumeration declaredType="Solver" start="1"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="max_order" valueReference="108" causality="parameter" variability="fixed" initial="exact" description="CVODE's maximum method order (BDF at most 5, Adams at most 12)">
      <Integer min="1" max="12" start="5"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="n" valueReference="200" causality="parameter" variability="fixed" initial="exact" description="PWM frequency; must be > 0 (at most 100 kHz)">
      <Real unit="Hz" min="0" max="100000" start="40"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="L" valueReference="201" causality="parameter" variability="fixed" initial="exact" description="pipeline length; must be > 0">
      <Real unit="m" min="0" start="2"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="D_L" valueReference="202" causality="parameter" variability="fixed" initial="exact" description="pipeline diameter; must be > 0">
      <Real unit="m" min="0" start="0.01"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="d" valueReference="203" causality="parameter" variability="fixed" initial="exact" description="pipeline inlet orifice diameter; must be > 0">
      <Real unit="m" min="0" start="0.008"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="zeta" valueReference="204" causality="parameter" variability="fixed" initial="exact" description="pipeline inlet orifice resistance coefficient; must be > 0">
      <Real unit="1" min="0" start="25"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="L0" valueReference="205" causality="parameter" variability="fixed" initial="exact" description="bladder initial length; must be > 0">
      <Real unit="m" min="0" start="2"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="D0" valueReference="206" causality="parameter" variability="fixed" initial="exact" description="bladder diameter; must be > 0">
      <Real unit="m" min="0" start="0.01"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="d1" valueReference="207" causality="parameter" variability="fixed" initial="exact" description="PAM inlet orifice diameter; must be > 0">
      <Real unit="m" min="0" start="0.008"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="zeta1" valueReference="208" causality="parameter" variability="fixed" initial="exact" description="PAM inlet orifice resistance coefficient; must be > 0">
      <Real unit="1" min="0" start="25"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="R" valueReference="209" causality="parameter" variability="fixed" initial="exact" description="gas constant; must be > 0">
      <Real unit="J/(kg.K)" min="0" start="287"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="k" valueReference="210" causality="parameter" variability="fixed" initial="exact" description="polytropic coefficient">
      <Real unit="1" min="1" start="1.4"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="T_S" valueReference="211" causality="parameter" variability="fixed" initial="exact" description="gas temperature; must be > 0">
      <Real unit="K" min="0" start="293"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="c" valueReference="212" causality="parameter" variability="fixed" initial="exact" description="speed of sound of the wave-front delay (eqs. 4, 23); must be > 0">
      <Real unit="m/s" min="0" start="340"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="lambda" valueReference="213" causality="parameter" variability="fixed" initial="exact" description="air friction coefficient (constant friction)">
      <Real unit="1" min="0" start="0.03"/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="p_A" valueReference="214" causality="parameter" variability="fixed" initial="exact" description="atmospheric pressure, absolute; must be > 0">
      <Real unit="Pa" displayUnit="MPa" min="0" start="98000"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="p_init" valueReference="215" causality="parameter" variability="fixed" initial="exact" description="initial pressure of every volume; must be > 0">
      <Real unit="Pa" displayUnit="MPa" min="0" start="98000"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="mu" valueReference="216" causality="parameter" variability="fixed" initial="exact" description="dynamic viscosity of air (Reynolds friction); must be > 0">
      <Real unit="Pa.s" min="0" start="1.81e-05"/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="dp_reg" valueReference="217" causality="parameter" variability="fixed" initial="exact" description="orifice regularisation band (docs/model.md, section 4); must be > 0">
      <Real unit="Pa" min="0" start="100"/></ScalarVariable>
    <!-- 43 --><ScalarVariable name="lumped_factor" valueReference="218" causality="parameter" variability="fixed" initial="exact" description="factor on R*T_S/V0 in Model 2 (the printed eq. 28 has 2); must be > 0">
      <Real unit="1" min="0" start="1"/></ScalarVariable>
    <!-- 44 --><ScalarVariable name="Pr" valueReference="219" causality="parameter" variability="fixed" initial="exact" description="Prandtl number of the gas (heat exchange with the wall); must be > 0">
      <Real unit="1" min="0" start="0.71"/></ScalarVariable>
    <!-- 45 --><ScalarVariable name="orifice_S" valueReference="109" causality="parameter" variability="fixed" initial="exact" description="law of the supply orifice: 1 the paper's (d, zeta), 2 ISO 6358 (C_S, b_S)">
      <Enumeration declaredType="Orifice" start="1"/></ScalarVariable>
    <!-- 46 --><ScalarVariable name="orifice_1" valueReference="110" causality="parameter" variability="fixed" initial="exact" description="law of the PAM inlet orifice: 1 the paper's (d1, zeta1), 2 ISO 6358 (C_1, b_1)">
      <Enumeration declaredType="Orifice" start="1"/></ScalarVariable>
    <!-- 47 --><ScalarVariable name="C_S" valueReference="220" causality="parameter" variability="fixed" initial="exact" description="ISO 6358 sonic conductance of the supply orifice; must be > 0">
      <Real unit="m3/(s.Pa)" min="0" start="2.924796154456364e-08"/></ScalarVariable>
    <!-- 48 --><ScalarVariable name="b_S" valueReference="221" causality="parameter" variability="fixed" initial="exact" description="ISO 6358 critical pressure ratio of the supply orifice">
      <Real unit="1" min="0" max="0.99" start="0"/></ScalarVariable>
    <!-- 49 --><ScalarVariable name="C_1" valueReference="222" causality="parameter" variability="fixed" initial="exact" description="ISO 6358 sonic conductance of the PAM inlet orifice; must be > 0">
      <Real unit="m3/(s.Pa)" min="0" start="2.924796154456364e-08"/></ScalarVariable>
    <!-- 50 --><ScalarVariable name="b_1" valueReference="223" causality="parameter" variability="fixed" initial="exact" description="ISO 6358 critical pressure ratio of the PAM inlet orifice">
      <Real unit="1" min="0" max="0.99" start="0"/></ScalarVariable>
    <!-- 51 --><ScalarVariable name="t_open" valueReference="224" causality="parameter" variability="fixed" initial="exact" description="valve opening time: the supply passage opens linearly over it (square PWM)">
      <Real unit="s" min="0" start="0"/></ScalarVariable>
    <!-- 52 --><ScalarVariable name="t_close" valueReference="225" causality="parameter" variability="fixed" initial="exact" description="valve closing time: the supply passage closes linearly over it (square PWM)">
      <Real unit="s" min="0" start="0"/></ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="3"/>
      <Unknown index="4"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
