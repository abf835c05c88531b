# dzbrief_module(NAME DIR dir SOURCES ... [DEPENDS module ...] [LIBS target ...])
#
# One static library per module, dzbrief_NAME. Its headers are reachable only
# as "NAME/header.h", and only from targets that link it: each module gets an
# include root of its own (a folder holding one link, NAME -> DIR), and there
# is no include root over the whole source tree. So a module that includes a
# header of a module it does not declare in DEPENDS (a lower layer reaching
# up) fails to compile with "No such file or directory".
function(dzbrief_module name)
  cmake_parse_arguments(M "" "DIR" "SOURCES;DEPENDS;LIBS" ${ARGN})
  set(root "${PROJECT_BINARY_DIR}/module-include/${name}")
  file(MAKE_DIRECTORY "${root}")
  file(CREATE_LINK "${M_DIR}" "${root}/${name}" SYMBOLIC)
  add_library(dzbrief_${name} STATIC ${M_SOURCES})
  target_include_directories(dzbrief_${name} PUBLIC "${root}")
  target_compile_options(dzbrief_${name} PRIVATE -Wall -Wextra)
  set(deps "")
  foreach(dep IN LISTS M_DEPENDS)
    list(APPEND deps dzbrief_${dep})
  endforeach()
  target_link_libraries(dzbrief_${name} PUBLIC ${deps} ${M_LIBS})
endfunction()
