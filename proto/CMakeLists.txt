# palletplan API v1: generated messages and gRPC stubs of every .proto of the
# package, one library. Include as "palletplan/v1/<name>.pb.h" /
# "palletplan/v1/<name>.grpc.pb.h".
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

# Every .proto of the package. Other services add their file here, one line.
set(PALLETPLAN_PROTOS
  palletplan/v1/pallet.proto
  palletplan/v1/jobs.proto
  palletplan/v1/sequence.proto
  palletplan/v1/truss.proto
)

list(TRANSFORM PALLETPLAN_PROTOS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
add_library(palletplan_proto ${PALLETPLAN_PROTOS})
add_library(palletplan::proto ALIAS palletplan_proto)

protobuf_generate(TARGET palletplan_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
get_target_property(PALLETPLAN_GRPC_PLUGIN gRPC::grpc_cpp_plugin LOCATION)
protobuf_generate(TARGET palletplan_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=${PALLETPLAN_GRPC_PLUGIN}"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})

target_include_directories(palletplan_proto PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(palletplan_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
# Generated code is not ours to warn about.
target_compile_options(palletplan_proto PRIVATE -w)

# Where the .proto files live, for tests that generate their own stubs
# (the external Python client).
set(PALLETPLAN_PROTO_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "palletplan .proto root")
