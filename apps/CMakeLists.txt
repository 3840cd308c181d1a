add_executable(capfit capfit.cc)
target_link_libraries(capfit PRIVATE capfit::forward capfit::inverse capfit::data CLI11::CLI11)
