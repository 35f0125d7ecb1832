find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per module, from tests/<module>/*_test.cc.
function(thicket_tests module)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cc)
  if(NOT srcs)
    return()
  endif()
  add_executable(${module}_tests ${srcs})
  target_link_libraries(${module}_tests PRIVATE ${ARGN} GTest::gtest_main thicket_warnings)
  target_compile_definitions(${module}_tests PRIVATE
    THICKET_DATA_DIR="${THICKET_DATA_DIR}" THICKET_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(${module}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

thicket_tests(core thicket::core yaml-cpp TIFF::TIFF)
thicket_tests(world thicket::world)
thicket_tests(perception thicket::perception)
thicket_tests(render thicket::render)
thicket_tests(sim thicket::sim)
thicket_tests(odometry thicket::odometry)
thicket_tests(planning thicket::planning)
thicket_tests(control thicket::control)
thicket_tests(stack thicket::stack)
thicket_tests(experiment thicket::experiment)
thicket_tests(apps thicket_app)
thicket_tests(fuzz thicket_fuzz_harnesses)

# The command-line tests run the real binary. Each file keeps its own scratch and plan
# helpers under the same names, in a namespace of its own (tests/apps/cli_run.h).
set_target_properties(apps_tests PROPERTIES UNITY_BUILD_UNIQUE_ID THICKET_UNITY_ID)
add_dependencies(apps_tests thicket)
target_compile_definitions(apps_tests PRIVATE THICKET_BIN="$<TARGET_FILE:thicket>")

# The installed package: cmake --install, an outside find_package(thicket) project, cpack.
add_test(NAME Install.PackageBuildsAnOutsideProjectThatFlies
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(Install.PackageBuildsAnOutsideProjectThatFlies PROPERTIES TIMEOUT 600)
