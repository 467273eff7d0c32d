# The controller side: sees only measured q, q̇, its own torque and its own
# Eigen model (never Simbody, never contact/; tests/check_layering.py).
add_library(lwr_strategies cartesian_controller.cpp null_space.cpp momentum_observer.cpp collision_monitor.cpp
            threshold_calibration.cpp contact_fit.cpp contact_classifier.cpp collision_pipeline.cpp
            strategy.cpp)
target_include_directories(lwr_strategies PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lwr_strategies PUBLIC lwr_model PRIVATE lwr_warnings)
