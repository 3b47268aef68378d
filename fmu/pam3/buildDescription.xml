<?xml version="1.0" encoding="UTF-8"?>
<!-- The sources of pam3.fmu (sources/ in the FMU): the FMI 3.0 glue, the glue code both FMI
     versions share, pam's unit and core, and the CVODE 6.4.1 files the binary links. The
     configure step holds this list equal to the binary's sources, and the packaging its
     SUNDIALS files to the link map. sources/ itself is the include folder. -->
<fmiBuildDescription fmiVersion="3.0">
  <BuildConfiguration modelIdentifier="pam3" description="C99; link with the C maths library">
    <SourceFileSet language="C99">
      <SourceFile name="cvode_solver.c"/>
      <SourceFile name="fmi3_glue.c"/>
      <SourceFile name="fmi3_log.c"/>
      <SourceFile name="fmi3_refused_types.c"/>
      <SourceFile name="fmi3_rules.c"/>
      <SourceFile name="fmi3_state.c"/>
      <SourceFile name="fmi3_unsupported.c"/>
      <SourceFile name="fmi3_values.c"/>
      <SourceFile name="fmu_glue.c"/>
      <SourceFile name="fmu_state.c"/>
      <SourceFile name="fmu_table.c"/>
      <SourceFile name="pam_flow_laws.c"/>
      <SourceFile name="pam_fmi3_binding.c"/>
      <SourceFile name="pam_geometry.c"/>
      <SourceFile name="pam_kernels.c"/>
      <SourceFile name="pam_layout.c"/>
      <SourceFile name="pam_lines.c"/>
      <SourceFile name="pam_lines_jacobian.c"/>
      <SourceFile name="pam_model.c"/>
      <SourceFile name="pam_model1.c"/>
      <SourceFile name="pam_model2.c"/>
      <SourceFile name="pam_params.c"/>
      <SourceFile name="pam_pipeline.c"/>
      <SourceFile name="pam_unit.c"/>
      <SourceFile name="pam_valve.c"/>
      <SourceFile name="pam_variables.c"/>
      <SourceFile name="pam_wall.c"/>
      <SourceFile name="sundials_src/cvode.c"/>
      <SourceFile name="sundials_src/cvode_io.c"/>
      <SourceFile name="sundials_src/cvode_ls.c"/>
      <SourceFile name="sundials_src/cvode_nls.c"/>
      <SourceFile name="sundials_src/cvode_proj.c"/>
      <SourceFile name="sundials_src/nvector_serial.c"/>
      <SourceFile name="sundials_src/sundials_band.c"/>
      <SourceFile name="sundials_src/sundials_context.c"/>
      <SourceFile name="sundials_src/sundials_dense.c"/>
      <SourceFile name="sundials_src/sundials_linearsolver.c"/>
      <SourceFile name="sundials_src/sundials_logger.c"/>
      <SourceFile name="sundials_src/sundials_math.c"/>
      <SourceFile name="sundials_src/sundials_matrix.c"/>
      <SourceFile name="sundials_src/sundials_nonlinearsolver.c"/>
      <SourceFile name="sundials_src/sundials_nvector.c"/>
      <SourceFile name="sundials_src/sundials_nvector_senswrapper.c"/>
      <SourceFile name="sundials_src/sunlinsol_band.c"/>
      <SourceFile name="sundials_src/sunlinsol_dense.c"/>
      <SourceFile name="sundials_src/sunmatrix_band.c"/>
      <SourceFile name="sundials_src/sunmatrix_dense.c"/>
      <SourceFile name="sundials_src/sunnonlinsol_fixedpoint.c"/>
      <SourceFile name="sundials_src/sunnonlinsol_newton.c"/>
    </SourceFileSet>
    <Library name="m" external="true" description="the C maths library (libm) on platforms that have it apart from libc"/>
  </BuildConfiguration>
</fmiBuildDescription>
