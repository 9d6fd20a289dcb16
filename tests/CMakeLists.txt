find_package(GTest REQUIRED)
include(GoogleTest)

# Tests mirror the folders they test. Data files live in tests/data/.
set(PALLETPLAN_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
foreach(dir planner physics server clients bench render)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
