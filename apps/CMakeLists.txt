# Thin command-line programs (Boost.Program_options) over the libraries.
add_executable(lwr-dynamics lwr_dynamics.cpp)
target_link_libraries(lwr-dynamics PRIVATE lwr_model lwr_version Boost::program_options lwr_warnings)
add_executable(lwr-sim lwr_sim.cpp)
target_link_libraries(lwr-sim PRIVATE lwr_runner lwr_stored_run lwr_hdf5 lwr_version Boost::program_options lwr_warnings)
add_executable(lwr-scene-search lwr_scene_search.cpp scene_search_trends.cpp)
target_link_libraries(lwr-scene-search PRIVATE lwr_scenes Boost::program_options lwr_warnings)
add_executable(lwr-batch lwr_batch.cpp)
target_link_libraries(lwr-batch PRIVATE lwr_batch lwr_claims lwr_pipeline_study lwr_version Boost::program_options lwr_warnings)
