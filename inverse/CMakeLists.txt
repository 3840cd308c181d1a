# The inverse module (profile residuals, NLopt and Ceres fits) arrives with the fitting issue; the
# target exists now so that apps and tests can link it under its final name.
add_library(capfit_inverse INTERFACE)
add_library(capfit::inverse ALIAS capfit_inverse)
target_link_libraries(capfit_inverse INTERFACE capfit::forward)
