# The build of pam.fmu's C code: its layers, each folder a target; the four FMUs, each
# with its linux64 binary, the win64 one of the cross build (cmake/win64.cmake) and its
# sources; the core library for Python; the C tests; the sanitizer and fuzz builds on
# request.
#
# The include rules. A folder's files may include the headers of their own folder and
# of the folders its row names (with what those may include), and no other: its
# target's include directories are exactly those, and the configure step names any file
# that includes another (cmake/layers.cmake; tests/architecture/test_c_layers.py shows
# both at work).
#
#   folder            holds                                        may include
#   c_src/fmi         the official FMI 2.0 and 3.0 headers         -
#   c_src/ode         what the solver asks of a system of ODEs     -
#   c_src/solver      the CVODE wrapper                            ode; SUNDIALS (it alone)
#   c_src/unit        what the glue asks of a unit, its table ops  -
#   c_src/glue        life cycle, values, FMU states of both FMIs  unit
#   c_src/glue/fmi2   the FMI 2.0 functions                        glue, unit, fmi
#   c_src/glue/fmi3   the FMI 3.0 functions                        glue, unit, fmi
#   c_src/pam         pam's physics                                ode
#   c_src/muscle      the muscle and its load                      ode
#   c_src/controller  the sampled position law                     -
#   fmu/pam           pam.fmu's binding: table, references, unit   unit, pam, solver, ode
#   fmu/pam3          pam3.fmu's FMI 3.0 binding over pam.fmu's    fmu/pam and what it may
#   fmu/muscle        muscle.fmu's binding                         unit, muscle, solver, ode
#   fmu/controller    controller.fmu's binding                     unit, controller
#   c_src/core        libpamcore (cffi) and the in-process loop    the three bindings and
#                                                                  what they may
#
# So the physics sees no FMI, no glue and no SUNDIALS, the glue no physics, no solver and
# no binding, and nothing but a binary links a binding's FMI 2.0 entry (*_fmu.c).

cmake_minimum_required(VERSION 3.18)
project(pam_fmu VERSION 0.2.0 LANGUAGES C)

set(CMAKE_C_STANDARD 99)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(PAM_WERROR "Treat compiler warnings as errors" ON)
option(PAM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PAM_FMU_ONLY "Build only the FMU binary and the portable FMI master (cross builds)" OFF)
option(PAM_FUZZ "Build the libFuzzer targets (clang; everything gets coverage instrumentation)" OFF)

include(cmake/fmi_platform.cmake)

# SUNDIALS: a prefix holding include/cvode and lib/libsundials_cvode.a, built from
# Debian's source package by scripts/sundials.sh. libsundials_cvode.a holds the serial
# vector and the dense and band solvers too; it is linked by path, statically.
set(_sundials_default "$ENV{SUNDIALS_ROOT}")
if(NOT _sundials_default)
  set(_sundials_default "${CMAKE_SOURCE_DIR}/build/deps/sundials-${PAM_FMI_PLATFORM}")
endif()
set(SUNDIALS_ROOT "${_sundials_default}" CACHE PATH
    "SUNDIALS prefix (include/, lib/libsundials_cvode.a); the environment's SUNDIALS_ROOT is the default")
set(SUNDIALS_CVODE_ARCHIVE "${SUNDIALS_ROOT}/lib/libsundials_cvode.a")
if(NOT EXISTS "${SUNDIALS_ROOT}/include/cvode/cvode.h" OR NOT EXISTS "${SUNDIALS_CVODE_ARCHIVE}")
  message(FATAL_ERROR "SUNDIALS not found under SUNDIALS_ROOT = ${SUNDIALS_ROOT}: "
                      "run scripts/sundials.sh ${PAM_FMI_PLATFORM}, or set SUNDIALS_ROOT")
endif()
add_library(sundials_cvode STATIC IMPORTED)
set_target_properties(sundials_cvode PROPERTIES IMPORTED_LOCATION "${SUNDIALS_CVODE_ARCHIVE}"
                      INTERFACE_INCLUDE_DIRECTORIES "${SUNDIALS_ROOT}/include")

# every FMU of the project (cmake/fmu.cmake), pam.fmu first
set(PAM_FMU_NAMES pam muscle controller pam3)
include(cmake/source_files.cmake)

set(PAM_WARNINGS -Wall -Wextra -Wpedantic)
if(PAM_WERROR)
  list(APPEND PAM_WARNINGS -Werror)
endif()

# Compile and link settings of every C target of the project.
function(pam_harden target)
  target_compile_options(${target} PRIVATE ${PAM_WARNINGS})
  if(MINGW)
    # C99 printf (%zu, %lld) from mingw's own stdio rather than the old msvcrt's
    target_compile_definitions(${target} PRIVATE __USE_MINGW_ANSI_STDIO=1)
  endif()
  if(PAM_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(PAM_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)
    # a communication step's work bound, low enough that no input of a handful of steps
    # reaches the fuzzer's 60 s hang limit under the sanitizers (c_src/solver)
    target_compile_definitions(${target} PRIVATE PAM_MAX_STEPS_PER_ADVANCE=50000)
  endif()
endfunction()

# Settings of a shared library that exports what EXPORTS names and nothing else.
function(pam_link_shared target exports)
  if(WIN32)
    # import only Windows' own DLLs: no libgcc or winpthread to ship beside the DLL
    target_link_options(${target} PRIVATE -static -static-libgcc)
  elseif(APPLE)
    target_link_options(${target} PRIVATE -Wl,-undefined,error)
  else()
    target_link_libraries(${target} PRIVATE m)
    # export only EXPORTS, keep the archives' symbols inside, fail on anything unresolved
    target_link_options(${target} PRIVATE "-Wl,--version-script=${CMAKE_SOURCE_DIR}/cmake/${exports}"
                        -Wl,--exclude-libs,ALL -Wl,--no-undefined)
    set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS "${CMAKE_SOURCE_DIR}/cmake/${exports}")
  endif()
endfunction()

# The same, linking SUNDIALS in, statically.
function(pam_link_sundials target exports)
  target_link_libraries(${target} PRIVATE sundials_cvode)
  pam_link_shared(${target} ${exports})
endfunction()

# The C code by layer: each folder one target (the rules: the table at the top of this
# file; the mechanism: cmake/layers.cmake).
include(cmake/layers.cmake)
#         target              folder            uses, sources
pam_layer(fmi_headers         c_src/fmi)
pam_layer(ode_system          c_src/ode)
pam_layer(cvode_solver        c_src/solver      USES ode_system SUNDIALS SOURCES cvode_solver.c)
pam_layer(fmu_unit            c_src/unit        SOURCES fmu_table.c)
pam_layer(fmu_glue            c_src/glue        USES fmu_unit SOURCES fmu_glue.c fmu_state.c)
pam_layer(fmi2_glue           c_src/glue/fmi2   USES fmu_glue fmi_headers
          SOURCES fmi2_glue.c fmi2_log.c fmi2_rules.c fmi2_state.c fmi2_status.c
                  fmi2_values.c)
pam_layer(fmi3_glue           c_src/glue/fmi3   USES fmu_glue fmi_headers
          SOURCES fmi3_glue.c fmi3_log.c fmi3_refused_types.c fmi3_rules.c fmi3_state.c
                  fmi3_unsupported.c fmi3_values.c)
pam_layer(pam_physics         c_src/pam         USES ode_system
          SOURCES pam_flow_laws.c pam_geometry.c pam_kernels.c pam_layout.c pam_lines.c
                  pam_lines_jacobian.c pam_model.c pam_model1.c pam_model2.c pam_params.c
                  pam_pipeline.c pam_valve.c pam_wall.c)
pam_layer(muscle_physics      c_src/muscle      USES ode_system
          SOURCES muscle_law.c muscle_model.c)
pam_layer(controller_law      c_src/controller  SOURCES controller_law.c)
pam_layer(pam_binding         fmu/pam           USES fmu_unit pam_physics cvode_solver
          SOURCES pam_unit.c pam_variables.c)
pam_layer(pam_fmu             fmu/pam           USES pam_binding SOURCES pam_fmu.c)
pam_layer(pam3_binding        fmu/pam3          USES pam_binding SOURCES pam_fmi3_binding.c)
pam_layer(muscle_binding      fmu/muscle        USES fmu_unit muscle_physics cvode_solver
          SOURCES muscle_unit.c muscle_variables.c)
pam_layer(muscle_fmu          fmu/muscle        USES muscle_binding SOURCES muscle_fmu.c)
pam_layer(controller_binding  fmu/controller    USES fmu_unit controller_law
          SOURCES controller_unit.c controller_variables.c)
pam_layer(controller_fmu      fmu/controller    USES controller_binding SOURCES controller_fmu.c)
if(PAM_FMU_ONLY)
  set(fmu_only EXCLUDE_FROM_ALL) # the cross build of the FMUs has no core library
endif()
pam_layer(pam_core_api        c_src/core        USES pam_binding muscle_binding controller_binding
          API ${fmu_only} SOURCES pam_api.c pam_loop.c)
pam_check_layers()

# A plain FMI master reading call scripts, FMI 2.0 or 3.0 as the binary it loads: the same
# program on every platform, so that a win64 build under wine and a linux64 build can be
# compared call by call.
add_executable(fmi_script tests/c/fmi_script.c tests/c/script_fmi2.c tests/c/script_fmi3.c)
pam_harden(fmi_script)
target_link_libraries(fmi_script PRIVATE fmi_headers ${CMAKE_DL_LIBS})

if(NOT PAM_FMU_ONLY)
  option(PAM_PYTHON_NATIVE "Copy the FMUs and the core library into python/pam/_native" ON)
  include(cmake/win64.cmake)
  add_custom_target(fmu ALL)
endif()

# The FMUs, each an FMI glue with one FMU's binding (cmake/fmu.cmake), each linking the
# layers these use.
include(cmake/fmu.cmake)
pam_add_fmu(pam XML "${CMAKE_SOURCE_DIR}/modelDescription.xml"
            DOCUMENTATION "${CMAKE_SOURCE_DIR}/fmu/pam/documentation"
            LAYERS fmi2_glue pam_fmu SUNDIALS)
pam_add_fmu(muscle XML "${CMAKE_SOURCE_DIR}/fmu/muscle/modelDescription.xml"
            DOCUMENTATION "${CMAKE_SOURCE_DIR}/fmu/muscle/documentation"
            LAYERS fmi2_glue muscle_fmu SUNDIALS)
pam_add_fmu(controller XML "${CMAKE_SOURCE_DIR}/fmu/controller/modelDescription.xml"
            DOCUMENTATION "${CMAKE_SOURCE_DIR}/fmu/controller/documentation"
            LAYERS fmi2_glue controller_fmu)
pam_add_fmu(pam3 FMI 3 XML "${CMAKE_SOURCE_DIR}/fmu/pam3/modelDescription.xml"
            BUILD_DESCRIPTION "${CMAKE_SOURCE_DIR}/fmu/pam3/buildDescription.xml"
            DOCUMENTATION "${CMAKE_SOURCE_DIR}/fmu/pam3/documentation"
            LAYERS fmi3_glue pam3_binding SUNDIALS)

if(NOT PAM_FMU_ONLY)
  # The core library for Python's cffi: the pam_* API of c_src/core/pam_api.h over
  # pam.fmu's unit, and the closed loop's three units stepped in process (pam_loop.c).
  add_library(pamcore SHARED)
  pam_layer_link(pamcore pam_core_api)
  pam_harden(pamcore)
  pam_link_sundials(pamcore exports_core.map)
  install(TARGETS pamcore LIBRARY DESTINATION lib)
  set(api_header "${CMAKE_SOURCE_DIR}/c_src/core/pam_api.h")
  if(PAM_PYTHON_NATIVE)
    add_custom_command(
      OUTPUT "${PAM_PYTHON_NATIVE_DIR}/libpamcore.so" "${PAM_PYTHON_NATIVE_DIR}/pam_api.h"
      COMMAND "${CMAKE_COMMAND}" -E make_directory "${PAM_PYTHON_NATIVE_DIR}"
      COMMAND "${CMAKE_COMMAND}" -E copy "$<TARGET_FILE:pamcore>" "${PAM_PYTHON_NATIVE_DIR}/libpamcore.so"
      COMMAND "${CMAKE_COMMAND}" -E copy "${api_header}" "${PAM_PYTHON_NATIVE_DIR}/pam_api.h"
      DEPENDS pamcore "${api_header}"
      COMMENT "Copying the core library into the Python package")
    add_custom_target(python_native ALL DEPENDS "${PAM_PYTHON_NATIVE_DIR}/libpamcore.so")
  endif()
  # Every unit's table of variables as JSON, for the tests that hold each
  # modelDescription.xml against the C code: the tables' data, none of the units' code.
  add_executable(fmu_tables tests/c/fmu_tables.c fmu/pam/pam_variables.c
                 fmu/muscle/muscle_variables.c fmu/controller/controller_variables.c)
  pam_harden(fmu_tables)
  pam_layer_headers(fmu_tables pam_binding muscle_binding controller_binding)
  # muscle_model.c's analytic Jacobian against differences of its right-hand side
  add_executable(muscle_jacobian tests/c/muscle_jacobian.c)
  pam_harden(muscle_jacobian)
  pam_layer_link(muscle_jacobian muscle_physics)
  target_link_libraries(muscle_jacobian PRIVATE m)
  enable_testing()
  add_test(NAME muscle_jacobian COMMAND muscle_jacobian)
  set_tests_properties(muscle_jacobian PROPERTIES PASS_REGULAR_EXPRESSION "all checks passed"
                       FAIL_REGULAR_EXPRESSION "FAIL")
  add_subdirectory(tests/c)
  # CVODES, for the benchmark's forward sensitivities only (bench/CMakeLists.txt): built
  # by scripts/sundials.sh cvodes into a prefix of its own; without it, no such program
  set(_cvodes_default "$ENV{SUNDIALS_CVODES_ROOT}")
  if(NOT _cvodes_default)
    set(_cvodes_default "${CMAKE_SOURCE_DIR}/build/deps/sundials-cvodes-${PAM_FMI_PLATFORM}")
  endif()
  set(SUNDIALS_CVODES_ROOT "${_cvodes_default}" CACHE PATH
      "CVODES prefix (include/cvodes, lib/libsundials_cvodes.a) of the benchmark's sensitivities")
  set(SUNDIALS_CVODES_ARCHIVE "${SUNDIALS_CVODES_ROOT}/lib/libsundials_cvodes.a")
  if(EXISTS "${SUNDIALS_CVODES_ARCHIVE}" AND EXISTS "${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt"
     AND NOT PAM_FUZZ)
    add_subdirectory(bench)
  endif()
  if(PAM_FUZZ)
    add_subdirectory(fuzz)
  endif()
endif()
