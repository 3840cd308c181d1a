add_executable(capfit capfit.cc fit_command.cc interrupt.cc shard_option.cc)
target_include_directories(capfit PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(capfit PRIVATE capfit::forward capfit::inverse capfit::data capfit::workflows CLI11::CLI11
                      Threads::Threads)
