# pam_add_fmu: one of the project's FMUs, each an FMI glue (c_src/glue/fmi2 or
# c_src/glue/fmi3, over c_src/glue) with one FMU's binding (fmu/NAME: its unit over its
# physics). It makes the binary of the platform being built (binaries/<platform>/<NAME>.<ext>,
# the platform named as the FMU's FMI version names it) and, in a full build, packages
# <NAME>.fmu with the win64 binary of the cross build beside it, the sources of its source
# listing for any other platform, and documentation/ with the licences; a copy goes into
# the Python package.
#
#   pam_add_fmu(NAME
#               [FMI 2|3]             the FMI version (default 2)
#               XML file              the hand-written modelDescription.xml
#               [BUILD_DESCRIPTION file]  FMI 3.0: the hand-written buildDescription.xml,
#                                     which becomes sources/buildDescription.xml
#               DOCUMENTATION folder  what documentation/ holds besides the licences
#               LAYERS layers...      the glue and the binding (cmake/layers.cmake): the
#                                     binary links them and every layer they use (the
#                                     global property PAM_FMU_LAYERS_<NAME> keeps them), and
#                                     the source listing (FMI 2.0: the <SourceFiles> of
#                                     XML; FMI 3.0: the <SourceFile>s of
#                                     BUILD_DESCRIPTION) must name the same .c files
#               [SUNDIALS])           the unit links CVODE: sources/ then holds the
#                                     SUNDIALS files the link uses, checked against the
#                                     link map, and documentation/ SUNDIALS' licence
#
# Every NAME must be in PAM_FMU_NAMES, which cmake/win64.cmake reads before the FMUs exist
# to declare the cross build's binaries.

set(PAM_SUNDIALS_SOURCE "${CMAKE_SOURCE_DIR}/build/deps/sundials-src" CACHE PATH
    "Debian's SUNDIALS source tree (scripts/sundials.sh source): the FMUs' sources/ copy from it")
set(PAM_PYTHON_NATIVE_DIR "${CMAKE_SOURCE_DIR}/python/pam/_native")

function(pam_add_fmu name)
  cmake_parse_arguments(PARSE_ARGV 1 FMU "SUNDIALS" "FMI;XML;BUILD_DESCRIPTION;DOCUMENTATION"
                        "LAYERS")
  if(NOT name IN_LIST PAM_FMU_NAMES)
    message(FATAL_ERROR "pam_add_fmu(${name}): add ${name} to PAM_FMU_NAMES")
  endif()
  if(NOT FMU_FMI)
    set(FMU_FMI 2)
  endif()
  # where each FMI version lists the sources, and names the platforms' folders
  if(FMU_FMI STREQUAL "2")
    set(listing "${FMU_XML}")
    set(platform "${PAM_FMI_PLATFORM}")
    set(win64_platform win64)
  elseif(FMU_FMI STREQUAL "3" AND FMU_BUILD_DESCRIPTION)
    set(listing "${FMU_BUILD_DESCRIPTION}")
    set(platform "${PAM_FMI3_PLATFORM}")
    set(win64_platform x86_64-windows)
  else()
    message(FATAL_ERROR "pam_add_fmu(${name}): FMI is 2, or 3 with a BUILD_DESCRIPTION")
  endif()
  set_property(GLOBAL PROPERTY PAM_FMU_LAYERS_${name} ${FMU_LAYERS})
  pam_layer_sources(sources ${FMU_LAYERS})
  pam_check_source_files("${listing}" ${sources})

  # the binary: only the fmi2* or fmi3* functions are visible (on Windows, the
  # FMI2_Export or FMI3_Export of the official headers marks them and nothing else)
  add_library(${name} SHARED)
  pam_layer_link(${name} ${FMU_LAYERS})
  set_target_properties(${name} PROPERTIES PREFIX "" C_VISIBILITY_PRESET hidden)
  pam_harden(${name})
  if(FMU_SUNDIALS)
    pam_link_sundials(${name} exports_fmi${FMU_FMI}.map)
  else()
    pam_link_shared(${name} exports_fmi${FMU_FMI}.map)
  endif()
  set(map "")
  if(CMAKE_C_COMPILER_ID STREQUAL "GNU" AND NOT WIN32)
    # the archive members the link pulls in: the packaging checks <SourceFiles> against them
    set(map "${CMAKE_BINARY_DIR}/${name}.map")
    target_link_options(${name} PRIVATE "-Wl,-Map=${map}")
  endif()
  if(PAM_FMU_ONLY)
    return()
  endif()

  set(binaries "${platform}=$<TARGET_FILE:${name}>")
  set(depends ${name})
  if(PAM_WIN64)
    list(APPEND binaries "${win64_platform}=${PAM_WIN64_DIR}/${name}.dll")
    list(APPEND depends pam_win64)
  endif()
  file(GLOB documentation CONFIGURE_DEPENDS "${FMU_DOCUMENTATION}/*")
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/c_src/*.h"
       "${CMAKE_SOURCE_DIR}/fmu/*.h")
  # the folders of the layers' headers, for the packaging's list of included headers
  pam_layer_closure(layers ${FMU_LAYERS})
  set(folders "")
  foreach(layer IN LISTS layers)
    get_property(folder GLOBAL PROPERTY PAM_LAYER_FOLDER_${layer})
    list(APPEND folders "${CMAKE_SOURCE_DIR}/${folder}")
  endforeach()
  string(REPLACE ";" "|" folders_arg "${folders}")
  string(REPLACE ";" "|" sources_arg "${sources}")
  set(output "${CMAKE_BINARY_DIR}/${name}.fmu")
  string(REPLACE ";" "|" binaries_arg "${binaries}")
  if(FMU_SUNDIALS)
    set(sundials ON)
  else()
    set(sundials OFF)
  endif()
  add_custom_command(
    OUTPUT "${output}"
    COMMAND "${CMAKE_COMMAND}" "-DREPO=${CMAKE_SOURCE_DIR}" "-DFMU_DIR=${CMAKE_BINARY_DIR}/fmu-${name}"
            "-DOUTPUT=${output}" "-DXML=${FMU_XML}" "-DBUILD_DESCRIPTION=${FMU_BUILD_DESCRIPTION}"
            "-DDOCUMENTATION=${FMU_DOCUMENTATION}"
            "-DBINARIES=${binaries_arg}" "-DSUNDIALS=${sundials}"
            "-DSUNDIALS_SOURCE=${PAM_SUNDIALS_SOURCE}" "-DSUNDIALS_ROOT=${SUNDIALS_ROOT}"
            "-DSOURCES=${sources_arg}" "-DINCLUDE_DIRS=${folders_arg}"
            "-DLINK_MAP=${map}" "-DCC=${CMAKE_C_COMPILER}"
            -P "${CMAKE_SOURCE_DIR}/cmake/package_fmu.cmake"
    DEPENDS ${depends} "${FMU_XML}" ${FMU_BUILD_DESCRIPTION} "${CMAKE_SOURCE_DIR}/LICENSE"
            "${CMAKE_SOURCE_DIR}/cmake/package_fmu.cmake" ${documentation} ${headers}
            ${sources}
    COMMENT "Packaging ${name}.fmu"
    VERBATIM)
  add_custom_target(fmu_${name} ALL DEPENDS "${output}")
  add_dependencies(fmu fmu_${name})
  install(FILES "${output}" DESTINATION share/pam)

  # The Python package carries its own copies (python/pam/_native, not under version
  # control), so that an installed harness finds the FMUs without a checkout. Off for
  # extra build trees (sanitizer, benchmark variants), which must not replace them.
  if(PAM_PYTHON_NATIVE)
    set(copy "${PAM_PYTHON_NATIVE_DIR}/${name}.fmu")
    add_custom_command(
      OUTPUT "${copy}"
      COMMAND "${CMAKE_COMMAND}" -E make_directory "${PAM_PYTHON_NATIVE_DIR}"
      COMMAND "${CMAKE_COMMAND}" -E copy "${output}" "${copy}"
      DEPENDS "${output}"
      COMMENT "Copying ${name}.fmu into the Python package")
    add_custom_target(python_native_${name} ALL DEPENDS "${copy}")
    # one packaging at a time: two targets sharing a custom command's output would each
    # run it under a parallel make
    add_dependencies(python_native_${name} fmu_${name})
  endif()
endfunction()
