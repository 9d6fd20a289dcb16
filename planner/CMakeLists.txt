# The planner library: domain types, pallet beam search, metrics, checker.
# It links neither gRPC nor Bullet.
add_library(palletplan_planner
  order.cc
  feature_maps.cc
  pallet_state.cc
  pallet_planner.cc
  metrics.cc
  plan_checker.cc
  statics.cc
  top_surface.cc
  layer_patterns.cc
  robot_access.cc
  lookahead_state.cc
  lookahead_planner.cc
  unplaced.cc
  order_planner.cc
)
add_library(palletplan::planner ALIAS palletplan_planner)
target_include_directories(palletplan_planner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(palletplan_planner PUBLIC absl::status absl::statusor Threads::Threads)

foreach(dir truss sequence)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The window maxima of the drop maps are the planner's hot loop: let the
# compiler vectorise them whatever the build type.
set_source_files_properties(feature_maps.cc PROPERTIES COMPILE_OPTIONS "-O3")
