find_package(nlohmann_json 3.10 REQUIRED)

# The profile readers and the capsule manifest on their own (Eigen, nlohmann_json and toml++
# only), so that the fuzz build compiles just these two files and what they include.
add_library(capfit_readers manifest.cc profile_reader.cc)
add_library(capfit::readers ALIAS capfit_readers)
target_include_directories(capfit_readers PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capfit_readers PUBLIC Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json)
target_compile_features(capfit_readers PUBLIC cxx_std_17)
if(CAPFIT_FUZZ)
  # toml++ compiled in from its headers, so that its parser is instrumented and fuzzed too
  # (Debian's libtomlplusplus is a prebuilt shared library).
  target_include_directories(capfit_readers PRIVATE ${TOMLPLUSPLUS_INCLUDE_DIRS})
  target_compile_definitions(capfit_readers PRIVATE TOML_HEADER_ONLY=1)
  # toml++ 3.3.0 (bookworm) reaches __builtin_unreachable in is_non_ascii_horizontal_whitespace
  # on some non-ASCII characters outside strings (upstream issues #190 and #295, fixed after
  # 3.3.0); the fuzzer found it at once. It is not ours to patch, so that one check is off where
  # toml++ is compiled in; docs/reliability.md says what the shipped build does instead.
  set_source_files_properties(manifest.cc PROPERTIES COMPILE_OPTIONS -fno-sanitize=unreachable)
else()
  target_link_libraries(capfit_readers PRIVATE PkgConfig::TOMLPLUSPLUS)
endif()

add_library(capfit_data atlas_io.cc atomic_file.cc capsule_image.cc fit_io.cc fit_options_json.cc
            fit_outputs.cc fit_overview.cc fit_report.cc fit_shard.cc fit_state.cc hdf5_writer.cc
            measured_capsule_io.cc result_io.cc shard.cc sweep_io.cc version.cc)
add_library(capfit::data ALIAS capfit_data)
target_include_directories(capfit_data PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(capfit_data PUBLIC capfit::readers capfit::forward capfit::inverse
                      nlohmann_json::nlohmann_json)
target_include_directories(capfit_data PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(capfit_data PRIVATE ${HDF5_LIBRARIES} PkgConfig::TOMLPLUSPLUS)
target_compile_definitions(capfit_data PRIVATE CAPFIT_VERSION="${PROJECT_VERSION}")
target_compile_features(capfit_data PUBLIC cxx_std_17)

# Image and video files (data/image_io.h): only with OpenCV.
if(CAPFIT_WITH_OPENCV)
  add_library(capfit_image_io image_io.cc)
  add_library(capfit::image_io ALIAS capfit_image_io)
  target_link_libraries(capfit_image_io PUBLIC capfit::data PRIVATE capfit::opencv)
  target_compile_features(capfit_image_io PUBLIC cxx_std_17)
endif()

# capfit extract's kernels and its capsule folder (data/extract.h, docs/images.md): only with
# OpenCV.
if(CAPFIT_WITH_OPENCV)
  add_library(capfit_extract background.cc extract.cc extract_folder.cc extract_line_centre.cc
              extract_sidecar.cc outline_extract.cc steady_check.cc tube_walls.cc)
  add_library(capfit::extract ALIAS capfit_extract)
  target_link_libraries(capfit_extract PUBLIC capfit::data PRIVATE capfit::opencv
                        PkgConfig::TOMLPLUSPLUS)
  target_compile_features(capfit_extract PUBLIC cxx_std_17)
endif()
