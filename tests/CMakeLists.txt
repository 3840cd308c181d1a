capfit_add_test(forward_tests LABEL unit
  SOURCES
    forward/elliptic_test.cc
    forward/ring_kernel_test.cc
    forward/layer_assembly_test.cc
    forward/tube_validation_test.cc
    forward/convergence_test.cc
    forward/membrane_law_test.cc
    forward/meridian_spectral_test.cc
    forward/material_map_test.cc
    forward/membrane_test.cc
    forward/membrane_boundary_test.cc
    forward/solve_cost_test.cc
  LIBS capfit::forward)
target_include_directories(forward_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(forward_tests PRIVATE
                           CAPFIT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

capfit_add_test(capsule_tests LABEL solver
                SOURCES forward/capsule_test.cc forward/capsule_sensitivity_test.cc
                        forward/critical_test.cc
                        forward/solver_failure_test.cc
                LIBS capfit::forward)
target_include_directories(capsule_tests PRIVATE ${PROJECT_SOURCE_DIR})
# The large-deformation, extreme and long-path cases (up to 140 s each in Release).
capfit_add_test(capsule_extremes_tests LABEL slow
                SOURCES forward/capsule_extremes_test.cc forward/critical_extremes_test.cc
                LIBS capfit::forward COST 800)
target_include_directories(capsule_extremes_tests PRIVATE ${PROJECT_SOURCE_DIR})
# Verdicts by every path, typed failures and adaptive resolution (standard-preset parachutes).
capfit_add_test(capsule_verdict_tests LABEL slow
                SOURCES forward/capsule_verdict_test.cc
                LIBS capfit::forward COST 300)
target_include_directories(capsule_verdict_tests PRIVATE ${PROJECT_SOURCE_DIR})
# The neo-Hookean fold at the standard preset (about 6 min): the highest COST, so that it starts
# first.
capfit_add_test(capsule_fold_tests LABEL slow
                SOURCES forward/capsule_fold_test.cc
                LIBS capfit::forward COST 2000)
target_include_directories(capsule_fold_tests PRIVATE ${PROJECT_SOURCE_DIR})

# Writers, the atlas file and its interpolation, and the fit's state files.
capfit_add_test(data_tests LABEL unit
  SOURCES data/atlas_test.cc data/result_io_test.cc data/sweep_io_test.cc data/fit_io_test.cc
          data/fit_report_test.cc data/fit_state_test.cc data/fit_shard_test.cc
          data/atomic_file_test.cc
  LIBS capfit::data)
target_include_directories(data_tests PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(data_tests PRIVATE ${HDF5_LIBRARIES})
# The profile readers, the manifest and a capsule folder's loading.
capfit_add_test(reader_tests LABEL io
  SOURCES data/profile_reader_test.cc data/manifest_test.cc data/measured_capsule_io_test.cc
  LIBS capfit::data)
target_compile_definitions(reader_tests PRIVATE
                           CAPFIT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# capfit extract's kernels on images made in the test with a known truth (OpenCV only).
if(CAPFIT_WITH_OPENCV)
  capfit_add_test(extract_tests LABEL unit SOURCES data/extract_test.cc LIBS capfit::extract)
  target_include_directories(extract_tests PRIVATE ${PROJECT_SOURCE_DIR})
  # End to end from capfit synth's pictures and video (a fast-preset solve each).
  capfit_add_test(extract_synth_tests LABEL solver SOURCES data/extract_synth_test.cc
                  LIBS capfit::extract capfit::image_io capfit::workflows)
  target_include_directories(extract_synth_tests PRIVATE ${PROJECT_SOURCE_DIR})
endif()
# The synthetic capsule image's renderer (no OpenCV); image and video files (OpenCV only).
capfit_add_test(capsule_image_tests LABEL unit SOURCES data/capsule_image_test.cc
                LIBS capfit::data)
if(CAPFIT_WITH_OPENCV)
  capfit_add_test(image_io_tests LABEL io SOURCES data/image_io_test.cc
                  LIBS capfit::image_io capfit::opencv)
  target_include_directories(image_io_tests PRIVATE ${PROJECT_SOURCE_DIR})
endif()
# Synthetic capsule folders, solved at the fast preset.
capfit_add_test(synth_tests LABEL solver SOURCES inverse/synth_test.cc LIBS capfit::workflows)
# The best law's descriptors along eps (inverse/model_curve.h), at the fast preset.
capfit_add_test(model_curve_tests LABEL solver SOURCES inverse/model_curve_test.cc
                LIBS capfit::inverse)
target_include_directories(model_curve_tests PRIVATE ${PROJECT_SOURCE_DIR})
# Dense, noisy full and half outlines (capfit synth --noise isotropic) fitted with their
# generating law at the standard preset: Sk, NH, ES, about 80 s in all.
# The batch fit of capsule folders (capfit fit) and the sweep of a grid (capfit sweep): folders,
# tasks, resume, shards, bad folders, interrupts.
capfit_add_test(fit_batch_tests LABEL solver
                SOURCES inverse/fit_batch_test.cc inverse/sweep_batch_test.cc
                LIBS capfit::workflows)
target_include_directories(fit_batch_tests PRIVATE ${PROJECT_SOURCE_DIR})
capfit_add_test(dense_outline_fit_tests LABEL slow SOURCES inverse/dense_outline_fit_test.cc
                LIBS capfit::workflows COST 300)

# The command-line tests below run capfit, which every tier's build target builds.
foreach(tier IN LISTS CAPFIT_TEST_TIERS)
  capfit_tier_target(${tier} capfit)
endforeach()

# fit and sweep resume from what their output folder holds: the tests that must compute afresh
# start from an empty one.
set(fresh_outputs sweep_smoke fit_smoke fit_time_limit fit_synth_smoke)
list(TRANSFORM fresh_outputs PREPEND ${CMAKE_CURRENT_BINARY_DIR}/)
add_test(NAME capfit_fresh_outputs COMMAND ${CMAKE_COMMAND} -E rm -rf ${fresh_outputs})
set_tests_properties(capfit_fresh_outputs PROPERTIES FIXTURES_SETUP fresh_outputs)
capfit_label_tests(LABELS unit TESTS capfit_fresh_outputs)

# The CLI doubles as a smoke test (its JSON must parse and say "steady").
add_test(NAME capfit_solve_rigid_smoke
         COMMAND capfit solve --law rigid --size 0.5 --preset fast --json)
set_tests_properties(capfit_solve_rigid_smoke PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"status\": \"steady\"")
add_test(NAME capfit_solve_bad_size COMMAND capfit solve --law rigid --size 1.2 --json)
set_tests_properties(capfit_solve_bad_size PROPERTIES WILL_FAIL TRUE)
add_test(NAME capfit_solve_capsule_smoke
         COMMAND capfit solve --law sk --C 1 --alpha 0.025 --size 0.8 --eps 0.02 --preset fast --json)
set_tests_properties(capfit_solve_capsule_smoke PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"status\": \"steady\"")
# A resolution study's overrides reach the solver and the result says which it used.
add_test(NAME capfit_solve_resolution_overrides
         COMMAND capfit solve --law sk --C 1 --alpha 0.025 --size 0.8 --eps 0.02 --preset fast
                 --intervals 40 --wall-h 0.15 --json)
set_tests_properties(capfit_solve_resolution_overrides PROPERTIES
                     PASS_REGULAR_EXPRESSION "\"membrane_intervals\": 40,.*\"wall_h\": 0.15")
add_test(NAME capfit_solve_bad_psi COMMAND capfit solve --law mr --psi 1.5 --size 0.8 --eps 0.1)
set_tests_properties(capfit_solve_bad_psi PROPERTIES WILL_FAIL TRUE)
add_test(NAME capfit_critical_smoke
         COMMAND capfit critical --law sk --alpha 0.025 --size 0.8 --preset fast --json)
set_tests_properties(capfit_critical_smoke PROPERTIES PASS_REGULAR_EXPRESSION "\"eps_c\"")
add_test(NAME capfit_sweep_smoke
         COMMAND capfit sweep --law sk --alpha 0.025 --size 0.8 --eps 0.01,0.02 --preset fast
                 --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_smoke --quiet)
set_tests_properties(capfit_sweep_smoke PROPERTIES FIXTURES_REQUIRED fresh_outputs
                     PASS_REGULAR_EXPRESSION "2 of 2 points steady")
add_test(NAME capfit_sweep_bad_list
         COMMAND capfit sweep --size 0.8 --eps 0.1:0.01:x --out ${CMAKE_CURRENT_BINARY_DIR}/sweep_bad)
set_tests_properties(capfit_sweep_bad_list PROPERTIES WILL_FAIL TRUE)
# An under-resolved shape is reported (exit 3), not printed as steady: the unstressed parachute at
# eps 0.6 is too sharp for the fast preset even refined to N = 48 (the extra preset's N = 96
# resolves it, docs/accuracy.md).
add_test(NAME capfit_solve_under_resolved
         COMMAND capfit solve --law sk --alpha 0 --size 0.8 --eps 0.6 --preset fast)
set_tests_properties(capfit_solve_under_resolved PROPERTIES WILL_FAIL TRUE)
add_test(NAME capfit_solve_unwritable_profile
         COMMAND capfit solve --law sk --alpha 0.025 --size 0.8 --eps 0.02 --preset fast
                 --profile-out /nonexistent-capfit-dir/profile.csv)
set_tests_properties(capfit_solve_unwritable_profile PROPERTIES WILL_FAIL TRUE)
# capfit import checks a capsule folder: the good sample is understood, the bad one refused (exit 6).
add_test(NAME capfit_import_smoke
         COMMAND capfit import ${CMAKE_CURRENT_SOURCE_DIR}/data/capsules/good)
set_tests_properties(capfit_import_smoke PROPERTIES
                     PASS_REGULAR_EXPRESSION "ok: 3 profiles, 3 contours, 21 points")
# capfit synth writes a capsule folder that capfit import accepts.
add_test(NAME capfit_synth_smoke
         COMMAND capfit synth --law sk --alpha 0.03 --size 0.8 --eps 0.02,0.06 --preset fast
                 --sigma 0.005 --out ${CMAKE_CURRENT_BINARY_DIR}/synth_smoke)
set_tests_properties(capfit_synth_smoke PROPERTIES FIXTURES_SETUP synth_folder
                     PASS_REGULAR_EXPRESSION "wrote 2 profiles")
add_test(NAME capfit_synth_import
         COMMAND capfit import ${CMAKE_CURRENT_BINARY_DIR}/synth_smoke)
set_tests_properties(capfit_synth_import PROPERTIES FIXTURES_REQUIRED synth_folder
                     PASS_REGULAR_EXPRESSION "ok: 2 profiles, 2 contours, 596 points")
add_test(NAME capfit_synth_bad_eps
         COMMAND capfit synth --alpha 0.03 --size 0.8 --eps 0.02,x --out ${CMAKE_CURRENT_BINARY_DIR}/synth_bad)
set_tests_properties(capfit_synth_bad_eps PROPERTIES WILL_FAIL TRUE)
# capfit synth --format png|video renders the capsule (docs/formats.md, "Synthetic images");
# without OpenCV it says it needs it (exit 2).
if(CAPFIT_WITH_OPENCV)
  add_test(NAME capfit_synth_png
           COMMAND capfit synth --law sk --alpha 0.03 --size 0.8 --eps 0.04 --preset fast
                   --format png --blur 1.5 --image-noise 0.02 --gradient-x 0.1 --texture 0.05
                   --out ${CMAKE_CURRENT_BINARY_DIR}/synth_png)
  set_tests_properties(capfit_synth_png PROPERTIES
                       PASS_REGULAR_EXPRESSION "wrote 1 images, images.toml and truth.json")
  add_test(NAME capfit_synth_video
           COMMAND capfit synth --law sk --alpha 0.03 --size 0.8 --eps 0.04 --preset fast
                   --format video --frames 3 --out ${CMAKE_CURRENT_BINARY_DIR}/synth_video)
  set_tests_properties(capfit_synth_video PROPERTIES PASS_REGULAR_EXPRESSION "wrote 1 videos")
  capfit_label_tests(LABELS solver TESTS capfit_synth_png capfit_synth_video)
else()
  add_test(NAME capfit_synth_png_needs_opencv
           COMMAND capfit synth --alpha 0.03 --size 0.8 --eps 0.04 --format png
                   --out ${CMAKE_CURRENT_BINARY_DIR}/synth_png)
  set_tests_properties(capfit_synth_png_needs_opencv PROPERTIES
                       PASS_REGULAR_EXPRESSION "needs OpenCV")
  capfit_label_tests(LABELS io TESTS capfit_synth_png_needs_opencv)
endif()
# capfit extract end to end (docs/images.md): a synthetic video's frames to a capsule folder that
# capfit import reads; without OpenCV extract says so (exit 7).
if(CAPFIT_WITH_OPENCV)
  add_test(NAME capfit_extract_synth_video
           COMMAND capfit synth --law sk --alpha 0.03 --size 0.8 --eps 0.04 --preset fast
                   --format video --image-noise 0.02
                   --out ${CMAKE_CURRENT_BINARY_DIR}/extract_video_raw)
  set_tests_properties(capfit_extract_synth_video PROPERTIES FIXTURES_SETUP extract_video_raw)
  add_test(NAME capfit_extract_video
           COMMAND capfit extract ${CMAKE_CURRENT_BINARY_DIR}/extract_video_raw/frame01.avi
                   --eps 0.04 --out ${CMAKE_CURRENT_BINARY_DIR}/extract_video)
  set_tests_properties(capfit_extract_video PROPERTIES FIXTURES_REQUIRED extract_video_raw
                       FIXTURES_SETUP extract_video
                       PASS_REGULAR_EXPRESSION "one steady shape.*wrote 5 profiles")
  add_test(NAME capfit_extract_import
           COMMAND capfit import ${CMAKE_CURRENT_BINARY_DIR}/extract_video)
  set_tests_properties(capfit_extract_import PROPERTIES FIXTURES_REQUIRED extract_video
                       PASS_REGULAR_EXPRESSION "a/R 0\\.(799|800)[0-9] .*ok: 5 profiles")
  capfit_label_tests(LABELS solver
                     TESTS capfit_extract_synth_video capfit_extract_video capfit_extract_import)
else()
  add_test(NAME capfit_extract_needs_opencv
           COMMAND capfit extract frame.png --eps 0.05
                   --out ${CMAKE_CURRENT_BINARY_DIR}/extract_none)
  set_tests_properties(capfit_extract_needs_opencv PROPERTIES PASS_REGULAR_EXPRESSION
                       "capfit was built without OpenCV \\(CAPFIT_WITH_OPENCV\\)")
  capfit_label_tests(LABELS io TESTS capfit_extract_needs_opencv)
endif()
add_test(NAME capfit_import_bad_folder
         COMMAND capfit import ${CMAKE_CURRENT_SOURCE_DIR}/data/capsules/bad)
set_tests_properties(capfit_import_bad_folder PROPERTIES WILL_FAIL TRUE)
capfit_label_tests(LABELS solver smoke
                   TESTS capfit_solve_rigid_smoke capfit_solve_capsule_smoke capfit_critical_smoke
                         capfit_sweep_smoke)
capfit_label_tests(LABELS solver
                   TESTS capfit_solve_under_resolved capfit_synth_smoke
                         capfit_solve_resolution_overrides)
capfit_label_tests(LABELS io
                   TESTS capfit_solve_bad_size capfit_solve_bad_psi capfit_sweep_bad_list
                         capfit_solve_unwritable_profile capfit_import_smoke capfit_synth_import
                         capfit_synth_bad_eps capfit_import_bad_folder)

# The bad-input corpus (tests/data/bad/cases.toml; docs/reliability.md, "Bad input"): every case
# through capfit, its exit code and error message checked, no crash, no hang. The driver needs
# Python 3.11 (tomllib), standard library only.
find_package(Python3 3.11 REQUIRED COMPONENTS Interpreter)
add_test(NAME capfit_bad_input
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_test.py
                 --capfit $<TARGET_FILE:capfit> --work ${CMAKE_CURRENT_BINARY_DIR}/bad_input)
set_tests_properties(capfit_bad_input PROPERTIES TIMEOUT 900)
capfit_label_tests(LABELS io TESTS capfit_bad_input)

capfit_add_test(inverse_tests LABEL unit
  SOURCES inverse/profile_geometry_test.cc inverse/profile_metrics_test.cc
          inverse/fit_minimum_test.cc inverse/population_test.cc
  LIBS capfit::inverse)
target_include_directories(inverse_tests PRIVATE ${PROJECT_SOURCE_DIR})
# Its brute-force point distances are compared with the library's to the last bit: rounded as
# the library's (inverse/CMakeLists.txt), each product once.
set_source_files_properties(inverse/profile_metrics_test.cc PROPERTIES
                            COMPILE_OPTIONS -ffp-contract=off)
# The NLopt backend's handling of NLopt's exceptions, on a quadratic (no forward solve).
capfit_add_test(nlopt_optimize_tests LABEL unit SOURCES inverse/nlopt_optimize_test.cc
                LIBS capfit::inverse Ceres::ceres NLopt::nlopt)
target_include_directories(nlopt_optimize_tests PRIVATE ${PROJECT_SOURCE_DIR})

# Fits of synthetic capsules (Fit.RanksTheGeneratingLawFirst takes about a minute in Release): a
# high COST starts them first.
capfit_add_test(fit_tests LABEL slow SOURCES inverse/fit_test.cc LIBS capfit::inverse capfit::data
                COST 900)
target_include_directories(fit_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fit_tests PRIVATE
                           CAPFIT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/data/examples")
# How a fit fails: injected failures, limits and stops, each in well under a second; where it
# starts; its Jacobian from the sensitivities against differences (about 15 s).
capfit_add_test(fit_failure_tests LABEL solver
                SOURCES inverse/fit_failure_test.cc inverse/fit_start_test.cc
                        inverse/fit_jacobian_test.cc
                        inverse/shape_predictor_test.cc
                LIBS capfit::inverse)
target_include_directories(fit_failure_tests PRIVATE ${PROJECT_SOURCE_DIR})

# capfit fit on a bundled example capsule (one law, fast preset), its rerun resumes (nothing is
# refitted), and a path with no capsule folder is refused.
add_test(NAME capfit_fit_smoke
         COMMAND capfit fit ${PROJECT_SOURCE_DIR}/data/examples/mr_psi0_a083 --laws sk
                 --preset fast --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/fit_smoke)
set_tests_properties(capfit_fit_smoke PROPERTIES FIXTURES_SETUP fit_smoke
                     FIXTURES_REQUIRED fresh_outputs
                     PASS_REGULAR_EXPRESSION "mr_psi0_a083 +sk .*converged")
add_test(NAME capfit_fit_resume
         COMMAND capfit fit ${PROJECT_SOURCE_DIR}/data/examples/mr_psi0_a083 --laws sk
                 --preset fast --out ${CMAKE_CURRENT_BINARY_DIR}/fit_smoke)
set_tests_properties(capfit_fit_resume PROPERTIES FIXTURES_REQUIRED fit_smoke
                     PASS_REGULAR_EXPRESSION "already done")
# A 10 ms wall-time limit per law ends the fit in its first (cold) evaluation: the summary says
# how many evaluations failed and why.
add_test(NAME capfit_fit_time_limit
         COMMAND capfit fit ${PROJECT_SOURCE_DIR}/data/examples/mr_psi0_a083 --laws sk
                 --preset fast --max-seconds 0.01 --quiet
                 --out ${CMAKE_CURRENT_BINARY_DIR}/fit_time_limit)
set_tests_properties(capfit_fit_time_limit PROPERTIES FIXTURES_REQUIRED fresh_outputs
                     PASS_REGULAR_EXPRESSION "sk: 1 of 1 evaluations failed \\(1 time_limit\\)")
add_test(NAME capfit_fit_no_capsule COMMAND capfit fit ${CMAKE_CURRENT_SOURCE_DIR}/forward)
set_tests_properties(capfit_fit_no_capsule PROPERTIES WILL_FAIL TRUE)
# --starts counts the given start: 0 is refused before anything is read.
add_test(NAME capfit_fit_bad_starts
         COMMAND capfit fit ${PROJECT_SOURCE_DIR}/data/examples/sk_c1_a077 --starts 0)
set_tests_properties(capfit_fit_bad_starts PROPERTIES PASS_REGULAR_EXPRESSION "--starts")
# The sanitizer tier's fit, end to end in about five seconds in Release: one law on a synthetic
# capsule with one slug profile (Sk C = 1, alpha 3%, a/R 0.8, eps 0.04: no slug-to-parachute
# transition, so no critical route), fast preset.
add_test(NAME capfit_synth_slug
         COMMAND capfit synth --law sk --alpha 0.03 --size 0.8 --eps 0.04 --preset fast
                 --sigma 0.002 --out ${CMAKE_CURRENT_BINARY_DIR}/synth_slug)
set_tests_properties(capfit_synth_slug PROPERTIES FIXTURES_SETUP synth_slug
                     PASS_REGULAR_EXPRESSION "wrote 1 profile")
add_test(NAME capfit_fit_synth_smoke
         COMMAND capfit fit ${CMAKE_CURRENT_BINARY_DIR}/synth_slug --laws sk --preset fast --quiet
                 --out ${CMAKE_CURRENT_BINARY_DIR}/fit_synth_smoke)
set_tests_properties(capfit_fit_synth_smoke PROPERTIES FIXTURES_REQUIRED "synth_slug;fresh_outputs"
                     PASS_REGULAR_EXPRESSION "synth_slug +sk .*converged")
# The longest test of the sanitizer tier (about a minute there): started first.
set_tests_properties(capfit_synth_slug capfit_fit_synth_smoke PROPERTIES COST 100)
capfit_label_tests(LABELS slow smoke TESTS capfit_fit_synth_smoke)
capfit_label_tests(LABELS solver TESTS capfit_fit_time_limit capfit_synth_slug)
capfit_label_tests(LABELS io TESTS capfit_fit_no_capsule capfit_fit_bad_starts)
capfit_label_tests(LABELS slow TESTS capfit_fit_smoke capfit_fit_resume)

# Interrupted work (docs/reliability.md): capfit fit and capfit sweep killed with SIGKILL part-way
# and rerun (finished items reused, no temporary file left, outputs equal to an uninterrupted
# run's), and stopped by SIGINT or SIGTERM (exit 130, finished items written). Small inputs at the
# fast preset.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  foreach(mode fit-kill sweep-kill fit-sigint sweep-sigint sweep-sigterm sweep-kill-jobs2
               sweep-sigint-jobs2 fit-kill-jobs2 fit-sigint-jobs2)
    add_test(NAME capfit_interrupt_${mode}
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/interrupt_test.py
                     $<TARGET_FILE:capfit> ${CMAKE_CURRENT_BINARY_DIR}/interrupt_${mode} ${mode})
  endforeach()
  # Two laws on two threads, three runs each: 65 s in Release, so started early.
  set_tests_properties(capfit_interrupt_fit-kill-jobs2 capfit_interrupt_fit-sigint-jobs2
                       PROPERTIES COST 500)
  capfit_label_tests(LABELS solver
                     TESTS capfit_interrupt_sweep-kill capfit_interrupt_sweep-sigint
                           capfit_interrupt_sweep-sigterm capfit_interrupt_fit-sigint)
  capfit_label_tests(LABELS slow
                     TESTS capfit_interrupt_fit-kill capfit_interrupt_fit-kill-jobs2
                           capfit_interrupt_fit-sigint-jobs2 capfit_interrupt_sweep-kill-jobs2
                           capfit_interrupt_sweep-sigint-jobs2)
  # Shape atlases (docs/atlas.md): built in 2 shards and merged; capfit fit --atlas agrees with
  # the exact fit, and outside the atlas says so and solves exactly.
  add_test(NAME capfit_atlas
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/atlas_test.py
                   $<TARGET_FILE:capfit> ${CMAKE_CURRENT_BINARY_DIR}/atlas)
  # Under the sanitizers (scripts/sanitize.sh --all) it runs about ten times slower than in
  # Release; a high COST starts it first, so that it does not run alone at the end.
  set_tests_properties(capfit_atlas PROPERTIES TIMEOUT 1500 COST 1000)
  capfit_label_tests(LABELS slow TESTS capfit_atlas)
  # report.html in headless Chromium (docs/testing.md, "The report in a browser"): a fitted
  # synthetic capsule's report parses into the overview and the capsule sections; about 7 s.
  # Skipped (exit 77) where Chromium is not installed (scripts/install-deps.sh browser).
  add_test(NAME capfit_report_browser
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/report_browser_test.py
                   $<TARGET_FILE:capfit> ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
  set_tests_properties(capfit_report_browser PROPERTIES SKIP_RETURN_CODE 77)
  capfit_label_tests(LABELS solver TESTS capfit_report_browser)
  # Sharded sweeps (docs/scaling.md): 4 shards merged, and --jobs 2, equal the whole sweep; bad
  # shard sets are refused.
  add_test(NAME capfit_sweep_shards
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/shard_test.py
                   $<TARGET_FILE:capfit> ${CMAKE_CURRENT_BINARY_DIR}/sweep_shards)
  capfit_label_tests(LABELS io TESTS capfit_sweep_shards)
  # Sharded fits (docs/scaling.md): 4 shards merged equal the whole fit; bad shard sets are
  # refused.
  add_test(NAME capfit_fit_shards
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/fit_shard_test.py
                   $<TARGET_FILE:capfit> ${CMAKE_CURRENT_BINARY_DIR}/fit_shards)
  capfit_label_tests(LABELS solver TESTS capfit_fit_shards)
  # From a video to the fit (issue 24, docs/images.md): an Sk and an ES capsule's synthetic
  # videos at three flow rates, extracted, gathered into one folder and fitted (sk,es, fast)
  # recover alpha within 0.5 pp, G_s within 5% and the generating law first; a few minutes.
  if(CAPFIT_WITH_OPENCV)
    add_test(NAME capfit_extract_fit
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli/extract_fit_test.py
                     $<TARGET_FILE:capfit> ${CMAKE_CURRENT_BINARY_DIR}/extract_fit)
    set_tests_properties(capfit_extract_fit PROPERTIES TIMEOUT 1200 COST 500)
    capfit_label_tests(LABELS slow TESTS capfit_extract_fit)
  endif()
endif()

capfit_check_test_labels()
