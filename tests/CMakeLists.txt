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
target_link_libraries(lwr-bench-dynamics PRIVATE lwr_model benchmark::benchmark ${orocos_kdl_LIBRARIES} lwr_warnings)
target_include_directories(lwr-bench-dynamics PRIVATE ${PROJECT_SOURCE_DIR} ${orocos_kdl_INCLUDE_DIRS})
add_executable(lwr-bench-simbody bench/bench_simbody.cpp)
target_link_libraries(lwr-bench-simbody PRIVATE lwr_plant benchmark::benchmark lwr_warnings)
target_include_directories(lwr-bench-simbody PRIVATE ${PROJECT_SOURCE_DIR})
