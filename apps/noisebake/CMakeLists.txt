add_executable(noisebake main.cpp texture_size.cpp)
target_link_libraries(noisebake PRIVATE clouds CLI11::CLI11)
install(TARGETS noisebake RUNTIME DESTINATION bin)
