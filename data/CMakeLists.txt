find_package(nlohmann_json 3.10 REQUIRED)
add_library(capfit_data atomic_file.cc fit_io.cc fit_report.cc fit_state.cc hdf5_writer.cc
            manifest.cc measured_capsule_io.cc profile_reader.cc result_io.cc sweep_io.cc synth.cc
            version.cc)
add_library(capfit::data ALIAS capfit_data)
target_include_directories(capfit_data PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capfit_data PUBLIC capfit::forward capfit::inverse
                      nlohmann_json::nlohmann_json)
target_include_directories(capfit_data PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(capfit_data PRIVATE ${HDF5_LIBRARIES} PkgConfig::TOMLPLUSPLUS)
target_compile_definitions(capfit_data PRIVATE CAPFIT_VERSION="${PROJECT_VERSION}")
target_compile_features(capfit_data PUBLIC cxx_std_17)
