find_package(benchmark REQUIRED)
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
add_executable(thicket-bench ${srcs})
target_link_libraries(thicket-bench PRIVATE thicket::planning thicket::control thicket::perception thicket::sim thicket::render thicket::world thicket::experiment benchmark::benchmark_main
                      thicket_warnings)
target_link_libraries(thicket-bench PRIVATE thicket::odometry)
