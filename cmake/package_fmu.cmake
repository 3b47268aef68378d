# Assembles and zips one of the project's FMUs (run by cmake/fmu.cmake as cmake -P).
# Arguments:
#   REPO, FMU_DIR, OUTPUT       the repository, the staging folder, the .fmu to write
#   XML, DOCUMENTATION          its modelDescription.xml, its documentation folder
#   BUILD_DESCRIPTION           FMI 3.0: its buildDescription.xml, which lists the
#                               sources (FMI 2.0: empty, XML's <SourceFiles> list them)
#   BINARIES                    PLATFORM=FILE pairs separated by |
#   SUNDIALS                    ON if the binary links CVODE
#   SUNDIALS_SOURCE             Debian's SUNDIALS source tree (scripts/sundials.sh)
#   SUNDIALS_ROOT               the installed SUNDIALS whose generated headers are used
#   SOURCES                     the project's .c files of the binary, |-separated paths
#   INCLUDE_DIRS                the folders of the headers they may include, |-separated
#   LINK_MAP                    the FMU link's map file, or empty
#   CC                          a C compiler, to list the headers each source includes
#
# sources/ holds the project's files flat (their names are unique across the folders of
# c_src/ and fmu/, and every #include of theirs is a plain name), the SUNDIALS files the
# link uses in sundials_src/ with their private headers, and SUNDIALS' public headers in
# their usual folders, so that the one include folder a source build gets (sources/)
# serves every #include as written.
include("${REPO}/cmake/source_files.cmake")

file(REMOVE_RECURSE "${FMU_DIR}")
file(MAKE_DIRECTORY "${FMU_DIR}/sources" "${FMU_DIR}/documentation/licenses")
configure_file("${XML}" "${FMU_DIR}/modelDescription.xml" COPYONLY)

string(REPLACE "|" ";" BINARIES "${BINARIES}")
string(REPLACE "|" ";" SOURCES "${SOURCES}")
string(REPLACE "|" ";" INCLUDE_DIRS "${INCLUDE_DIRS}")
foreach(pair IN LISTS BINARIES)
  string(REGEX REPLACE "=.*" "" platform "${pair}")
  string(REGEX REPLACE "^[^=]*=" "" binary "${pair}")
  file(COPY "${binary}" DESTINATION "${FMU_DIR}/binaries/${platform}")
endforeach()

file(COPY "${DOCUMENTATION}/" DESTINATION "${FMU_DIR}/documentation")
configure_file("${REPO}/LICENSE" "${FMU_DIR}/documentation/licenses/pam-fmu-LICENSE.txt" COPYONLY)
if(SUNDIALS)
  # a binary redistribution of SUNDIALS must reproduce its licence
  file(MAKE_DIRECTORY "${FMU_DIR}/sources/sundials_src")
  configure_file("${SUNDIALS_SOURCE}/LICENSE" "${FMU_DIR}/documentation/licenses/SUNDIALS-LICENSE.txt" COPYONLY)
  configure_file("${SUNDIALS_SOURCE}/NOTICE" "${FMU_DIR}/documentation/licenses/SUNDIALS-NOTICE.txt" COPYONLY)
endif()

# The source files the listing names, and where each comes from.
if(BUILD_DESCRIPTION)
  configure_file("${BUILD_DESCRIPTION}" "${FMU_DIR}/sources/buildDescription.xml" COPYONLY)
  set(LISTING "${BUILD_DESCRIPTION}")
else()
  set(LISTING "${XML}")
endif()
pam_xml_source_files("${LISTING}" listed)
set(sources "")
set(sundials_listed "")
foreach(name IN LISTS listed)
  if(name MATCHES "^sundials_src/(.+)$")
    if(NOT SUNDIALS)
      message(FATAL_ERROR "${LISTING} lists ${name}, but the FMU links no SUNDIALS")
    endif()
    set(base "${CMAKE_MATCH_1}")
    list(APPEND sundials_listed "${base}")
    file(GLOB_RECURSE found "${SUNDIALS_SOURCE}/src/*/${base}")
    list(LENGTH found count)
    if(NOT count EQUAL 1)
      message(FATAL_ERROR "${name}: ${count} files of that name in ${SUNDIALS_SOURCE}/src")
    endif()
    file(COPY ${found} DESTINATION "${FMU_DIR}/sources/sundials_src")
    list(APPEND sources ${found})
  else()
    set(path "")
    foreach(source IN LISTS SOURCES)
      get_filename_component(source_name "${source}" NAME)
      if(source_name STREQUAL name)
        set(path "${source}")
      endif()
    endforeach()
    if(NOT path)
      message(FATAL_ERROR "${LISTING} lists ${name}, which is none of the binary's sources")
    endif()
    file(COPY "${path}" DESTINATION "${FMU_DIR}/sources")
    list(APPEND sources "${path}")
  endif()
endforeach()

# The listing must name exactly the SUNDIALS members the linker pulled in.
if(LINK_MAP)
  file(STRINGS "${LINK_MAP}" map_lines REGEX "libsundials_cvode\\.a\\([^)]+\\.c\\.o\\)")
  set(linked "")
  foreach(line IN LISTS map_lines)
    string(REGEX REPLACE ".*libsundials_cvode\\.a\\(([^)]+)\\.o\\).*" "\\1" member "${line}")
    list(APPEND linked "${member}")
  endforeach()
  list(REMOVE_DUPLICATES linked)
  list(SORT linked)
  list(SORT sundials_listed)
  if(NOT linked STREQUAL sundials_listed)
    message(FATAL_ERROR "${LISTING} lists the SUNDIALS files\n  ${sundials_listed}\n"
                        "but the FMU links\n  ${linked}")
  endif()
endif()

# Every header the sources include, as the compiler finds it, to its place in sources/.
# (the source tree first: only the two generated headers come from the installed prefix)
set(include_flags "")
foreach(folder IN LISTS INCLUDE_DIRS)
  list(APPEND include_flags "-I${folder}")
endforeach()
list(APPEND include_flags "-I${SUNDIALS_SOURCE}/include" "-I${SUNDIALS_SOURCE}/src/sundials"
     "-I${SUNDIALS_ROOT}/include")
foreach(source IN LISTS sources)
  execute_process(COMMAND "${CC}" -MM ${include_flags} "${source}"
                  OUTPUT_VARIABLE deps RESULT_VARIABLE status ERROR_VARIABLE errors)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${CC} -MM ${source} failed:\n${errors}")
  endif()
  string(REGEX REPLACE "\\\\\n" " " deps "${deps}")
  string(REGEX REPLACE "^[^:]*:" "" deps "${deps}")
  separate_arguments(deps UNIX_COMMAND "${deps}")
  foreach(header IN LISTS deps)
    if(NOT header MATCHES "\\.h$")
      continue()
    endif()
    get_filename_component(header "${header}" ABSOLUTE)
    get_filename_component(name "${header}" NAME)
    string(FIND "${header}" "${REPO}/c_src/" in_c_src)
    string(FIND "${header}" "${REPO}/fmu/" in_fmu)
    if(in_c_src EQUAL 0 OR in_fmu EQUAL 0)
      set(target "${FMU_DIR}/sources")
    elseif(header MATCHES "/include/([a-z_]+)/[^/]+$")
      set(target "${FMU_DIR}/sources/${CMAKE_MATCH_1}")
    else()
      set(target "${FMU_DIR}/sources/sundials_src")
    endif()
    if(name STREQUAL "sundials_config.h" OR name STREQUAL "sundials_export.h")
      # generated by SUNDIALS' build for GCC: made to suit any compiler
      file(READ "${header}" text)
      string(REGEX REPLACE "\n#define SUNDIALS_HAVE_POSIX_TIMERS[^\n]*" "" text "${text}")
      string(REPLACE "__attribute__ ((__deprecated__(msg)))" "PAM_SUNDIALS_DEPRECATED_MSG(msg)" text "${text}")
      string(REPLACE "__attribute__ ((__deprecated__))" "PAM_SUNDIALS_DEPRECATED_MSG(\"\")" text "${text}")
      set(portable "/* Made portable by pam.fmu's packaging: deprecation marks for any compiler. */\n"
                   "#ifndef PAM_SUNDIALS_DEPRECATED_MSG\n"
                   "#if defined(__GNUC__) || defined(__clang__)\n"
                   "#define PAM_SUNDIALS_DEPRECATED_MSG(msg) __attribute__((__deprecated__(msg)))\n"
                   "#elif defined(_MSC_VER)\n"
                   "#define PAM_SUNDIALS_DEPRECATED_MSG(msg) __declspec(deprecated(msg))\n"
                   "#else\n#define PAM_SUNDIALS_DEPRECATED_MSG(msg)\n#endif\n#endif\n")
      string(CONCAT text ${portable} "${text}")
      file(WRITE "${target}/${name}" "${text}")
    else()
      file(COPY "${header}" DESTINATION "${target}")
    endif()
  endforeach()
endforeach()

file(REMOVE "${OUTPUT}")
execute_process(COMMAND "${CMAKE_COMMAND}" -E tar cf "${OUTPUT}" --format=zip
                        modelDescription.xml binaries documentation sources
                WORKING_DIRECTORY "${FMU_DIR}" RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "zipping ${OUTPUT} failed")
endif()
