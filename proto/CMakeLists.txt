# Protobuf + gRPC code for proto/graindem/v1. Generated sources are built without -Werror.
set(GRAINDEM_PROTOS
  ${CMAKE_CURRENT_SOURCE_DIR}/graindem/v1/scene.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/graindem/v1/common.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/graindem/v1/jobs.proto
  ${CMAKE_CURRENT_SOURCE_DIR}/graindem/v1/templates.proto)
add_library(graindem_proto ${GRAINDEM_PROTOS})
target_link_libraries(graindem_proto PUBLIC protobuf::libprotobuf gRPC::grpc++)
target_include_directories(graindem_proto SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
get_target_property(GRPC_CPP_PLUGIN gRPC::grpc_cpp_plugin LOCATION)
protobuf_generate(TARGET graindem_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
protobuf_generate(TARGET graindem_proto LANGUAGE grpc
  GENERATE_EXTENSIONS .grpc.pb.h .grpc.pb.cc
  PLUGIN "protoc-gen-grpc=${GRPC_CPP_PLUGIN}"
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${CMAKE_CURRENT_BINARY_DIR})
