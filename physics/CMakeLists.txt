# The physics replay: a plan or scene replayed in a headless Bullet world.
# Bullet is found in module mode (CMake's FindBullet gives absolute paths;
# Debian's BulletConfig.cmake does not) and its headers are SYSTEM so that its
# unused parameters do not flood the build. Single-precision Bullet (Debian's
# default libraries, no BT_USE_DOUBLE_PRECISION).
find_package(Bullet REQUIRED)

add_library(palletplan_physics
  replay.cc
  truss_replay.cc
)
add_library(palletplan::physics ALIAS palletplan_physics)
target_include_directories(palletplan_physics PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(palletplan_physics SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
target_link_libraries(palletplan_physics
  PUBLIC palletplan::planner palletplan::truss absl::status absl::statusor
  PRIVATE absl::str_format absl::strings ${BULLET_LIBRARIES}
)
