# libclouds: one file per concept under src/, a small public API under include/clouds/.
file(GLOB_RECURSE CLOUDS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Shared, so that a consumer of the installed package needs only TBB (the public
# dependency); OpenEXR and the rest stay private. OpenImageIO is not linked at all: the
# module clouds_oiio below links it, and libclouds loads it on first use
# (src/io/oiio_plugin.h says why).
add_library(clouds SHARED ${CLOUDS_SOURCES})
add_library(libclouds::clouds ALIAS clouds)
target_include_directories(clouds
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# Determinism: no FMA contraction, so every build and lane width rounds the same.
target_compile_options(clouds PRIVATE -ffp-contract=off -fno-math-errno -Wall -Wextra)
# the texture cache's keys name the library version (with its build id)
set_source_files_properties(src/render/texture_cache.cpp PROPERTIES COMPILE_DEFINITIONS CLOUDS_VERSION="${PROJECT_VERSION}")
target_link_libraries(clouds
  PUBLIC TBB::tbb
  PRIVATE glm::glm OpenEXR::OpenEXR nlohmann_json::nlohmann_json xsimd embree ZLIB::ZLIB ${CMAKE_DL_LIBS})
set_target_properties(clouds PROPERTIES OUTPUT_NAME clouds VERSION ${PROJECT_VERSION})
# only clouds:: is exported (exports.map says why)
target_link_options(clouds PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map")
set_property(TARGET clouds APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/exports.map)

# libclouds_oiio.so beside libclouds.so, in the build tree and in an installed prefix alike.
add_library(clouds_oiio MODULE ${CMAKE_CURRENT_SOURCE_DIR}/plugins/oiio_images.cpp)
target_include_directories(clouds_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(clouds_oiio PRIVATE -Wall -Wextra -fvisibility=hidden)
# Not linked to clouds (that would make a cycle with the dependency below): the few
# libclouds symbols it uses (clouds::Error, io::fail, ...) bind to the libclouds.so that
# loaded it, which every process that can load it already has.
target_link_libraries(clouds_oiio PRIVATE OpenImageIO::OpenImageIO)
set_target_properties(clouds_oiio PROPERTIES PREFIX "lib" OUTPUT_NAME clouds_oiio
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
# whoever builds libclouds builds the plugin with it (tests and apps load it at run time)
add_dependencies(clouds clouds_oiio)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS clouds EXPORT libcloudsTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS clouds_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/clouds DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT libcloudsTargets NAMESPACE libclouds:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/libclouds)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/libcloudsConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/libcloudsConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/libclouds)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/libcloudsConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/libcloudsConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/libcloudsConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/libclouds)
# pkg-config's libclouds.pc, for a build system without CMake (relocatable: its prefix is
# the path from the .pc file's folder back to the install prefix)
file(RELATIVE_PATH CLOUDS_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
configure_file(${PROJECT_SOURCE_DIR}/cmake/libclouds.pc.in ${CMAKE_CURRENT_BINARY_DIR}/libclouds.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/libclouds.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# One translation unit per instruction set of the tile kernel (render/isa.cpp picks one
# at run time). -ffp-contract=off above keeps FMA out, so every build rounds alike.
include(${PROJECT_SOURCE_DIR}/cmake/KernelFlags.cmake)
clouds_kernel_flags(src)

# libclouds_vdb: the cloud layer as an OpenVDB file (clouds/vdb.h). A library of its own, so
# that libclouds does not load OpenVDB and its dependencies into every process.
if(CLOUDS_HAVE_OPENVDB)
  add_library(clouds_vdb SHARED ${CMAKE_CURRENT_SOURCE_DIR}/vdb/cloud_vdb.cpp)
  add_library(libclouds::vdb ALIAS clouds_vdb)
  target_include_directories(clouds_vdb PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(clouds_vdb PRIVATE -Wall -Wextra)
  target_link_libraries(clouds_vdb PUBLIC clouds PRIVATE clouds_openvdb)
  target_link_options(clouds_vdb PRIVATE "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/exports.map")
  set_target_properties(clouds_vdb PROPERTIES OUTPUT_NAME clouds_vdb VERSION ${PROJECT_VERSION} EXPORT_NAME vdb)
  install(TARGETS clouds_vdb EXPORT libcloudsTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
