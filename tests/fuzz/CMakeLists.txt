# The libFuzzer targets (docs/FUZZING.md): one binary per reader, fuzz_<name> from <name>_fuzz.cpp,
# and fuzz_make_seeds, which writes the seed corpora of corpus/. Built by tests/fuzz/run.sh.
set(_fuzz_targets scene tga exr_plate exr_volume heightmap textures cache_entry cli)
foreach(_name ${_fuzz_targets} make_seeds)
  if(_name STREQUAL "make_seeds")
    add_executable(fuzz_make_seeds make_seeds.cpp)
  else()
    add_executable(fuzz_${_name} ${_name}_fuzz.cpp)
    target_link_options(fuzz_${_name} PRIVATE -fsanitize=fuzzer)
  endif()
  target_include_directories(fuzz_${_name} PRIVATE ${PROJECT_SOURCE_DIR}/libclouds/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(fuzz_${_name} PRIVATE -ffp-contract=off)
  target_link_libraries(fuzz_${_name} PRIVATE clouds nlohmann_json::nlohmann_json)
endforeach()
# the apps' option parsers, compiled in (the apps themselves are not built here)
target_sources(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/apps/cloudrender/frame_range.cpp
  ${PROJECT_SOURCE_DIR}/apps/cloudrender/crop_box.cpp ${PROJECT_SOURCE_DIR}/apps/noisebake/texture_size.cpp)
target_include_directories(fuzz_cli PRIVATE ${PROJECT_SOURCE_DIR}/apps/cloudrender ${PROJECT_SOURCE_DIR}/apps/noisebake)
target_compile_definitions(fuzz_make_seeds PRIVATE CLOUDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CLOUDS_SEED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/seed-assets")
