# fuzz_remote_decode: the robot server's request decoder (and the client's reply decoder) on
# arbitrary bytes, with ASan and UBSan. Compiles schema.cpp itself so that only this needs clang.
add_executable(fuzz_remote_decode fuzz_remote_decode.cpp ${PROJECT_SOURCE_DIR}/plugins/remote_robot/src/schema.cpp)
target_include_directories(fuzz_remote_decode PRIVATE ${PROJECT_SOURCE_DIR}/plugins/remote_robot/include
  ${PROJECT_SOURCE_DIR}/core/include)
target_include_directories(fuzz_remote_decode SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(fuzz_remote_decode PRIVATE Eigen3::Eigen)
target_compile_options(fuzz_remote_decode PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=undefined)
target_link_options(fuzz_remote_decode PRIVATE -fsanitize=fuzzer,address,undefined)

# fuzz_remote_server: RobotServer::answer(), the server's whole handling of one message (frames,
# decode, dispatch, saturation, reply) on sequences of arbitrary multipart messages. The server's
# sources are compiled here with the sanitizers; core and the servo law (saturate) come from the
# clang build of humanpt_core / humanpt_servo, uninstrumented.
set(remote_src ${PROJECT_SOURCE_DIR}/plugins/remote_robot/src)
add_executable(fuzz_remote_server fuzz_remote_server.cpp ${remote_src}/robot_server.cpp ${remote_src}/server_params.cpp
  ${remote_src}/rate_limited_log.cpp ${remote_src}/schema.cpp ${remote_src}/curve_keys.cpp)
target_include_directories(fuzz_remote_server PRIVATE ${PROJECT_SOURCE_DIR}/plugins/remote_robot/include)
target_link_libraries(fuzz_remote_server PRIVATE humanpt_servo humanpt_core cppzmq)
target_compile_options(fuzz_remote_server PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=undefined)
target_link_options(fuzz_remote_server PRIVATE -fsanitize=fuzzer,address,undefined)
