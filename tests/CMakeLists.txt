# One test binary per area; each area's sources are the files in its folder.
include(GoogleTest)
function(clouds_test_area area)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/*.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(clouds_tests_${area} ${_src})
  target_include_directories(clouds_tests_${area} PRIVATE ${PROJECT_SOURCE_DIR}/libclouds/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(clouds_tests_${area} PRIVATE -ffp-contract=off)
  target_link_libraries(clouds_tests_${area} PRIVATE clouds GTest::gtest GTest::gtest_main glm::glm xsimd nlohmann_json::nlohmann_json)
  target_compile_definitions(clouds_tests_${area} PRIVATE
    CLOUDS_SEED_ASSETS="${PROJECT_SOURCE_DIR}/../shared/seed-assets"
    CLOUDS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CLOUDS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  foreach(_app cloudrender noisebake cloudcheck)
    if(TARGET ${_app})
      string(TOUPPER ${_app} _APP)
      target_compile_definitions(clouds_tests_${area} PRIVATE CLOUDS_${_APP}="$<TARGET_FILE:${_app}>")
      add_dependencies(clouds_tests_${area} ${_app})
    endif()
  endforeach()
  gtest_discover_tests(clouds_tests_${area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${area})
endfunction()

foreach(area model noise io render terrain check)
  clouds_test_area(${area})
endforeach()
# The EXR tests read headers with OpenEXR itself, not only through libclouds' reader.
target_link_libraries(clouds_tests_io PRIVATE OpenEXR::OpenEXR)

# The GLSL port on this machine's GL (llvmpipe in CI) against cloudcheck (tests/gpu/port_suite_test.cpp).
if(TARGET cloudgpu_port)
  clouds_test_area(gpu)
  target_link_libraries(clouds_tests_gpu PRIVATE cloudgpu_port OpenEXR::OpenEXR)
endif()

# find_package(libclouds) from an installed tree, as an offline tool would (not in a
# sanitizer build: the plain consumer cannot load an instrumented library).
if(NOT CLOUDS_SANITIZE)
add_test(NAME consumer.find_package
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer-work)
set_tests_properties(consumer.find_package PROPERTIES LABELS consumer TIMEOUT 300)
endif()
