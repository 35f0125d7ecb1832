find_package(nlohmann_json 3 REQUIRED)
file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM app_srcs ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(thicket_app ${app_srcs})
target_include_directories(thicket_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(thicket_app PUBLIC thicket::planning thicket::control thicket::perception thicket::sim thicket::render thicket::world thicket::core
                      CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE thicket_warnings)
target_link_libraries(thicket_app PUBLIC thicket::odometry)
# thicket experiment: plan files (YAML), its plotting script and the external data folder.
target_link_libraries(thicket_app PRIVATE yaml-cpp)
target_compile_definitions(thicket_app PRIVATE THICKET_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts"
                           THICKET_DATA_DIR="${THICKET_DATA_DIR}")
add_executable(thicket main.cc)
target_link_libraries(thicket PRIVATE thicket_app thicket_warnings)
