# Metrics over an in-memory run result (pure: no Simbody, no HDF5).
add_library(lwr_metrics metrics.cpp pipeline_metrics.cpp contact_episodes.cpp run_warnings.cpp iso15066_verdict.cpp)
target_include_directories(lwr_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lwr_metrics PUBLIC Eigen3::Eigen lwr_sections lwr_model PRIVATE lwr_warnings)  # lwr_model: the spike filter

# lwr-report: a thin wrapper around the Python (matplotlib, h5py) report.
configure_file(report/lwr-report.in ${CMAKE_BINARY_DIR}/bin/lwr-report @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
