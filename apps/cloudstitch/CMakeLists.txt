add_executable(cloudstitch main.cpp)
target_link_libraries(cloudstitch PRIVATE clouds CLI11::CLI11)
install(TARGETS cloudstitch RUNTIME DESTINATION bin)
