# Profile geometry and distances (profile readers and the NLopt and Ceres fits follow).
add_library(capfit_inverse
  fit_names.cc
  profile_geometry.cc
  profile_metrics.cc)
add_library(capfit::inverse ALIAS capfit_inverse)
target_include_directories(capfit_inverse PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capfit_inverse PUBLIC capfit::forward Eigen3::Eigen GSL::gsl)
target_compile_features(capfit_inverse PUBLIC cxx_std_17)
