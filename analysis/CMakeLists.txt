# Metrics over an in-memory run result (pure: no Simbody, no HDF5).
add_library(lwr_metrics metrics.cpp)
target_include_directories(lwr_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lwr_metrics PUBLIC Eigen3::Eigen PRIVATE lwr_warnings)
