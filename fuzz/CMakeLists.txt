# libFuzzer fuzzers, one a harness of harnesses.h (clang only; `make fuzz` configures a build
# folder of its own with clang++-14, -DTHICKET_FUZZ=ON and the sanitizers).
set(THICKET_FUZZ_HARNESSES stem_map world_yaml config_yaml plan pfm flo ply calib depth_model
    manifest matrix image)
foreach(h ${THICKET_FUZZ_HARNESSES})
  add_executable(fuzz_${h} fuzz_main.cc)
  target_compile_definitions(fuzz_${h} PRIVATE THICKET_FUZZ_HARNESS=${h})
  target_link_libraries(fuzz_${h} PRIVATE thicket_fuzz_harnesses)
  target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzzers DEPENDS ${THICKET_FUZZ_HARNESSES_TARGETS})
foreach(h ${THICKET_FUZZ_HARNESSES})
  add_dependencies(fuzzers fuzz_${h})
endforeach()
