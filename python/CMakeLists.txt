# The Python module `libclouds` (docs/PYTHON.md): a thin nanobind binding of the public API,
# one file per concept of it under src/, and the package's Python side under libclouds/.
# Built in the main tree (CLOUDS_BUILD_PYTHON, for pytest) and by scikit-build-core for a
# wheel (pyproject.toml); either way the module links the libclouds.so of this build.
find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
# nanobind comes from PyPI (pip install nanobind) into the interpreter's environment; it
# names its CMake package's folder itself.
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
  OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE _nanobind_dir RESULT_VARIABLE _nanobind_rc)
if(NOT _nanobind_rc EQUAL 0)
  message(FATAL_ERROR "CLOUDS_BUILD_PYTHON: ${Python_EXECUTABLE} has no nanobind (pip install nanobind)")
endif()
find_package(nanobind CONFIG REQUIRED PATHS "${_nanobind_dir}" NO_DEFAULT_PATH)

file(GLOB _binding_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NB_STATIC: nanobind's own runtime linked into the module, so the wheel is one extension
# beside libclouds.so; the stable ABI is not used (numpy's ndarray needs no more).
nanobind_add_module(_core NB_STATIC ${_binding_sources})
target_link_libraries(_core PRIVATE clouds)
target_compile_options(_core PRIVATE -Wall -Wextra)

# The package in the build tree: build/python/libclouds/ holds the extension and the package's
# Python files, so that PYTHONPATH=build/python imports it (the extension finds libclouds.so
# through its build RPATH).
set(CLOUDS_PYTHON_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/libclouds CACHE INTERNAL "")
set_target_properties(_core PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CLOUDS_PYTHON_PACKAGE_DIR})
file(GLOB _package_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/libclouds/*.py)
foreach(_file ${_package_files})
  get_filename_component(_name ${_file} NAME)
  add_custom_command(TARGET _core POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${_file} ${CLOUDS_PYTHON_PACKAGE_DIR}/${_name})
endforeach()

# The wheel (component "python": the only one pyproject.toml installs, and no part of a plain
# `cmake --install`): the extension and libclouds.so with its image plugin side by side in the
# package, found through $ORIGIN.
set_target_properties(_core PROPERTIES INSTALL_RPATH "$ORIGIN")
install(TARGETS _core LIBRARY DESTINATION libclouds COMPONENT python EXCLUDE_FROM_ALL)
install(TARGETS clouds clouds_oiio LIBRARY DESTINATION libclouds COMPONENT python NAMELINK_SKIP EXCLUDE_FROM_ALL)
install(FILES ${_package_files} DESTINATION libclouds COMPONENT python EXCLUDE_FROM_ALL)
