add_library(capfit_forward
  boundary.cc
  capsule.cc
  capsule_branch.cc
  capsule_continuation.cc
  capsule_descriptors.cc
  capsule_explicit.cc
  capsule_krylov.cc
  capsule_newton.cc
  capsule_residual.cc
  capsule_sensitivity.cc
  capsule_shape.cc
  capsule_stability.cc
  critical.cc
  convergence.cc
  presets.cc
  solve_cost.cc
  elliptic.cc
  layer_assembly.cc
  material_map.cc
  membrane.cc
  membrane_boundary.cc
  membrane_law.cc
  meridian_spectral.cc
  rigid_sphere.cc
  ring_kernel.cc
  tube.cc
  validation.cc)
add_library(capfit::forward ALIAS capfit_forward)
target_include_directories(capfit_forward PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capfit_forward PUBLIC Eigen3::Eigen GSL::gsl)
target_compile_features(capfit_forward PUBLIC cxx_std_17)
