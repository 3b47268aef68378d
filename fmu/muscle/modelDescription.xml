<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="muscle"
  guid="{34dda059-87ff-45ae-881d-604e956b4e8d}"
  description="A FESTO DMSP-10-250 fluidic muscle lifting a hanging load: static force law fitted to the force map of Martens and Boblan (Actuators 6, 33, 2017), gravity, viscous damping and end stops at full length and full contraction (docs/muscle.md)"
  author="pam.fmu developers"
  version="0.2.0"
  license="BSD-2-Clause"
  generationTool="hand-written"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="muscle"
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
      <File name="muscle_fmu.c"/>
      <File name="muscle_law.c"/>
      <File name="muscle_model.c"/>
      <File name="muscle_unit.c"/>
      <File name="muscle_variables.c"/>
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
    <Unit name="m"><BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.295779513082323"/>
    </Unit>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="errors: rejected arguments and calls, solver failures"/>
    <Category name="logStatusWarning" description="warnings, among them CVODE's"/>
    <Category name="logEvents" description="solver restarts at new inputs, FMU-state restores"/>
    <Category name="logSolver" description="CVODE statistics after each step"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" tolerance="1e-6" stepSize="1e-3"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="p" valueReference="0" causality="input" variability="continuous" description="bladder pressure, absolute (pam.fmu's p2); must be > 0">
      <Real unit="Pa" displayUnit="bar" min="0" start="98000"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="x" valueReference="10" causality="output" variability="continuous" initial="calculated" description="lift of the load: the muscle's contraction L_n*kappa, 0 at full length">
      <Real unit="m" displayUnit="mm"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="F" valueReference="11" causality="output" variability="continuous" initial="calculated" description="the muscle's pull F(p - p_A, kappa)">
      <Real unit="N"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="v" valueReference="12" causality="local" variability="continuous" initial="calculated" description="velocity of the load, upwards">
      <Real unit="m/s"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="kappa" valueReference="13" causality="local" variability="continuous" initial="calculated" description="contraction x/L_n">
      <Real unit="1"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="F_stop" valueReference="14" causality="local" variability="continuous" initial="calculated" description="push of the end stops on the load, upwards (lower stop) or downwards (upper stop, negative)">
      <Real unit="N"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="p_A" valueReference="200" causality="parameter" variability="fixed" description="atmospheric pressure, absolute: the reference of the gauge pressure p - p_A">
      <Real unit="Pa" displayUnit="bar" min="0" start="98000"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="L_n" valueReference="201" causality="parameter" variability="fixed" description="nominal length of the muscle (DMSP-10-250)">
      <Real unit="m" displayUnit="mm" min="0" start="0.25"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="M" valueReference="202" causality="parameter" variability="fixed" description="mass of the hanging load">
      <Real unit="kg" min="0" start="5"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="c" valueReference="203" causality="parameter" variability="fixed" description="viscous damping of the load's motion">
      <Real unit="N.s/m" min="0" start="100"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="g" valueReference="204" causality="parameter" variability="fixed" description="gravitational acceleration">
      <Real unit="m/s2" min="0" start="9.81"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="x_start" valueReference="205" causality="parameter" variability="fixed" description="initial lift, at rest; at most kappa_max*L_n">
      <Real unit="m" displayUnit="mm" min="0" start="0"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="kappa_max" valueReference="206" causality="parameter" variability="fixed" description="contraction of the upper end stop (DMSP: 25 % of the nominal length)">
      <Real unit="1" min="0" max="1" start="0.25"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="D0" valueReference="207" causality="parameter" variability="fixed" description="inner diameter of the muscle (DMSP-10)">
      <Real unit="m" displayUnit="mm" min="0" start="0.01"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="alpha0" valueReference="208" causality="parameter" variability="fixed" description="braid angle at full length (fitted; must be below 54.7 deg for the braid to contract)">
      <Real unit="rad" displayUnit="deg" min="0" max="0.95" start="0.3808"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="epsilon" valueReference="209" causality="parameter" variability="fixed" description="end-effect factor on the contraction (Tondu and Lopez; fitted); epsilon*kappa_max must be below 1">
      <Real unit="1" min="0" start="1.114"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="F_e0" valueReference="210" causality="parameter" variability="fixed" description="elastic resistance of the bladder at full length (fitted)">
      <Real unit="N" min="0" start="40.2"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="F_e1" valueReference="211" causality="parameter" variability="fixed" description="what the elastic resistance gains with contraction (fitted)">
      <Real unit="N" min="0" start="147.3"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="kappa_e" valueReference="212" causality="parameter" variability="fixed" description="contraction scale of that gain (fitted); must be > 0">
      <Real unit="1" min="0" start="0.02366"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="k_stop" valueReference="213" causality="parameter" variability="fixed" description="stiffness of the end stops; must be > 0">
      <Real unit="N/m" min="0" start="1000000"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="c_stop" valueReference="214" causality="parameter" variability="fixed" description="damping of the end stops">
      <Real unit="N.s/m" min="0" start="4000"/></ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <!-- the lift is a state; the pull follows the bladder pressure at once -->
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies="1"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2"/>
      <Unknown index="3"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
