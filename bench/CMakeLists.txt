# tpps_bench: speed and accuracy of every method, side by side in one run (results are
# data, not asserts). See bench/README.md.
add_executable(tpps_bench bench_main.cpp bench_null.cpp bench_e2e.cpp bench_embree.cpp)
target_link_libraries(tpps_bench PRIVATE tpps_renderer tpps_peer CLI11::CLI11)
set_target_properties(tpps_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_compile_definitions(tpps_bench PRIVATE TPPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# tpps_peer_bench: every GLSL method against the Embree peer (bench/results/peer.md).
add_executable(tpps_peer_bench peer_bench.cpp)
target_link_libraries(tpps_peer_bench PRIVATE tpps_peer CLI11::CLI11)
set_target_properties(tpps_peer_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
