# fuzz_remote_decode: the robot server's request decoder (and the client's reply decoder) on
# arbitrary bytes, with ASan and UBSan. Compiles schema.cpp itself so that only this needs clang.
add_executable(fuzz_remote_decode fuzz_remote_decode.cpp ${PROJECT_SOURCE_DIR}/plugins/remote_robot/src/schema.cpp)
target_include_directories(fuzz_remote_decode PRIVATE ${PROJECT_SOURCE_DIR}/plugins/remote_robot/src
  ${PROJECT_SOURCE_DIR}/core/include)
target_include_directories(fuzz_remote_decode SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(fuzz_remote_decode PRIVATE Eigen3::Eigen)
target_compile_options(fuzz_remote_decode PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=undefined)
target_link_options(fuzz_remote_decode PRIVATE -fsanitize=fuzzer,address,undefined)
