add_executable(cloudrender main.cpp frame_range.cpp crop_box.cpp)
target_include_directories(cloudrender PRIVATE ${PROJECT_SOURCE_DIR}/apps)  # (common/: flags shared with cloudgpu)
target_link_libraries(cloudrender PRIVATE clouds CLI11::CLI11)
install(TARGETS cloudrender RUNTIME DESTINATION bin)
