# The C code's layers. Each is a folder of c_src/ or fmu/ made a CMake target by
# pam_layer() (CMakeLists.txt lists them all, with what each uses). A layer's files may
# include the headers of its own folder, of the layers it USES and of theirs, and
# nothing else of the project: its target's include directories are exactly those
# folders, so any other #include fails to compile, and pam_check_layers() refuses it
# at configure time first, naming the file and the header. Only a SUNDIALS layer sees
# SUNDIALS' headers. A binary links the objects of every layer its own layers use
# (pam_layer_link), as CMake links only the object libraries named to it directly.

# pam_layer(TARGET FOLDER [SUNDIALS] [API] [EXCLUDE_FROM_ALL] [USES layers...]
#           [SOURCES files...])
#   FOLDER    the layer's folder, relative to the source tree; a folder may hold two
#             layers (an FMU's binding and its FMI 2.0 entry, which only the FMU links)
#   SOURCES   its .c files, relative to FOLDER: an OBJECT library; without, an
#             INTERFACE library of headers
#   USES      the layers whose headers its files include
#   SUNDIALS  its files include SUNDIALS' headers, which go no further
#   API       its functions are a shared library's API (default visibility); every
#             other layer's symbols are hidden, and each binary's version script says
#             what it exports besides
#   EXCLUDE_FROM_ALL  built only for a target that links it
function(pam_layer name folder)
  cmake_parse_arguments(PARSE_ARGV 2 LAYER "SUNDIALS;API;EXCLUDE_FROM_ALL" "" "USES;SOURCES")
  set(dir "${CMAKE_SOURCE_DIR}/${folder}")
  list(TRANSFORM LAYER_SOURCES PREPEND "${dir}/")
  if(LAYER_SOURCES)
    if(LAYER_EXCLUDE_FROM_ALL)
      add_library(${name} OBJECT EXCLUDE_FROM_ALL ${LAYER_SOURCES})
    else()
      add_library(${name} OBJECT ${LAYER_SOURCES})
    endif()
    target_include_directories(${name} PUBLIC "${dir}")
    target_link_libraries(${name} PUBLIC ${LAYER_USES})
    set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    if(NOT LAYER_API)
      set_target_properties(${name} PROPERTIES C_VISIBILITY_PRESET hidden)
    endif()
    if(LAYER_SUNDIALS)
      target_link_libraries(${name} PRIVATE sundials_cvode)
    endif()
    pam_harden(${name})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE "${dir}")
    target_link_libraries(${name} INTERFACE ${LAYER_USES})
  endif()
  set_property(GLOBAL APPEND PROPERTY PAM_LAYERS ${name})
  set_property(GLOBAL PROPERTY PAM_LAYER_FOLDER_${name} "${folder}")
  set_property(GLOBAL PROPERTY PAM_LAYER_USES_${name} ${LAYER_USES})
  set_property(GLOBAL PROPERTY PAM_LAYER_SOURCES_${name} ${LAYER_SOURCES})
  set_property(GLOBAL PROPERTY PAM_LAYER_SUNDIALS_${name} ${LAYER_SUNDIALS})
endfunction()

# The layers NAMES use, transitively, NAMES first, into OUT.
function(pam_layer_closure out)
  set(todo ${ARGN})
  set(found "")
  while(todo)
    list(POP_FRONT todo name)
    if(NOT name IN_LIST found)
      list(APPEND found ${name})
      get_property(uses GLOBAL PROPERTY PAM_LAYER_USES_${name})
      list(APPEND todo ${uses})
    endif()
  endwhile()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

# The .c files of the layers NAMES use, transitively, into OUT: what a binary of those
# layers is built from.
function(pam_layer_sources out)
  pam_layer_closure(layers ${ARGN})
  set(sources "")
  foreach(name IN LISTS layers)
    get_property(own GLOBAL PROPERTY PAM_LAYER_SOURCES_${name})
    list(APPEND sources ${own})
  endforeach()
  set(${out} ${sources} PARENT_SCOPE)
endfunction()

# TARGET links the objects of the layers NAMES use, transitively, and gets their headers.
function(pam_layer_link target)
  pam_layer_closure(layers ${ARGN})
  target_link_libraries(${target} PRIVATE ${layers})
endfunction()

# TARGET compiles against the headers of the layers NAMES use, transitively, and links
# none of their objects.
function(pam_layer_headers target)
  pam_layer_closure(layers ${ARGN})
  foreach(name IN LISTS layers)
    get_property(folder GLOBAL PROPERTY PAM_LAYER_FOLDER_${name})
    target_include_directories(${target} PRIVATE "${CMAKE_SOURCE_DIR}/${folder}")
  endforeach()
endfunction()

# The folders of SUNDIALS' public headers (<cvode/cvode.h>, ...).
set(PAM_SUNDIALS_HEADER_DIRS cvode nvector sundials sunlinsol sunmatrix sunmemory sunnonlinsol)

# Refuses, at configure time, every #include of c_src/ and fmu/ that its layer may not
# make, every file no layer holds, and two files of one name (an FMU's sources/ holds
# them side by side).
function(pam_check_layers)
  get_property(layers GLOBAL PROPERTY PAM_LAYERS)
  # where each header lives, and what each folder may include
  set(folders "")
  set(all_sources "")
  foreach(name IN LISTS layers)
    get_property(folder GLOBAL PROPERTY PAM_LAYER_FOLDER_${name})
    get_property(sources GLOBAL PROPERTY PAM_LAYER_SOURCES_${name})
    get_property(sundials GLOBAL PROPERTY PAM_LAYER_SUNDIALS_${name})
    list(APPEND folders "${folder}")
    list(APPEND all_sources ${sources})
    string(MAKE_C_IDENTIFIER "${folder}" key)
    pam_layer_closure(used ${name})
    foreach(other IN LISTS used)
      get_property(other_folder GLOBAL PROPERTY PAM_LAYER_FOLDER_${other})
      list(APPEND may_${key} "${other_folder}")
    endforeach()
    if(sundials)
      set(sundials_${key} ON)
    endif()
  endforeach()
  list(REMOVE_DUPLICATES folders)
  set(problems "")
  file(GLOB_RECURSE files RELATIVE "${CMAKE_SOURCE_DIR}" CONFIGURE_DEPENDS
       "${CMAKE_SOURCE_DIR}/c_src/*.[ch]" "${CMAKE_SOURCE_DIR}/fmu/*.[ch]")
  foreach(file IN LISTS files)
    get_filename_component(folder "${file}" DIRECTORY)
    get_filename_component(name "${file}" NAME)
    if(DEFINED where_${name})
      list(APPEND problems "${where_${name}}/${name} and ${file} have the same name: an FMU's "
                           "sources/ holds its files side by side")
    endif()
    set(where_${name} "${folder}")
    if(NOT folder IN_LIST folders)
      list(APPEND problems "${file}: ${folder} is no layer's folder (CMakeLists.txt, pam_layer)")
    elseif(file MATCHES "\\.c$" AND NOT "${CMAKE_SOURCE_DIR}/${file}" IN_LIST all_sources)
      list(APPEND problems "${file} is a source of no layer (CMakeLists.txt, pam_layer)")
    endif()
  endforeach()
  foreach(file IN LISTS files)
    get_filename_component(folder "${file}" DIRECTORY)
    string(MAKE_C_IDENTIFIER "${folder}" key)
    file(STRINGS "${CMAKE_SOURCE_DIR}/${file}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]")
    foreach(line IN LISTS lines)
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*" "\\1" header "${line}")
      get_filename_component(name "${header}" NAME)
      string(REGEX REPLACE "/.*" "" top "${header}")
      if(DEFINED where_${name} AND header STREQUAL name)
        if(NOT where_${name} IN_LIST may_${key})
          list(JOIN may_${key} ", " allowed)
          list(APPEND problems "${file} includes ${header} (${where_${name}}), which ${folder} "
                               "may not include: it may include ${allowed}")
        endif()
      elseif(top IN_LIST PAM_SUNDIALS_HEADER_DIRS AND NOT header STREQUAL name)
        if(NOT sundials_${key})
          list(APPEND problems "${file} includes SUNDIALS' ${header}: only the solver "
                               "(c_src/solver) sees SUNDIALS")
        endif()
      elseif(line MATCHES "\"")
        list(APPEND problems "${file} includes \"${header}\", which is no header of c_src/ or fmu/")
      endif()
    endforeach()
  endforeach()
  if(problems)
    list(JOIN problems "\n  " text)
    message(FATAL_ERROR "The layers of the C code (cmake/layers.cmake) refuse:\n  ${text}")
  endif()
endfunction()
