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

# The files of each FMU binary: an FMI glue (2.0 for every FMU, 3.0 for pam3.fmu, both
# over the shared fmu_glue.c and fmu_state.c) and one unit with its physics. Each FMU's
# source listing (FMI 2.0: <SourceFiles> of modelDescription.xml, FMI 3.0: its
# buildDescription.xml) names the same ones, with the SUNDIALS files the link uses, and
# the configure step holds the two equal.
set(PAM_CORE_SOURCES
    c_src/pam_params.c c_src/pam_geometry.c c_src/pam_valve.c c_src/pam_flow_laws.c
    c_src/pam_layout.c c_src/pam_pipeline.c c_src/pam_model1.c c_src/pam_model2.c
    c_src/pam_lines.c c_src/pam_lines_jacobian.c c_src/pam_wall.c c_src/pam_kernels.c
    c_src/pam_model.c c_src/cvode_solver.c c_src/pam_variables.c
    c_src/pam_unit.c c_src/fmu_table.c)
set(FMI_SHARED_SOURCES c_src/fmu_glue.c c_src/fmu_state.c)
set(FMI2_GLUE_SOURCES
    c_src/fmi2_glue.c c_src/fmi2_log.c c_src/fmi2_rules.c c_src/fmi2_values.c
    c_src/fmi2_status.c c_src/fmi2_state.c ${FMI_SHARED_SOURCES})
set(PAM_FMI2_SOURCES ${FMI2_GLUE_SOURCES} c_src/pam_fmu.c)
# pam3.fmu: the same core through the FMI 3.0 glue, with pam's FMI 3.0 additions
set(FMI3_GLUE_SOURCES
    c_src/fmi3_glue.c c_src/fmi3_log.c c_src/fmi3_rules.c c_src/fmi3_values.c
    c_src/fmi3_refused_types.c c_src/fmi3_state.c c_src/fmi3_unsupported.c ${FMI_SHARED_SOURCES})
set(PAM_FMI3_SOURCES ${FMI3_GLUE_SOURCES} c_src/pam_fmi3_binding.c)
# muscle.fmu: the muscle and its load, integrated by the same CVODE wrapper
set(MUSCLE_SOURCES
    c_src/muscle_law.c c_src/muscle_model.c c_src/muscle_variables.c c_src/muscle_unit.c
    c_src/cvode_solver.c c_src/fmu_table.c)
# controller.fmu: the sampled position law, no ODE and no SUNDIALS
set(CONTROLLER_SOURCES
    c_src/controller_law.c c_src/controller_variables.c c_src/controller_unit.c
    c_src/fmu_table.c)
# every FMU of the project (cmake/fmu.cmake), pam.fmu first
set(PAM_FMU_NAMES pam muscle controller pam3)
include(cmake/source_files.cmake)

set(PAM_WARNINGS -Wall -Wextra -Wpedantic)
if(PAM_WERROR)
  list(APPEND PAM_WARNINGS -Werror)
endif()

# Compile and link settings of everything built from c_src.
function(pam_harden target)
  target_include_directories(${target} PRIVATE "${CMAKE_SOURCE_DIR}/c_src")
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

# The physics, the solver and the variable table, compiled once for every binary. Each
# shared library states what it exports in a linker version script instead, since the
# FMU and the cffi core export different parts of the same objects.
add_library(pam_core OBJECT ${PAM_CORE_SOURCES})
set_target_properties(pam_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(pam_core PUBLIC sundials_cvode)
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  # calls between the objects' own functions may be inlined: nothing interposes them
  target_compile_options(pam_core PRIVATE -fno-semantic-interposition)
endif()
pam_harden(pam_core)

# The FMI 2.0 glue with pam's unit binding; the FMU links it, and so does the fuzzer.
add_library(pam_fmi2 OBJECT ${PAM_FMI2_SOURCES})
set_target_properties(pam_fmi2 PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
pam_harden(pam_fmi2)

# The FMI 3.0 glue with pam's FMI 3.0 unit, over the same core objects.
add_library(pam_fmi3 OBJECT ${PAM_FMI3_SOURCES})
set_target_properties(pam_fmi3 PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden)
pam_harden(pam_fmi3)

# A plain FMI master reading call scripts, FMI 2.0 or 3.0 as the binary it loads: the same
# program on every platform, so that a win64 build under wine and a linux64 build can be
# compared call by call.
add_executable(fmi_script tests/c/fmi_script.c tests/c/script_fmi2.c tests/c/script_fmi3.c)
pam_harden(fmi_script)
target_link_libraries(fmi_script PRIVATE ${CMAKE_DL_LIBS})

if(NOT PAM_FMU_ONLY)
  option(PAM_PYTHON_NATIVE "Copy the FMUs and the core library into python/pam/_native" ON)
  include(cmake/win64.cmake)
  add_custom_target(fmu ALL)
endif()

# The FMUs, each the glue with its unit (cmake/fmu.cmake). pam.fmu links the objects it
# shares with the core library and the fuzzer.
include(cmake/fmu.cmake)
pam_add_fmu(pam XML "${CMAKE_SOURCE_DIR}/modelDescription.xml"
            DOCUMENTATION "${CMAKE_SOURCE_DIR}/fmu/documentation"
            SOURCES ${PAM_CORE_SOURCES} ${PAM_FMI2_SOURCES} OBJECTS pam_fmi2 pam_core SUNDIALS)
pam_add_fmu(muscle XML "${CMAKE_SOURCE_DIR}/fmu/muscle/modelDescription.xml"
            DOCUMENTATION "${CMAKE_SOURCE_DIR}/fmu/muscle/documentation"
            SOURCES ${MUSCLE_SOURCES} ${FMI2_GLUE_SOURCES} c_src/muscle_fmu.c SUNDIALS)
pam_add_fmu(controller XML "${CMAKE_SOURCE_DIR}/fmu/controller/modelDescription.xml"
            DOCUMENTATION "${CMAKE_SOURCE_DIR}/fmu/controller/documentation"
            SOURCES ${CONTROLLER_SOURCES} ${FMI2_GLUE_SOURCES} c_src/controller_fmu.c)
pam_add_fmu(pam3 FMI 3 XML "${CMAKE_SOURCE_DIR}/fmu/pam3/modelDescription.xml"
            BUILD_DESCRIPTION "${CMAKE_SOURCE_DIR}/fmu/pam3/buildDescription.xml"
            DOCUMENTATION "${CMAKE_SOURCE_DIR}/fmu/pam3/documentation"
            SOURCES ${PAM_CORE_SOURCES} ${PAM_FMI3_SOURCES} OBJECTS pam_fmi3 pam_core SUNDIALS)

if(NOT PAM_FMU_ONLY)
  # The core for Python's cffi: the same objects, with the pam_* API of pam_api.h.
  # and the closed loop's other two units, stepped with pam's in process (pam_loop.c)
  add_library(pamcore SHARED c_src/pam_api.c c_src/pam_loop.c c_src/muscle_law.c
              c_src/muscle_model.c c_src/muscle_variables.c c_src/muscle_unit.c
              c_src/controller_law.c c_src/controller_variables.c c_src/controller_unit.c)
  target_link_libraries(pamcore PRIVATE pam_core)
  pam_harden(pamcore)
  pam_link_sundials(pamcore exports_core.map)
  install(TARGETS pamcore LIBRARY DESTINATION lib)
  if(PAM_PYTHON_NATIVE)
    add_custom_command(
      OUTPUT "${PAM_PYTHON_NATIVE_DIR}/libpamcore.so" "${PAM_PYTHON_NATIVE_DIR}/pam_api.h"
      COMMAND "${CMAKE_COMMAND}" -E make_directory "${PAM_PYTHON_NATIVE_DIR}"
      COMMAND "${CMAKE_COMMAND}" -E copy "$<TARGET_FILE:pamcore>" "${PAM_PYTHON_NATIVE_DIR}/libpamcore.so"
      COMMAND "${CMAKE_COMMAND}" -E copy "${CMAKE_SOURCE_DIR}/c_src/pam_api.h" "${PAM_PYTHON_NATIVE_DIR}/pam_api.h"
      DEPENDS pamcore "${CMAKE_SOURCE_DIR}/c_src/pam_api.h"
      COMMENT "Copying the core library into the Python package")
    add_custom_target(python_native ALL DEPENDS "${PAM_PYTHON_NATIVE_DIR}/libpamcore.so")
  endif()
  # Every unit's table of variables as JSON, for the tests that hold each
  # modelDescription.xml against the C code.
  add_executable(fmu_tables tests/c/fmu_tables.c c_src/muscle_variables.c
                 c_src/controller_variables.c c_src/pam_variables.c)
  pam_harden(fmu_tables)
  # muscle_model.c's analytic Jacobian against differences of its right-hand side
  add_executable(muscle_jacobian tests/c/muscle_jacobian.c c_src/muscle_law.c
                 c_src/muscle_model.c)
  pam_harden(muscle_jacobian)
  target_link_libraries(muscle_jacobian PRIVATE m)
  enable_testing()
  add_test(NAME muscle_jacobian COMMAND muscle_jacobian)
  set_tests_properties(muscle_jacobian PROPERTIES PASS_REGULAR_EXPRESSION "all checks passed"
                       FAIL_REGULAR_EXPRESSION "FAIL")
  add_subdirectory(tests/c)
  if(PAM_FUZZ)
    add_subdirectory(fuzz)
  endif()
endif()
