# libFuzzer targets, linked against pam.fmu's own objects (so that coverage guides the
# search through them), with the sanitizers of PAM_SANITIZE. fuzz/run.sh configures a
# clang build tree with PAM_FUZZ and PAM_SANITIZE on and runs them.
if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PAM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_C_COMPILER=clang")
endif()
get_property(pam_layers GLOBAL PROPERTY PAM_FMU_LAYERS_pam)
foreach(target fuzz_fmi fuzz_state)
  add_executable(${target} ${target}.c fuzz_common.c ../tests/c/state_layout.c)
  target_include_directories(${target} PRIVATE ../tests/c)
  pam_harden(${target})
  pam_layer_link(${target} ${pam_layers})
  target_link_libraries(${target} PRIVATE sundials_cvode m)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
