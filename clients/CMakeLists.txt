# palletctl, the operator's CLI (clients/palletctl/).
#   palletplan::palletctl_lib  shared pieces of the subcommands (exit codes,
#                              channel, planner flags, picture flags, summaries,
#                              job progress, health stubs)
#   palletctl                  the executable: main.cc + every *_command.cc
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

# grpc.health.v1 client stubs, generated from Debian's grpc-proto package.
# (protobuf_generate of CMake 3.25 misplaces outputs of a .proto outside the
# source tree, hence the explicit protoc call.)
set(PALLETCTL_GRPC_PROTO_ROOT /usr/share/grpc-proto)
set(PALLETCTL_HEALTH_OUT ${CMAKE_CURRENT_BINARY_DIR}/grpc/health/v1)
get_target_property(PALLETCTL_GRPC_PLUGIN gRPC::grpc_cpp_plugin LOCATION)
add_custom_command(
  OUTPUT ${PALLETCTL_HEALTH_OUT}/health.pb.cc ${PALLETCTL_HEALTH_OUT}/health.pb.h
         ${PALLETCTL_HEALTH_OUT}/health.grpc.pb.cc ${PALLETCTL_HEALTH_OUT}/health.grpc.pb.h
  COMMAND ${Protobuf_PROTOC_EXECUTABLE}
          --proto_path=${PALLETCTL_GRPC_PROTO_ROOT}
          --cpp_out=${CMAKE_CURRENT_BINARY_DIR}
          --grpc_out=${CMAKE_CURRENT_BINARY_DIR}
          --plugin=protoc-gen-grpc=${PALLETCTL_GRPC_PLUGIN}
          grpc/health/v1/health.proto
  DEPENDS ${PALLETCTL_GRPC_PROTO_ROOT}/grpc/health/v1/health.proto
  COMMENT "Generating grpc.health.v1 client stubs")
set_source_files_properties(
  ${PALLETCTL_HEALTH_OUT}/health.pb.cc ${PALLETCTL_HEALTH_OUT}/health.grpc.pb.cc
  PROPERTIES COMPILE_OPTIONS -w)

palletplan_library(palletplan_palletctl_lib DIR clients/palletctl
  SOURCES
    palletctl/common.cc
    palletctl/job_progress.cc
    palletctl/plan_flags.cc
    palletctl/render_flags.cc
    palletctl/summary.cc
    ${PALLETCTL_HEALTH_OUT}/health.pb.cc
    ${PALLETCTL_HEALTH_OUT}/health.grpc.pb.cc
  PUBLIC palletplan::proto palletplan::api gRPC::grpc++ protobuf::libprotobuf
    CLI11::CLI11 nlohmann_json::nlohmann_json absl::status absl::strings absl::str_format
    palletplan::render_proto)
# The generated grpc/health/v1 stubs.
target_include_directories(palletplan_palletctl_lib PUBLIC ${CMAKE_CURRENT_BINARY_DIR})

# Every subcommand is one file named *_command.cc (registered in main.cc).
file(GLOB PALLETCTL_COMMAND_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/palletctl/*_command.cc)
add_executable(palletctl palletctl/main.cc ${PALLETCTL_COMMAND_SOURCES})
target_link_libraries(palletctl PRIVATE palletplan::palletctl_lib)
