# palletplan_library(<target> DIR <dir> SOURCES <src>... [PUBLIC <dep>...] [PRIVATE <dep>...])
#
# One library per folder. The target's public include root is a folder of its
# own in the build tree that holds links to the headers of <dir> only (not of
# its subfolders, which are other targets), so `#include "<dir>/x.h"` compiles
# only in a target that links <target>: the build enforces the layers.
# palletplan::<name> is the ALIAS (<target> without the palletplan_ prefix).
function(palletplan_library target)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "DIR" "SOURCES;PUBLIC;PRIVATE")
  add_library(${target} ${ARG_SOURCES})
  string(REPLACE "palletplan_" "" short ${target})
  add_library(palletplan::${short} ALIAS ${target})
  palletplan_expose_headers(${target} ${ARG_DIR})
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
endfunction()

# palletplan_expose_headers(<target> <dir> [PRIVATE]): links <dir>/*.h into
# the target's include root and adds that root to its include directories,
# PUBLIC (a library's headers) or PRIVATE (a program's own headers).
function(palletplan_expose_headers target dir)
  set(scope PUBLIC)
  if(ARGN STREQUAL "PRIVATE")
    set(scope PRIVATE)
  endif()
  set(root ${PROJECT_BINARY_DIR}/include/${target})
  file(REMOVE_RECURSE ${root}/${dir})
  file(MAKE_DIRECTORY ${root}/${dir})
  file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.h)
  foreach(h IN LISTS headers)
    get_filename_component(name ${h} NAME)
    file(CREATE_LINK ${h} ${root}/${dir}/${name} SYMBOLIC)
  endforeach()
  target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${root}>)
endfunction()
