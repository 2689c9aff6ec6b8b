add_executable(sandglass-cli main.cpp)
set_target_properties(sandglass-cli PROPERTIES OUTPUT_NAME sandglass
                      RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(sandglass-cli PRIVATE sandglass::sandglass CLI11::CLI11 sandglass_warnings)
install(TARGETS sandglass-cli RUNTIME DESTINATION bin)
