include(GoogleTest)

# Eigen-only tests: the kernels with their normal flags.
add_executable(test_model model/test_lwr_parameters.cpp model/test_dynamics_identities.cpp
  model/test_all_terms.cpp)
target_link_libraries(test_model PRIVATE lwr_model yaml-cpp GTest::gtest_main lwr_warnings)
target_include_directories(test_model PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_model DISCOVERY_TIMEOUT 60)

# Against Simbody (-UNDEBUG via lwr_plant -> lwr_simbody).
add_executable(test_simbody_agreement model/test_simbody_agreement.cpp)
target_link_libraries(test_simbody_agreement PRIVATE lwr_plant GTest::gtest_main lwr_warnings)
target_include_directories(test_simbody_agreement PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_simbody_agreement DISCOVERY_TIMEOUT 60)

# Layering: strategies/ sees only what a real controller sees (design.md sec. 2).
add_test(NAME layering.strategies_do_not_include_simbody_or_contact
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.sh ${PROJECT_SOURCE_DIR})

# The command-line program lwr-dynamics.
add_test(NAME apps.lwr_dynamics
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/test_lwr_dynamics.py $<TARGET_FILE:lwr-dynamics>)

# Benchmarks (Google Benchmark): not tests, run by scripts/bench.sh.
find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)
add_executable(lwr-bench-dynamics bench/bench_dynamics.cpp bench/kdl_chain.cpp)
target_link_libraries(lwr-bench-dynamics PRIVATE lwr_model lwr_strategies benchmark::benchmark ${orocos_kdl_LIBRARIES} lwr_warnings)
target_include_directories(lwr-bench-dynamics PRIVATE ${PROJECT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS})
add_executable(lwr-bench-simbody bench/bench_simbody.cpp)
target_link_libraries(lwr-bench-simbody PRIVATE lwr_simulator benchmark::benchmark lwr_warnings)
target_include_directories(lwr-bench-simbody PRIVATE ${PROJECT_SOURCE_DIR})

# experiments/
add_executable(test_trajectory experiments/test_trajectory.cpp)
target_link_libraries(test_trajectory PRIVATE lwr_trajectory GTest::gtest_main lwr_warnings)
target_include_directories(test_trajectory PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_trajectory DISCOVERY_TIMEOUT 60)

add_executable(test_hdf5_writer experiments/test_hdf5_writer.cpp)
target_link_libraries(test_hdf5_writer PRIVATE lwr_hdf5 GTest::gtest_main lwr_warnings)
target_include_directories(test_hdf5_writer PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_hdf5_writer DISCOVERY_TIMEOUT 60)

add_executable(test_options experiments/test_options.cpp)
target_link_libraries(test_options PRIVATE lwr_options GTest::gtest_main lwr_warnings)
target_include_directories(test_options PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_options DISCOVERY_TIMEOUT 60)

# analysis/
add_executable(test_metrics analysis/test_metrics.cpp)
target_link_libraries(test_metrics PRIVATE lwr_metrics GTest::gtest_main lwr_warnings)
target_include_directories(test_metrics PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_metrics DISCOVERY_TIMEOUT 60)

# contact/
add_executable(test_contact contact/test_sphere_capsule.cpp)
target_link_libraries(test_contact PRIVATE lwr_contact GTest::gtest_main lwr_warnings)
target_include_directories(test_contact PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_contact DISCOVERY_TIMEOUT 60)

add_executable(test_simulator experiments/test_simulator.cpp)
target_link_libraries(test_simulator PRIVATE lwr_simulator GTest::gtest_main lwr_warnings)
target_include_directories(test_simulator PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_simulator DISCOVERY_TIMEOUT 120)

# lwr-sim: exit codes, no half-written file, the HDF5 file it writes.
add_test(NAME apps.lwr_sim
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/test_lwr_sim.py $<TARGET_FILE:lwr-sim>)

# strategies/
add_executable(test_collision_monitor strategies/test_collision_monitor.cpp)
target_link_libraries(test_collision_monitor PRIVATE lwr_strategies GTest::gtest_main lwr_warnings)
target_include_directories(test_collision_monitor PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_collision_monitor DISCOVERY_TIMEOUT 60)

add_executable(test_observer experiments/test_observer.cpp)
target_link_libraries(test_observer PRIVATE lwr_simulator GTest::gtest_main lwr_warnings)
target_include_directories(test_observer PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_observer DISCOVERY_TIMEOUT 120)
add_executable(test_strategies_simbody strategies/test_strategies_simbody.cpp)
target_link_libraries(test_strategies_simbody PRIVATE lwr_strategies lwr_plant GTest::gtest_main lwr_warnings)
target_include_directories(test_strategies_simbody PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_strategies_simbody DISCOVERY_TIMEOUT 60)
add_test(NAME apps.lwr_report
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/test_lwr_report.py $<TARGET_FILE:lwr-sim>
                 ${CMAKE_BINARY_DIR}/bin/lwr-report)

add_executable(test_paper_tests experiments/test_paper_tests.cpp)
target_link_libraries(test_paper_tests PRIVATE lwr_runner GTest::gtest_main lwr_warnings)
target_include_directories(test_paper_tests PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_paper_tests DISCOVERY_TIMEOUT 120)

# lwr-batch: grid expansion (GoogleTest) and the program end to end (h5py).
add_executable(test_grid batch/test_grid.cpp)
target_link_libraries(test_grid PRIVATE lwr_batch GTest::gtest_main lwr_warnings)
target_include_directories(test_grid PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_grid DISCOVERY_TIMEOUT 60)
add_test(NAME apps.lwr_batch
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apps/test_lwr_batch.py $<TARGET_FILE:lwr-batch>)
