add_executable(capfit capfit.cc command_args.cc extract_command.cc fit_command.cc
               folder_commands.cc interrupt.cc merge_command.cc shard_option.cc sweep_command.cc)
target_include_directories(capfit PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(capfit PRIVATE capfit::forward capfit::inverse capfit::data capfit::workflows CLI11::CLI11
                      Threads::Threads)
# capfit extract (apps/extract_command.cc) measures images only with OpenCV; without it the
# subcommand says so.
if(CAPFIT_WITH_OPENCV)
  target_link_libraries(capfit PRIVATE capfit::extract capfit::image_io)
  target_compile_definitions(capfit PRIVATE CAPFIT_WITH_OPENCV=1)
endif()
