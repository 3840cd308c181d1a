# Profile geometry and distances, and the NLopt and Ceres fits of the forward model to them.
add_library(capfit_inverse
  atlas.cc
  contour_order.cc
  critical_route.cc
  distance_derivative.cc
  fit.cc
  fit_backends.cc
  fit_minimum.cc
  fit_layout.cc
  fit_residual.cc
  fit_start.cc
  model_curve.cc
  population.cc
  profile_geometry.cc
  profile_metrics.cc
  shape_predictor.cc)
add_library(capfit::inverse ALIAS capfit_inverse)
target_include_directories(capfit_inverse PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capfit_inverse PUBLIC capfit::forward Eigen3::Eigen GSL::gsl
                      PRIVATE Ceres::ceres NLopt::nlopt)
target_compile_features(capfit_inverse PUBLIC cxx_std_17)
# The segment predicates (segments.h) test orientation determinants for exact zero and sign: each
# product must round once. With FMA (CAPFIT_ARCH) the compiler would fuse one product of the
# difference and not the other, so collinear pixel points would seem to cross.
set_source_files_properties(profile_geometry.cc profile_metrics.cc PROPERTIES
                            COMPILE_OPTIONS -ffp-contract=off)

# Workflows over the library: the batch fit of capsule folders (capfit fit), the sweep of a grid
# (capfit sweep, capfit atlas build) and synthetic capsule folders (capfit synth). They read and
# write files, so they link the data layer, which the fits themselves do not.
add_library(capfit_workflows fit_batch.cc fit_merge.cc sweep_batch.cc synth.cc synth_images.cc)
add_library(capfit::workflows ALIAS capfit_workflows)
target_link_libraries(capfit_workflows PUBLIC capfit::inverse capfit::data PRIVATE Threads::Threads)
target_compile_features(capfit_workflows PUBLIC cxx_std_17)
# capfit synth's image formats write their files with OpenCV (data/image_io.h) when it is there.
if(CAPFIT_WITH_OPENCV)
  target_link_libraries(capfit_workflows PRIVATE capfit::image_io)
  target_compile_definitions(capfit_workflows PRIVATE CAPFIT_WITH_OPENCV)
endif()
