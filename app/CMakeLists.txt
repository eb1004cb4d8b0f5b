add_executable(gripper-eval src/main.cc src/sample_command.cc src/evaluate_command.cc
                            src/run_options.cc src/output.cc)
target_include_directories(gripper-eval PRIVATE src)
target_link_libraries(gripper-eval PRIVATE ge::pipeline ge::store CLI11::CLI11
                                           nlohmann_json::nlohmann_json)
target_compile_definitions(gripper-eval PRIVATE GE_VERSION="${PROJECT_VERSION}")
# The binary lives at build/gripper-eval, as the README's commands use it.
set_target_properties(gripper-eval PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
