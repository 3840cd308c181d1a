# OpenCV for capsule images and videos (data/images, capfit extract, capfit synth --format): the
# modules core, imgproc, imgcodecs and videoio only. Debian's per-module packages
# (libopencv-core-dev, ...; scripts/install-deps.sh) ship their headers and libraries but not
# OpenCVConfig.cmake, which comes with the whole libopencv-dev (Qt, VTK and MPI with it); so the
# config package is used when present and the four libraries are found directly otherwise.
# CAPFIT_WITH_OPENCV defaults to ON when they are found; without it the rest of capfit builds and
# tests, and `capfit extract` says it needs OpenCV.
set(capfit_opencv_modules core imgproc imgcodecs videoio)
find_package(OpenCV 4 QUIET COMPONENTS ${capfit_opencv_modules})
set(capfit_opencv_found FALSE)
if(OpenCV_FOUND)
  set(capfit_opencv_found TRUE)
else()
  find_path(CAPFIT_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
  set(capfit_opencv_libraries "")
  if(CAPFIT_OPENCV_INCLUDE_DIR)
    set(capfit_opencv_found TRUE)
  endif()
  foreach(module ${capfit_opencv_modules})
    find_library(CAPFIT_OPENCV_${module}_LIBRARY opencv_${module})
    if(NOT CAPFIT_OPENCV_${module}_LIBRARY)
      set(capfit_opencv_found FALSE)
    endif()
    list(APPEND capfit_opencv_libraries ${CAPFIT_OPENCV_${module}_LIBRARY})
  endforeach()
endif()
option(CAPFIT_WITH_OPENCV "Build image and video support (capfit extract; needs OpenCV 4)"
       ${capfit_opencv_found})
if(CAPFIT_WITH_OPENCV)
  if(NOT capfit_opencv_found)
    message(FATAL_ERROR "CAPFIT_WITH_OPENCV is ON but OpenCV's core, imgproc, imgcodecs and "
                        "videoio were not found (scripts/install-deps.sh installs them)")
  endif()
  add_library(capfit_opencv INTERFACE)
  add_library(capfit::opencv ALIAS capfit_opencv)
  if(OpenCV_FOUND)
    target_include_directories(capfit_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
    target_link_libraries(capfit_opencv INTERFACE ${OpenCV_LIBS})
  else()
    target_include_directories(capfit_opencv SYSTEM INTERFACE ${CAPFIT_OPENCV_INCLUDE_DIR})
    target_link_libraries(capfit_opencv INTERFACE ${capfit_opencv_libraries})
  endif()
endif()
message(STATUS "capfit: OpenCV image support ${CAPFIT_WITH_OPENCV} (CAPFIT_WITH_OPENCV)")
