include(GoogleTest)

# One GoogleTest executable: lwr_gtest(NAME SOURCES... LIBS libs...).
function(lwr_gtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main lwr_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120)
endfunction()

# One end-to-end test of a program, in Python with h5py: lwr_pytest(NAME SCRIPT ARGS...).
function(lwr_pytest name script)
  add_test(NAME ${name} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
endfunction()

# model/: Eigen-only kernels with their normal flags, and against Simbody
# (-UNDEBUG via lwr_plant -> lwr_simbody).
lwr_gtest(test_model SOURCES model/test_lwr_parameters.cpp model/test_model_file_checks.cpp model/test_dynamics_identities.cpp model/test_all_terms.cpp
          LIBS lwr_model yaml-cpp)
lwr_gtest(test_sha256 SOURCES model/test_sha256.cpp LIBS lwr_model)
lwr_gtest(test_spike_filter SOURCES model/test_spike_filter.cpp LIBS lwr_model)
lwr_gtest(test_simbody_agreement SOURCES model/test_simbody_agreement.cpp model/test_joint_stops.cpp LIBS lwr_plant)
lwr_gtest(test_urdf SOURCES model/test_urdf_lwr4.cpp model/test_urdf_loader.cpp model/test_urdf_bad_input.cpp LIBS lwr_plant)

# Orocos KDL and kdl_parser (Debian's liborocos-kdl-dev, libkdl-parser-dev; scripts/setup.sh): an
# independent peer of the kernels, built from the same URDF. kdl_parser's CMake config drags in ROS's
# rosconsole/urdf/pluginlib configs (broken without ament), so its library and header are found directly.
find_package(orocos_kdl REQUIRED)
find_library(LWR_KDL_PARSER_LIBRARY kdl_parser REQUIRED)
find_path(LWR_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp REQUIRED)
add_library(lwr_kdl INTERFACE)
target_link_libraries(lwr_kdl INTERFACE ${LWR_KDL_PARSER_LIBRARY} ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
target_include_directories(lwr_kdl INTERFACE ${LWR_KDL_PARSER_INCLUDE_DIR} ${orocos_kdl_INCLUDE_DIRS})
# Every robot of model/robots/ against KDL (and the Simbody plant) from the same URDF.
lwr_gtest(test_kdl_robots SOURCES model/test_kdl_robots.cpp kdl_chain.cpp LIBS lwr_plant lwr_kdl yaml-cpp)

# model/robots/: the iiwa14 and panda data against their sources (limits, datasheet mass, the
# manufacturers' kinematics) and physical consistency; --self-test plants errors it must find.
add_test(NAME model.robot_data
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/model/check_robot_data.py ${PROJECT_SOURCE_DIR}/model/robots iiwa14 panda)
add_test(NAME model.robot_data_self_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/model/check_robot_data.py ${PROJECT_SOURCE_DIR}/model/robots --self-test iiwa14 panda)

# contact/, strategies/, analysis/
lwr_gtest(test_contact SOURCES contact/test_sphere_capsule.cpp contact/test_obstacle_shapes.cpp contact/test_obstacle_motion.cpp
          contact/test_adjacent_links.cpp
          LIBS lwr_contact)
lwr_gtest(test_collision_monitor SOURCES strategies/test_collision_monitor.cpp strategies/test_threshold_calibration.cpp
          LIBS lwr_strategies)
lwr_gtest(test_strategies_simbody SOURCES strategies/test_strategies_simbody.cpp LIBS lwr_strategies lwr_plant)
lwr_gtest(test_tick_allocations SOURCES strategies/test_tick_allocations.cpp LIBS lwr_strategies)
lwr_gtest(test_collision_pipeline SOURCES strategies/test_collision_pipeline.cpp strategies/test_contact_classifier.cpp
          LIBS lwr_strategies)
lwr_gtest(test_metrics SOURCES analysis/test_metrics.cpp analysis/test_contact_episodes.cpp analysis/test_geodesic_angle.cpp
          analysis/test_run_warnings.cpp analysis/test_pipeline_metrics.cpp analysis/test_iso15066_verdict.cpp
          LIBS lwr_metrics)

# experiments/
lwr_gtest(test_trajectory SOURCES experiments/sim/test_trajectory.cpp experiments/sim/test_waypoint_path.cpp LIBS lwr_trajectory)
lwr_gtest(test_hdf5_writer SOURCES experiments/io/test_hdf5_writer.cpp experiments/io/test_hdf5_record.cpp
          experiments/io/test_model_files_io.cpp experiments/io/test_run_journal.cpp experiments/io/test_write_failures.cpp LIBS lwr_hdf5 lwr_model)
lwr_gtest(test_options SOURCES experiments/scenario/test_options.cpp experiments/scenario/test_option_sections.cpp
          experiments/scenario/test_ini_paths.cpp experiments/scenario/test_scenario_warnings.cpp
          experiments/scenario/test_robot_options.cpp
          LIBS lwr_options)
# One executable per library under test (fewer links): the simulator, and the runner.
lwr_gtest(test_simulator SOURCES experiments/sim/test_simulator.cpp experiments/sim/test_observer.cpp
          experiments/sim/test_cvode_integrator.cpp experiments/sim/test_link_pose.cpp LIBS lwr_simulator)
lwr_gtest(test_plant_events SOURCES experiments/sim/test_impact_closed_form.cpp experiments/sim/test_joint_stops_run.cpp
          contact/test_contact_rates.cpp contact/test_body_region.cpp
          LIBS lwr_simulator)
lwr_gtest(test_runner SOURCES experiments/sim/test_paper_tests.cpp experiments/sim/test_model_error.cpp
          experiments/sim/test_dynamic_thresholds.cpp experiments/sim/test_threshold_calibration_run.cpp
          experiments/sim/test_sensors.cpp experiments/sim/test_saturation.cpp experiments/sim/test_start_checks.cpp
          experiments/sim/test_bounded_work.cpp
          LIBS lwr_runner)
lwr_gtest(test_obstacle_examples SOURCES experiments/sim/test_obstacle_examples.cpp
          experiments/sim/test_hand_region_example.cpp experiments/sim/test_contact_classes.cpp LIBS lwr_runner)
target_compile_definitions(test_obstacle_examples PRIVATE LWR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lwr_gtest(test_paths SOURCES experiments/sim/test_paths_run.cpp LIBS lwr_runner)
target_compile_definitions(test_paths PRIVATE LWR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
lwr_gtest(test_scenes SOURCES experiments/sim/test_scene_placement.cpp experiments/sim/test_scene_generator.cpp
          LIBS lwr_scenes)
lwr_gtest(test_app_main SOURCES apps/test_app_main.cpp LIBS lwr_options lwr_model)
lwr_gtest(test_grid SOURCES experiments/batch/test_grid.cpp experiments/batch/test_grid_streaming.cpp LIBS lwr_batch)
lwr_gtest(test_claims_analysis SOURCES analysis/test_claims_analysis.cpp LIBS lwr_claims)
target_compile_definitions(test_grid PRIVATE LWR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The readers of user input against thousands of seeded mutations of the shipped files
# (tests/experiments/test_fuzz_readers.cpp); a hang is this timeout.
add_executable(test_fuzz_readers experiments/test_fuzz_readers.cpp)
target_link_libraries(test_fuzz_readers PRIVATE lwr_batch GTest::gtest_main lwr_warnings)
target_include_directories(test_fuzz_readers PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_fuzz_readers PRIVATE LWR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_fuzz_readers DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 120)

# Layering (tests/check_layering.py): strategies/ sees only what a real controller sees, no
# Simbody and no contact/, not even through a header; and the whole include graph of the layers.
add_test(NAME layering.strategies_do_not_include_simbody_or_contact
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${PROJECT_SOURCE_DIR} --rules controller)
add_test(NAME layering.include_graph
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${PROJECT_SOURCE_DIR})
# Size limits (tests/check_sizes.py): files <= 450 lines, functions <= 80.
add_test(NAME sizes.files_and_functions
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_sizes.py ${PROJECT_SOURCE_DIR})
# scripts/compare_h5.py, the comparison of scripts/compare_with_commit.sh, on synthetic files.
lwr_pytest(scripts.compare_h5 scripts/test_compare_h5.py ${PROJECT_SOURCE_DIR}/scripts/compare_h5.py)
# The two checks above find what they must find, on synthetic trees.
lwr_pytest(scripts.checks scripts/test_checks.py ${CMAKE_CURRENT_SOURCE_DIR})

# The programs end to end: exit codes, no half-written file, what they write.
lwr_pytest(apps.lwr_dynamics apps/test_lwr_dynamics.py $<TARGET_FILE:lwr-dynamics>)
lwr_pytest(apps.lwr_sim apps/test_lwr_sim.py $<TARGET_FILE:lwr-sim>)
lwr_pytest(apps.lwr_scene_search apps/test_lwr_scene_search.py $<TARGET_FILE:lwr-scene-search> $<TARGET_FILE:lwr-sim>)
lwr_pytest(apps.lwr_sim_from apps/test_lwr_sim_from.py $<TARGET_FILE:lwr-sim> $<TARGET_FILE:lwr-batch>)
lwr_pytest(apps.robot_option apps/test_robot_option.py $<TARGET_FILE:lwr-sim> $<TARGET_FILE:lwr-dynamics>
           ${PROJECT_SOURCE_DIR}/model/robots ${CMAKE_BINARY_DIR}/bin/lwr-report)
lwr_pytest(apps.robot_defaults apps/test_robot_defaults.py $<TARGET_FILE:lwr-sim> $<TARGET_FILE:lwr-batch>
           ${PROJECT_SOURCE_DIR}/model/robots ${PROJECT_SOURCE_DIR}/docs/options.md)
# model/robots/lwr4 is the output of its generator from the YAML model file (docs/model.md).
add_test(NAME scripts.make_lwr4_urdf COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/make_lwr4_urdf.py --check)
lwr_pytest(apps.lwr_report apps/test_lwr_report.py $<TARGET_FILE:lwr-sim> ${CMAKE_BINARY_DIR}/bin/lwr-report)
lwr_pytest(apps.lwr_report_batch apps/test_lwr_report_batch.py $<TARGET_FILE:lwr-batch> ${CMAKE_BINARY_DIR}/bin/lwr-report)
# The observer-accuracy, joint-limit and torque-limit figures, recomputed independently.
lwr_pytest(apps.lwr_report_figures apps/test_lwr_report_figures.py $<TARGET_FILE:lwr-sim> ${CMAKE_BINARY_DIR}/bin/lwr-report
           ${PROJECT_SOURCE_DIR})
# The sweep line plots, batch run titles and the Pareto front over controller settings.
lwr_pytest(apps.lwr_report_sweeps apps/test_lwr_report_sweeps.py $<TARGET_FILE:lwr-batch> ${CMAKE_BINARY_DIR}/bin/lwr-report
           ${PROJECT_SOURCE_DIR})
lwr_pytest(apps.lwr_report_integrators apps/test_lwr_report_integrators.py $<TARGET_FILE:lwr-batch> ${CMAKE_BINARY_DIR}/bin/lwr-report)
# lwr-report --animate: frame count and size of the MP4 and GIF, the force arrow at the peak, the same bytes twice.
lwr_pytest(apps.lwr_report_animate apps/test_lwr_report_animate.py $<TARGET_FILE:lwr-sim> ${CMAKE_BINARY_DIR}/bin/lwr-report)
# lwr-report --viewer in headless Chromium (software WebGL): drawn without errors in every layout, the
# flange from link_pose projected with the page's camera on the arm's pixels, the arrow.
lwr_pytest(apps.lwr_report_viewer apps/test_lwr_report_viewer.py $<TARGET_FILE:lwr-sim> ${CMAKE_BINARY_DIR}/bin/lwr-report
           ${PROJECT_SOURCE_DIR})
# The obstacles of the shipped examples (box, spheres, a moving one) in the viewer and the animation.
lwr_pytest(apps.lwr_report_obstacles apps/test_lwr_report_obstacles.py $<TARGET_FILE:lwr-sim>
           ${CMAKE_BINARY_DIR}/bin/lwr-report ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.lwr_report_animate apps.lwr_report_viewer apps.lwr_report_obstacles PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 600)
# The report's file contract (what a batch varies, mode names) on synthetic files, and old files refused.
lwr_pytest(apps.lwr_report_io apps/test_lwr_report_io.py ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/bin/lwr-report)
# Reading the files without this program: docs/schema.md names everything written; the readers.
lwr_pytest(apps.schema_doc apps/test_schema_doc.py $<TARGET_FILE:lwr-sim> $<TARGET_FILE:lwr-batch> ${PROJECT_SOURCE_DIR})
lwr_pytest(apps.read_results apps/test_read_results.py $<TARGET_FILE:lwr-sim> $<TARGET_FILE:lwr-batch> ${PROJECT_SOURCE_DIR})
lwr_pytest(apps.read_results_m apps/test_read_results_m.py $<TARGET_FILE:lwr-sim> ${PROJECT_SOURCE_DIR})
set_tests_properties(apps.read_results_m PROPERTIES SKIP_RETURN_CODE 77)  # without Octave
lwr_pytest(apps.lwr_batch apps/test_lwr_batch.py $<TARGET_FILE:lwr-batch>)
# Bad input that used to get through: exit 2 naming the option or file, before any run, no file written.
lwr_pytest(apps.bad_input apps/test_bad_input.py $<TARGET_FILE:lwr-sim> $<TARGET_FILE:lwr-batch>
           ${PROJECT_SOURCE_DIR}/model/lwr4_params.yaml ${CMAKE_BINARY_DIR}/bin/lwr-report)
# A full disk (small tmpfs mounts, root only: exit 77, skipped, otherwise): exit 1 naming the file
# and the reason, never a signal, nothing left behind (lwr-sim, lwr-batch merge, lwr-report).
lwr_pytest(apps.full_disk apps/test_full_disk.py $<TARGET_FILE:lwr-sim> $<TARGET_FILE:lwr-batch>
           ${CMAKE_BINARY_DIR}/bin/lwr-report)
set_tests_properties(apps.full_disk PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# The example files of experiments/examples/ run, and the README shows them as they are.
lwr_pytest(apps.examples apps/test_examples.py $<TARGET_FILE:lwr-sim> $<TARGET_FILE:lwr-batch> ${PROJECT_SOURCE_DIR})
# Several obstacles: the examples, bad obstacle parameters (exit 2 naming them), grids over [obstacle.2].
lwr_pytest(apps.obstacle_options apps/test_obstacle_options.py $<TARGET_FILE:lwr-sim> $<TARGET_FILE:lwr-batch>
           ${CMAKE_BINARY_DIR}/bin/lwr-report ${PROJECT_SOURCE_DIR})
# Paths through waypoints: the example, lwr-report's scene of it, bad paths (exit 2 naming them), a grid over [waypoint.2].
lwr_pytest(apps.paths apps/test_paths.py $<TARGET_FILE:lwr-sim> $<TARGET_FILE:lwr-batch>
           ${CMAKE_BINARY_DIR}/bin/lwr-report ${PROJECT_SOURCE_DIR})
# A body region: the hand_region example, its ISO/TS 15066 verdict, bad region options (exit 2 naming them).
lwr_pytest(apps.body_region_options apps/test_body_region_options.py $<TARGET_FILE:lwr-sim>
           ${CMAKE_BINARY_DIR}/bin/lwr-report ${PROJECT_SOURCE_DIR})
# Runs and grids that ask for unbounded work: refused before they start, or ended by the step budget.
lwr_pytest(apps.bounded_work apps/test_bounded_work.py $<TARGET_FILE:lwr-sim> $<TARGET_FILE:lwr-batch>)
lwr_pytest(apps.lwr_batch_shards apps/test_lwr_batch_shards.py $<TARGET_FILE:lwr-batch>)
# lwr-batch --study claims --quick: --jobs 1 = 2, /study/claims recomputed from /summary by numpy, the figures.
lwr_pytest(apps.claims_study apps/test_claims_study.py $<TARGET_FILE:lwr-batch> $<TARGET_FILE:lwr-scene-search>
           ${CMAKE_BINARY_DIR}/bin/lwr-report ${PROJECT_SOURCE_DIR})
# lwr-batch --study pipeline --quick: --jobs 1 = 2, /study/pipeline recomputed from /summary by numpy, the figures.
lwr_pytest(apps.pipeline_study apps/test_pipeline_study.py $<TARGET_FILE:lwr-batch> ${CMAKE_BINARY_DIR}/bin/lwr-report
           ${PROJECT_SOURCE_DIR})
# lwr-batch on a full disk (a small tmpfs): exit 1 with the file and the reason, no output, --resume
# finishes once there is space. Exit 77, reported as skipped with the reason, without root.
lwr_pytest(apps.lwr_batch_full_disk apps/test_lwr_batch_full_disk.py $<TARGET_FILE:lwr-batch>)
set_tests_properties(apps.lwr_batch_full_disk PROPERTIES SKIP_RETURN_CODE 77)
# A real single-node Slurm cluster runs a sharded study (sbatch --array): exit 77,
# reported as skipped with the reason, without slurm-wlm/munge, root or a daemon.
lwr_pytest(apps.slurm apps/test_slurm.py $<TARGET_FILE:lwr-batch> ${PROJECT_SOURCE_DIR}/scripts/slurm_array.sh)
set_tests_properties(apps.slurm PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# Benchmarks (Google Benchmark): not tests, run by scripts/bench.sh. Off for a plain configure;
# scripts/test.sh and scripts/bench.sh turn them on (so CI builds them).
option(LWR_BUILD_BENCHMARKS "Build lwr-bench-dynamics and lwr-bench-simbody (needs Google Benchmark)" OFF)
if(LWR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(lwr-bench-dynamics bench/bench_dynamics.cpp bench/bench_kdl.cpp kdl_chain.cpp)
  target_link_libraries(lwr-bench-dynamics PRIVATE lwr_model lwr_strategies benchmark::benchmark lwr_kdl yaml-cpp
                        lwr_warnings)
  target_include_directories(lwr-bench-dynamics PRIVATE ${PROJECT_SOURCE_DIR})
  add_executable(lwr-bench-simbody bench/bench_simbody.cpp)
  target_link_libraries(lwr-bench-simbody PRIVATE lwr_runner benchmark::benchmark lwr_warnings)
  target_include_directories(lwr-bench-simbody PRIVATE ${PROJECT_SOURCE_DIR})
endif()

# The Python module lwrcollision (python/, docs/python.md): one pytest file per CTest test,
# imported from the build tree. Not under LWR_SANITIZE: /usr/bin/python3 is not built with
# the sanitizers, and a sanitized extension module would need their runtime preloaded.
if(NOT LWR_SANITIZE)
  foreach(name scenario run_save_read model strategy example batch)
    add_test(NAME python.${name}
             COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${name}.py)
    set_tests_properties(python.${name} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;LWR_SIM=$<TARGET_FILE:lwr-sim>;LWR_DYNAMICS=$<TARGET_FILE:lwr-dynamics>;LWR_BATCH=$<TARGET_FILE:lwr-batch>;LWR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endforeach()
endif()
