<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="controller"
  guid="{7ddb9ba5-8bbf-446e-89df-11353955d354}"
  description="The paper's PWM position control as a sampled-data law: at each PWM period start the duty clip(K_p*e + K_i*integral of e, 0, 1), e = x_target - x, and 0 inside the tolerance band, held for the period (docs/muscle.md)"
  author="pam.fmu developers"
  version="0.2.0"
  license="BSD-2-Clause"
  generationTool="hand-written"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="controller"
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
      <File name="controller_fmu.c"/>
      <File name="controller_law.c"/>
      <File name="controller_unit.c"/>
      <File name="controller_variables.c"/>
      <File name="fmi2_glue.c"/>
      <File name="fmi2_log.c"/>
      <File name="fmi2_rules.c"/>
      <File name="fmi2_state.c"/>
      <File name="fmi2_status.c"/>
      <File name="fmi2_values.c"/>
      <File name="fmu_glue.c"/>
      <File name="fmu_state.c"/>
      <File name="fmu_table.c"/>
    </SourceFiles>
  </CoSimulation>

  <UnitDefinitions>
    <Unit name="1"/>
    <Unit name="m"><BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m.s"><BaseUnit m="1" s="1"/></Unit>
    <Unit name="1/m"><BaseUnit m="-1"/></Unit>
    <Unit name="1/(m.s)"><BaseUnit m="-1" s="-1"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="errors: rejected arguments and calls, steps too long to sample"/>
    <Category name="logStatusWarning" description="warnings"/>
    <Category name="logEvents" description="FMU-state restores (the samples are on a fixed grid: no events)"/>
    <Category name="logSolver" description="samples taken and the duty in force after each step"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.025"/>

  <ModelVariables>
    <!-- 1 --><ScalarVariable name="x" valueReference="0" causality="input" variability="continuous" description="measured lift of the load (muscle.fmu's x), sampled at each PWM period start t0 + k/n">
      <Real unit="m" displayUnit="mm" start="0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="duty" valueReference="10" causality="output" variability="continuous" initial="calculated" description="the duty in force: set at the last period start, for pam.fmu's duty input">
      <Real unit="1"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="e" valueReference="11" causality="local" variability="continuous" initial="calculated" description="the error x_target - x of the sample in force">
      <Real unit="m" displayUnit="mm"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="integral" valueReference="12" causality="local" variability="continuous" initial="calculated" description="the integral of the sampled error, each held for its period, up to the next period start (0 without integral action)">
      <Real unit="m.s"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="x_target" valueReference="200" causality="parameter" variability="fixed" description="target lift">
      <Real unit="m" displayUnit="mm" min="0" start="0.015"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="K_p" valueReference="201" causality="parameter" variability="fixed" description="proportional gain: duty per metre of error">
      <Real unit="1/m" min="0" start="100"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="K_i" valueReference="202" causality="parameter" variability="fixed" description="integral gain (0: proportional only)">
      <Real unit="1/(m.s)" min="0" start="0"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="band" valueReference="203" causality="parameter" variability="fixed" description="tolerance band: duty 0 and the integral frozen while |x_target - x| &lt;= band">
      <Real unit="m" displayUnit="mm" min="0" start="0.0005"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="n" valueReference="204" causality="parameter" variability="fixed" description="PWM frequency: one sample per period, the grid of pam.fmu's duty latch; must be > 0">
      <Real unit="Hz" min="0" max="100000" start="40"/></ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <!-- at a period start the duty is the sample of the input set there -->
      <Unknown index="2" dependencies="1"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
