# The Python module under pytest, against the C++ library it binds (test_libclouds.py), and
# the wheel that `pip install .` builds, installed into a scratch folder and used there by an
# outside program (consumer/), as a user would. Both need the Python that built the module
# (Python_EXECUTABLE, with numpy and pytest; tools/setup.sh makes a venv of it).
add_executable(clouds_python_query_reference query_reference.cpp)
target_link_libraries(clouds_python_query_reference PRIVATE clouds)
target_compile_options(clouds_python_query_reference PRIVATE -Wall -Wextra)
add_dependencies(_core clouds_python_query_reference)  # built with the module, which its test needs

set(_cloudrender "")
if(TARGET cloudrender)
  set(_cloudrender $<TARGET_FILE:cloudrender>)
endif()
add_test(NAME python.pytest
  COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${CLOUDS_PYTHON_PACKAGE_DIR}/..;CLOUDS_CLOUDRENDER=${_cloudrender};CLOUDS_QUERY_REFERENCE=$<TARGET_FILE:clouds_python_query_reference>;CLOUDS_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache")

# (its build folder under the build tree is kept between runs, so a second run only relinks)
add_test(NAME python.wheel
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wheel_test.sh ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/wheel-work ${CMAKE_CXX_COMPILER})
set_tests_properties(python.wheel PROPERTIES LABELS python TIMEOUT 900
  ENVIRONMENT CLOUDS_CACHE_DIR=${PROJECT_BINARY_DIR}/test-cache)
