add_executable(cloudvdb main.cpp)
target_link_libraries(cloudvdb PRIVATE clouds_vdb CLI11::CLI11)
install(TARGETS cloudvdb RUNTIME DESTINATION bin)
