add_executable(capfit capfit.cc command_args.cc fit_command.cc folder_commands.cc interrupt.cc
               merge_command.cc shard_option.cc sweep_command.cc)
target_include_directories(capfit PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(capfit PRIVATE capfit::forward capfit::inverse capfit::data capfit::workflows CLI11::CLI11
                      Threads::Threads)
