# Controller-side rigid-body algorithms (Eigen only): normal Release flags,
# never Simbody. One algorithm per source file.
add_library(lwr_model
  lwr_parameters.cpp model_file_checks.cpp sha256.cpp rigid_body_model.cpp kinematics.cpp jacobian.cpp
  rnea.cpp crba.cpp gravity.cpp coriolis.cpp task_pose.cpp all_terms.cpp spike_filter.cpp urdf_chain.cpp urdf_robot.cpp
  iso15066_regions.cpp)
target_include_directories(lwr_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lwr_model PUBLIC Eigen3::Eigen lwr_sections PRIVATE yaml-cpp urdfdom::urdfdom_model tinyxml2::tinyxml2 lwr_warnings)
target_compile_definitions(lwr_model PRIVATE LWR_DEFAULT_MODEL_FILE="${LWR_DEFAULT_MODEL_FILE}"
                                            LWR_ROBOTS_DIR="${LWR_ROBOTS_DIR}")
set_target_properties(lwr_model PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The Simbody plant (compiled with -UNDEBUG through lwr_simbody).
add_library(lwr_plant simbody_plant.cpp joint_stops.cpp)
target_link_libraries(lwr_plant PUBLIC lwr_model lwr_simbody PRIVATE lwr_warnings)
