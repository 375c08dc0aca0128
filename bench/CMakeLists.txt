# One benchmark binary per area: bench_<area>.cpp.
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(_b ${_benches})
  get_filename_component(_name ${_b} NAME_WE)
  add_executable(${_name} ${_b})
  # (tests/: render/seed_scene.h, the fixed view every benchmark measures)
  target_include_directories(${_name} PRIVATE ${PROJECT_SOURCE_DIR}/libclouds/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${_name} PRIVATE clouds benchmark::benchmark glm::glm xsimd)
  # (bench_io writes the plates of the seed-asset and terrain scenes too)
  target_compile_definitions(${_name} PRIVATE CLOUDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                              CLOUDS_SEED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/seed-assets")
endforeach()

# A self-contained thread-scaling probe for other machines (needs only libtbb and libembree3).
option(CLOUDS_BUILD_SCALING_PROBE "Build bench/scaling_probe (no OpenImageIO/OpenEXR)" OFF)
if(CLOUDS_BUILD_SCALING_PROBE)
  file(GLOB_RECURSE _probe_src CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/libclouds/src/kernel/*.cpp ${PROJECT_SOURCE_DIR}/libclouds/src/render/*.cpp
    ${PROJECT_SOURCE_DIR}/libclouds/src/noise/*.cpp ${PROJECT_SOURCE_DIR}/libclouds/src/scene/*.cpp
    ${PROJECT_SOURCE_DIR}/libclouds/src/terrain/*.cpp)
  add_executable(scaling_probe scaling_probe.cpp io_stub.cpp ${PROJECT_SOURCE_DIR}/libclouds/src/image.cpp ${_probe_src})
  target_include_directories(scaling_probe PRIVATE ${PROJECT_SOURCE_DIR}/libclouds/include ${PROJECT_SOURCE_DIR}/libclouds/src
                                                   ${PROJECT_SOURCE_DIR}/tests)
  target_compile_options(scaling_probe PRIVATE -ffp-contract=off -fno-math-errno)
  target_compile_definitions(scaling_probe PRIVATE CLOUDS_SEED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/seed-assets")
  include(${PROJECT_SOURCE_DIR}/cmake/KernelFlags.cmake)
  clouds_kernel_flags(${PROJECT_SOURCE_DIR}/libclouds/src)
  target_link_libraries(scaling_probe PRIVATE TBB::tbb embree glm::glm xsimd nlohmann_json::nlohmann_json -static-libstdc++ -static-libgcc)
endif()
