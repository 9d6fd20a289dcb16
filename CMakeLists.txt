cmake_minimum_required(VERSION 3.25)
project(palletplan VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(PALLETPLAN_BUILD_TESTS "Build the test suite" ON)

# Every dependency is a Debian package (scripts/install-deps.sh installs them).
find_package(absl CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)

add_compile_options(-Wall -Wextra)

# One library target per folder. The planner links neither gRPC nor Bullet.
foreach(dir planner physics proto server render clients bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(PALLETPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
