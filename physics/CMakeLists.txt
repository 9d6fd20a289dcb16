# The physics replay: a plan or scene replayed in a headless Bullet world.
# Bullet is found in module mode (CMake's FindBullet gives absolute paths;
# Debian's BulletConfig.cmake does not) and its headers are SYSTEM so that its
# unused parameters do not flood the build. Single-precision Bullet (Debian's
# default libraries, no BT_USE_DOUBLE_PRECISION). Bullet stays PRIVATE: no
# header of physics/ includes it.
find_package(Bullet REQUIRED)

palletplan_library(palletplan_physics DIR physics
  SOURCES replay.cc replay_options.cc truss_replay.cc
  PUBLIC palletplan::planner palletplan::truss absl::status absl::statusor
  PRIVATE absl::str_format absl::strings ${BULLET_LIBRARIES})
target_include_directories(palletplan_physics SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
