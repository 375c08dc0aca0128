# Every dependency comes from Debian's packages through its own CMake config.
find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(xsimd REQUIRED)
find_package(embree 3 REQUIRED)
# zlib for the PNG encoder (io/png.h); libopenexr-dev depends on zlib1g-dev
find_package(ZLIB REQUIRED)

# Debian's OpenImageIO config names /usr/include/opencv4, which does not exist
# without OpenCV; CMake refuses imported targets with missing include paths.
foreach(_oiio_target OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util)
  if(TARGET ${_oiio_target})
    foreach(_prop INTERFACE_INCLUDE_DIRECTORIES INTERFACE_SYSTEM_INCLUDE_DIRECTORIES)
      get_target_property(_dirs ${_oiio_target} ${_prop})
      if(_dirs)
        list(FILTER _dirs EXCLUDE REGEX "opencv4")
        set_target_properties(${_oiio_target} PROPERTIES ${_prop} "${_dirs}")
      endif()
    endforeach()
  endif()
endforeach()

if(CLOUDS_BUILD_APPS)
  find_package(CLI11 REQUIRED)
endif()
# The GLSL port's GL and EGL entry points come through libepoxy (Debian's libepoxy-dev), which
# loads libGL/libEGL at run time: Mesa's llvmpipe here, a GPU vendor's driver elsewhere.
if(CLOUDS_BUILD_APPS AND CLOUDS_BUILD_GPU_PORT)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(epoxy REQUIRED IMPORTED_TARGET epoxy)
endif()
if(CLOUDS_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(CLOUDS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# Debian's xsimd config links a target "xtl" that nothing defines (xsimd's optional xtl
# support); libclouds uses xsimd headers only, so drop that link.
if(TARGET xsimd)
  set_target_properties(xsimd PROPERTIES INTERFACE_LINK_LIBRARIES "")
endif()

# OpenVDB (Debian's libopenvdb-dev) for libclouds_vdb and cloudvdb only; optional. Found by
# hand: its FindOpenVDB.cmake brings its own FindTBB and FindOpenEXR, which would shadow the
# config packages found above.
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h)
find_library(OPENVDB_LIBRARY openvdb)
find_package(Imath CONFIG QUIET)
if(OPENVDB_INCLUDE_DIR AND OPENVDB_LIBRARY AND TARGET Imath::Imath)
  add_library(clouds_openvdb INTERFACE IMPORTED)
  set_target_properties(clouds_openvdb PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${OPENVDB_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${OPENVDB_LIBRARY};TBB::tbb;Imath::Imath")
  set(CLOUDS_HAVE_OPENVDB ON)
else()
  message(STATUS "OpenVDB not found (libopenvdb-dev): no libclouds_vdb, cloudvdb or their tests")
  set(CLOUDS_HAVE_OPENVDB OFF)
endif()
