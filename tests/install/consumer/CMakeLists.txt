# A project outside thicket's tree that uses the installed package (tests/install/run.sh).
cmake_minimum_required(VERSION 3.25)
project(thicket_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(thicket 0.1 REQUIRED)
add_executable(consumer fly.cc)
target_link_libraries(consumer PRIVATE thicket::sim)
target_compile_definitions(consumer PRIVATE THICKET_CONFIG_DIR="${thicket_CONFIG_DIR}")
# A vehicle's own program: the flight stack alone (docs/library.md).
add_executable(own_vehicle own_vehicle.cc)
target_link_libraries(own_vehicle PRIVATE thicket::stack)
