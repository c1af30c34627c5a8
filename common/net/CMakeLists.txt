# Transport for the farm's processes: TLS credentials, bearer tokens (client interceptor,
# server-side TokenGate). Links gRPC; the renderer core does not.
add_library(reyes_net STATIC transport.cpp)
target_include_directories(reyes_net PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(reyes_net PUBLIC gRPC::grpc++ OpenSSL::Crypto)
