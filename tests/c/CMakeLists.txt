# The C test driver: pam.so loaded with dlopen and driven through its fmi2* functions,
# built with the same warnings and, under PAM_SANITIZE, the same sanitizers as the FMU.
find_package(Threads REQUIRED)

# The driver instantiates with the GUID of modelDescription.xml, as a master would.
file(READ "${CMAKE_SOURCE_DIR}/modelDescription.xml" PAM_MODEL_DESCRIPTION)
string(REGEX MATCH "guid=\"([^\"]+)\"" _ "${PAM_MODEL_DESCRIPTION}")
set(PAM_GUID "${CMAKE_MATCH_1}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/modelDescription.xml")

add_executable(pam_driver driver.c host.c states.c forged.c state_layout.c)
pam_harden(pam_driver)
# a master: the FMI headers and pam.fmu's value references (fmu/pam/pam_vr.h), no more
target_include_directories(pam_driver PRIVATE "${CMAKE_SOURCE_DIR}/fmu/pam")
target_compile_definitions(pam_driver PRIVATE PAM_GUID="${PAM_GUID}" PAM_SO="$<TARGET_FILE:pam>")
target_link_libraries(pam_driver PRIVATE fmi_headers Threads::Threads ${CMAKE_DL_LIBS})
add_dependencies(pam_driver pam)

# ctest runs the driver's checks; the Python suite runs them too, with the sanitizer build.
foreach(check threads states abuse)
  add_test(NAME driver_${check} COMMAND pam_driver ${check})
  set_tests_properties(driver_${check} PROPERTIES PASS_REGULAR_EXPRESSION "all checks passed"
                       FAIL_REGULAR_EXPRESSION "FAIL")
endforeach()
