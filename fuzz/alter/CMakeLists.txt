# The ALTER frame decoder under libFuzzer, with ASan and UBSan: any crash, overread or UB is a finding.
add_executable(fuzz_alter_decode fuzz_alter_decode.cpp ${PROJECT_SOURCE_DIR}/plugins/puma_alter/src/alter_protocol.cpp)
target_include_directories(fuzz_alter_decode PRIVATE ${PROJECT_SOURCE_DIR}/plugins/puma_alter/include)
target_link_libraries(fuzz_alter_decode PRIVATE Eigen3::Eigen)
target_include_directories(fuzz_alter_decode PRIVATE ${PROJECT_SOURCE_DIR}/core/include)
target_compile_options(fuzz_alter_decode PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(fuzz_alter_decode PRIVATE -fsanitize=fuzzer,address,undefined)
