cmake_minimum_required(VERSION 3.25)
project(thicket VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(THICKET_WERROR "Treat warnings as errors" OFF)
option(THICKET_BUILD_TESTS "Build the tests" ON)
option(THICKET_BUILD_BENCH "Configure the benchmarks (built by make bench only)" ON)
set(THICKET_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of real external test data (../shared/data); tests skip where absent")
option(THICKET_FUZZ "Build the libFuzzer fuzzers of fuzz/ (clang only)" OFF)
set(THICKET_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")

if(THICKET_SANITIZE)
  add_compile_options(-fsanitize=${THICKET_SANITIZE} -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${THICKET_SANITIZE})
endif()
if(THICKET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "THICKET_FUZZ needs clang (libFuzzer): configure with clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)  # coverage for libFuzzer in every library
endif()

# Unity builds: each target's sources compiled a batch per translation unit, so that the
# headers (Eigen, OpenCV, nlohmann-json, GoogleTest) are parsed and their templates
# instantiated once per batch instead of once per file. OFF for quicker single-file rebuilds.
option(THICKET_UNITY_BUILD "Compile each target in batches of sources (unity build)" ON)
set(THICKET_UNITY_BATCH 8 CACHE STRING "Sources per unity translation unit")
if(THICKET_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE ${THICKET_UNITY_BATCH})
endif()

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc video calib3d ml)
find_package(PNG REQUIRED)   # image files: not OpenCV's imgcodecs (src/core/image_codec.cc)
find_package(JPEG REQUIRED)
find_package(TIFF REQUIRED)  # aerial tiles (GeoTIFF)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

add_library(thicket_warnings INTERFACE)
target_compile_options(thicket_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${THICKET_WERROR}>:-Werror>)

# One target per module, linked only along the table of ../shared/DESIGN.md.
function(thicket_module name)
  cmake_parse_arguments(M "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cc)
  add_library(thicket_${name} ${srcs})
  add_library(thicket::${name} ALIAS thicket_${name})
  set_target_properties(thicket_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(thicket_${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(thicket_${name} PUBLIC ${M_DEPS}
                        PRIVATE $<BUILD_INTERFACE:thicket_warnings> ${M_PRIVATE_DEPS})
  install(TARGETS thicket_${name} EXPORT thicketTargets COMPONENT dev
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

thicket_module(core DEPS Eigen3::Eigen opencv_core opencv_imgproc opencv_video
               PRIVATE_DEPS yaml-cpp PNG::PNG JPEG::JPEG TIFF::TIFF)
thicket_module(world DEPS thicket::core PRIVATE_DEPS yaml-cpp)
thicket_module(perception DEPS thicket::core opencv_video opencv_calib3d opencv_ml)
thicket_module(render DEPS thicket::core thicket::world)
thicket_module(stack DEPS thicket::core thicket::perception thicket::odometry thicket::planning
               thicket::control)
thicket_module(sim DEPS thicket::core thicket::world thicket::render thicket::perception
               thicket::planning thicket::control thicket::odometry thicket::stack)
thicket_module(odometry DEPS thicket::core opencv_video)
thicket_module(planning DEPS thicket::core PRIVATE_DEPS yaml-cpp)
thicket_module(control DEPS thicket::core)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.71 REQUIRED)  # Boost.Math distributions (header-only)
thicket_module(experiment DEPS thicket::core thicket::world thicket::perception thicket::render
               thicket::sim thicket::planning thicket::control thicket::odometry
               nlohmann_json::nlohmann_json PRIVATE_DEPS yaml-cpp Boost::headers)
# The plan's ${THICKET_DATA_DIR} default and the plotting script's folder.
target_compile_definitions(thicket_experiment PRIVATE
                           THICKET_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts"
                           THICKET_DATA_DIR="${THICKET_DATA_DIR}")

add_subdirectory(apps)
include(cmake/install.cmake)

# The fuzz harnesses: linked into the fuzzers (THICKET_FUZZ) and into the corpus replay test.
add_library(thicket_fuzz_harnesses fuzz/harnesses.cc)
target_include_directories(thicket_fuzz_harnesses PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(thicket_fuzz_harnesses PUBLIC thicket::experiment PRIVATE thicket_warnings)
if(THICKET_FUZZ)
  add_subdirectory(fuzz)
endif()

if(THICKET_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# The ROS 1 adapter, where Debian's ROS packages are installed (scripts/install-deps.sh).
option(THICKET_ROS "Build the ROS 1 adapter (ros/) when ROS is found" ON)
# Debian's catkin configs cache BUILD_SHARED_LIBS=ON; thicket keeps the caller's choice.
if(DEFINED CACHE{BUILD_SHARED_LIBS})
  set(thicket_shared_libs_cached ON)
endif()
# catkin would install its workspace files (setup.*, env.sh, _setup_util.py, .catkin) into the
# prefix of configure time, whatever `cmake --install --prefix` says: thicket is no workspace.
set(CATKIN_INSTALL_INTO_PREFIX_ROOT FALSE)
find_package(roscpp QUIET CONFIG)
if(THICKET_ROS AND roscpp_FOUND)
  message(STATUS "ROS 1 found: building ros/ (thicket_flight_node, thicket fly --ros/--bag)")
  add_subdirectory(ros)
  if(NOT thicket_shared_libs_cached)
    unset(BUILD_SHARED_LIBS CACHE)
  endif()
  target_link_libraries(thicket_app PUBLIC thicket_ros)
  target_compile_definitions(thicket_app PUBLIC THICKET_HAVE_ROS=1)
else()
  message(STATUS "ROS 1 not found: ros/ is not built (tests of it skip)")
  if(THICKET_BUILD_TESTS)
    add_test(NAME RosAdapter.SkippedWithoutRos
             COMMAND ${CMAKE_COMMAND} -E echo
             "ROS 1 not found: the ros/ tests skip (scripts/install-deps.sh --ros installs it)")
    set_tests_properties(RosAdapter.SkippedWithoutRos PROPERTIES SKIP_REGULAR_EXPRESSION "skip")
  endif()
endif()
if(THICKET_BUILD_BENCH)
  add_subdirectory(bench EXCLUDE_FROM_ALL)  # make bench builds thicket-bench
endif()
