# The benchmark's programs that CMake builds: pam_sensitivities (sensitivities.c), p2's
# forward sensitivities by CVODES against the core's own run. CVODES is the prefix
# scripts/sundials.sh cvodes makes, seen by this program alone; it runs the physics
# layer's model itself and takes the table of variables from the core library.
add_library(sundials_cvodes STATIC IMPORTED)
set_target_properties(sundials_cvodes PROPERTIES IMPORTED_LOCATION "${SUNDIALS_CVODES_ARCHIVE}"
                      INTERFACE_INCLUDE_DIRECTORIES "${SUNDIALS_CVODES_ROOT}/include")
add_executable(pam_sensitivities sensitivities.c sensitivity_run.c)
pam_harden(pam_sensitivities)
pam_layer_link(pam_sensitivities pam_physics)
# pam_config.h (the configuration block the core library's table writes) and pam_api.h
pam_layer_headers(pam_sensitivities pam_core_api)
target_link_libraries(pam_sensitivities PRIVATE pamcore sundials_cvodes m)
