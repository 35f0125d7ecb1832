# The ROS 1 adapter (ros/): built when Debian's ROS 1 packages are found. C++17, because
# Debian's message headers do not compile as C++20; the thicket headers it includes are plain
# C++17, and no C++20 unit includes a ROS header (apps/ sees only thicket_ros/*.h).
# Debian's ROS CMake configs run Python modules of the system's interpreter (ament_package).
if(EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3)
endif()
find_package(GTest REQUIRED)
# cv_bridge (and with it OpenCV's imgcodecs, GDAL and 130 more shared libraries) only for the
# flight node, which converts images of any encoding; the simulator's side fills its images
# itself, so that `thicket` starts in a fraction of the time.
set(THICKET_ROS_PACKAGES roscpp rosbag rosbag_storage sensor_msgs nav_msgs
    geometry_msgs visualization_msgs diagnostic_msgs rosgraph_msgs std_msgs)
set(ros_includes "")
set(ros_libraries "")
foreach(pkg ${THICKET_ROS_PACKAGES} cv_bridge)
  find_package(${pkg} REQUIRED CONFIG)
  list(APPEND ros_includes ${${pkg}_INCLUDE_DIRS})
endforeach()
foreach(pkg ${THICKET_ROS_PACKAGES})
  list(APPEND ros_libraries ${${pkg}_LIBRARIES})
endforeach()
list(REMOVE_DUPLICATES ros_includes)

# The adapter, in two parts: thicket_ros (conversions, the lockstep protocol, the simulator's
# link and the bag recorder: what `thicket` links) and thicket_ros_node (the flight node).
add_library(thicket_ros STATIC src/conversions.cc src/ros_link.cc src/bag_recorder.cc)
add_library(thicket_ros_node STATIC
  src/image_in.cc src/camera_fit.cc src/flight_node.cc)
foreach(lib thicket_ros thicket_ros_node)
  set_target_properties(${lib} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                        POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${lib} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_include_directories(${lib} SYSTEM PRIVATE ${ros_includes})
  target_compile_options(${lib} PRIVATE -Wno-deprecated-declarations)
endforeach()
target_link_libraries(thicket_ros PUBLIC thicket::stack thicket::sim PRIVATE ${ros_libraries}
                      yaml-cpp thicket_warnings)
target_link_libraries(thicket_ros_node PUBLIC thicket_ros PRIVATE ${ros_libraries}
                      ${cv_bridge_LIBRARIES} yaml-cpp thicket_warnings)

add_executable(thicket_flight_node src/flight_node_main.cc)
set_target_properties(thicket_flight_node PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_include_directories(thicket_flight_node SYSTEM PRIVATE ${ros_includes})
target_include_directories(thicket_flight_node PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(thicket_flight_node PRIVATE thicket_ros_node ${ros_libraries}
                      thicket_warnings)

if(THICKET_BUILD_TESTS)
  find_package(topic_tools REQUIRED CONFIG)
  find_package(nlohmann_json 3 REQUIRED)
  # ros_unit_tests: conversions and camera fits; ros_tests: processes over a roscore.
  add_executable(ros_unit_tests tests/conversions_test.cc)
  add_executable(ros_tests tests/ros_node_test.cc)
  foreach(t ros_unit_tests ros_tests)
    set_target_properties(${t} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
    target_include_directories(${t} SYSTEM PRIVATE ${ros_includes} ${topic_tools_INCLUDE_DIRS})
    target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src
                               ${CMAKE_SOURCE_DIR}/tests)
    target_link_libraries(${t} PRIVATE thicket_ros_node ${ros_libraries} ${topic_tools_LIBRARIES}
                          nlohmann_json::nlohmann_json GTest::gtest_main thicket_warnings)
    target_compile_options(${t} PRIVATE -Wno-deprecated-declarations)
  endforeach()
  target_compile_definitions(ros_tests PRIVATE
    THICKET_BIN="$<TARGET_FILE:thicket>"
    THICKET_FLIGHT_NODE="$<TARGET_FILE:thicket_flight_node>"
    THICKET_ROS_PACKAGE_PATH="${CMAKE_CURRENT_BINARY_DIR}/package")
  add_dependencies(ros_tests thicket thicket_flight_node thicket_ros_package)
  gtest_discover_tests(ros_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
  gtest_discover_tests(ros_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

# A ROS package in the build folder (package.xml, launch files, the executables), so that
# `source build/ros/setup.bash` makes `roslaunch thicket_ros sim_flight.launch` work.
set(pkg_dir ${CMAKE_CURRENT_BINARY_DIR}/package/thicket_ros)
configure_file(package.xml.in ${pkg_dir}/package.xml @ONLY)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/launch ${pkg_dir}/launch SYMBOLIC)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/scripts/thicket_sim ${pkg_dir}/thicket_sim SYMBOLIC)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/setup.bash
     "export ROS_PACKAGE_PATH=${CMAKE_CURRENT_BINARY_DIR}/package\${ROS_PACKAGE_PATH:+:\$ROS_PACKAGE_PATH}\n")
add_custom_target(thicket_ros_package ALL
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:thicket_flight_node>
          ${pkg_dir}/thicket_flight_node
  COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:thicket> ${pkg_dir}/thicket
  DEPENDS thicket_flight_node thicket)
