# Generates the C++ protobuf and gRPC code for proto/reyes/v1/farm.proto.
find_program(GRPC_CPP_PLUGIN grpc_cpp_plugin REQUIRED)
set(PROTO_SRC ${CMAKE_CURRENT_SOURCE_DIR}/reyes/v1/farm.proto)
set(GEN ${CMAKE_CURRENT_BINARY_DIR}/gen)
file(MAKE_DIRECTORY ${GEN})
set(GEN_SRCS ${GEN}/reyes/v1/farm.pb.cc ${GEN}/reyes/v1/farm.grpc.pb.cc)
set(GEN_HDRS ${GEN}/reyes/v1/farm.pb.h ${GEN}/reyes/v1/farm.grpc.pb.h)
add_custom_command(
  OUTPUT ${GEN_SRCS} ${GEN_HDRS}
  COMMAND protobuf::protoc
  ARGS --proto_path=${CMAKE_CURRENT_SOURCE_DIR} --cpp_out=${GEN} --grpc_out=${GEN}
       --plugin=protoc-gen-grpc=${GRPC_CPP_PLUGIN} ${PROTO_SRC}
  DEPENDS ${PROTO_SRC}
  COMMENT "protoc farm.proto")
add_library(reyes_proto STATIC ${GEN_SRCS})
target_include_directories(reyes_proto PUBLIC ${GEN})
target_link_libraries(reyes_proto PUBLIC gRPC::grpc++ protobuf::libprotobuf)
# Generated code is not ours to warn about.
target_compile_options(reyes_proto PRIVATE -w)
