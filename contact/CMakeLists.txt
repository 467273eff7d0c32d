# Hunt-Crossley contact between the obstacle sphere and the link capsules.
add_library(lwr_contact sphere_capsule.cpp obstacle_shapes.cpp obstacle_motion.cpp obstacle_contact.cpp obstacle_rates.cpp obstacle_regions.cpp)
target_include_directories(lwr_contact PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lwr_contact PUBLIC lwr_plant PRIVATE lwr_warnings)
