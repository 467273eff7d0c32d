# Scenario, trajectory, options (docs/options.md), simulator, HDF5 writer.
find_package(HDF5 REQUIRED COMPONENTS C CXX)

# Reference trajectory (Eigen only).
add_library(lwr_trajectory sim/trajectory.cpp)
target_include_directories(lwr_trajectory PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lwr_trajectory PUBLIC Eigen3::Eigen PRIVATE lwr_warnings)

# HDF5 output of run results (design.md sec. 7).
add_library(lwr_hdf5 io/hdf5_writer.cpp io/hdf5_assemble.cpp io/hdf5_file_parts.cpp io/hdf5_objects.cpp
            io/atomic_file.cpp ${PROJECT_SOURCE_DIR}/analysis/hdf5_reader.cpp)
target_include_directories(lwr_hdf5 PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lwr_hdf5 PUBLIC Eigen3::Eigen hdf5::hdf5 hdf5::hdf5_cpp lwr_version PRIVATE lwr_warnings)

# Scenario options: docs/options.md is the single table (name, unit, default,
# range) that drives the CLI, the INI files and the HDF5 attribute names.
set(LWR_OPTIONS_TABLE ${CMAKE_CURRENT_BINARY_DIR}/generated/options_table.inc)
add_custom_command(
  OUTPUT ${LWR_OPTIONS_TABLE}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/cmake/gen_options.py
          ${PROJECT_SOURCE_DIR}/docs/options.md ${LWR_OPTIONS_TABLE}
  DEPENDS ${PROJECT_SOURCE_DIR}/docs/options.md ${PROJECT_SOURCE_DIR}/cmake/gen_options.py
  COMMENT "Generating the option table from docs/options.md"
  VERBATIM)
add_library(lwr_options scenario/options.cpp scenario/ini.cpp ${LWR_OPTIONS_TABLE})
target_include_directories(lwr_options PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(lwr_options PUBLIC Eigen3::Eigen Boost::program_options PRIVATE lwr_warnings)

# SUNDIALS 6 CVODE (issue 10). Build-notes item 2: Simbody's libSimTKmath
# exports ~100 symbols of its bundled SUNDIALS 2.3, so SUNDIALS is linked
# statically and its archive symbols are kept out of every binary's dynamic
# symbol table (--exclude-libs,ALL, passed on to whatever links this), and no
# other file includes a SUNDIALS header.
find_package(SUNDIALS 6 REQUIRED CONFIG COMPONENTS cvode)
add_library(lwr_cvode sim/cvode_solver.cpp)
target_include_directories(lwr_cvode PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lwr_cvode PRIVATE SUNDIALS::cvode_static lwr_warnings)
target_link_options(lwr_cvode INTERFACE "LINKER:--exclude-libs,ALL")

# One run: Simbody plant + contact + events + digital controller.
add_library(lwr_simulator sim/simulator.cpp sim/recorder.cpp sim/inverse_kinematics.cpp sim/sensors.cpp)
target_include_directories(lwr_simulator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lwr_simulator PUBLIC lwr_cvode lwr_contact lwr_strategies lwr_trajectory PRIVATE lwr_warnings)

# A scenario end to end (simulate + attributes + metrics) and the paper's tests.
add_library(lwr_runner sim/runner.cpp)
target_include_directories(lwr_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lwr_runner PUBLIC lwr_simulator lwr_options lwr_metrics PRIVATE lwr_warnings)

# Parameter grids and the batch runner behind lwr-batch (design.md sec. 8).
# The built-in studies are the grid files of studies/, embedded byte for byte
# (cmake/embed_studies.cmake). Add a study: its file here and its name below.
set(LWR_STUDIES thresholds rotor detection integrators)
set(LWR_STUDY_FILES "")
string(REPLACE ";" "," LWR_STUDY_LIST "${LWR_STUDIES}")
foreach(name IN LISTS LWR_STUDIES)
  list(APPEND LWR_STUDY_FILES ${CMAKE_CURRENT_SOURCE_DIR}/studies/${name}.ini)
endforeach()
set(LWR_STUDIES_INC ${CMAKE_CURRENT_BINARY_DIR}/generated/studies.inc)
add_custom_command(
  OUTPUT ${LWR_STUDIES_INC}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${CMAKE_COMMAND} -DOUT=${LWR_STUDIES_INC} -DDIR=${CMAKE_CURRENT_SOURCE_DIR}/studies
          -DNAMES=${LWR_STUDY_LIST} -P ${PROJECT_SOURCE_DIR}/cmake/embed_studies.cmake
  DEPENDS ${LWR_STUDY_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_studies.cmake
  COMMENT "Embedding the study grid files of experiments/studies"
  VERBATIM)
add_library(lwr_batch batch/grid.cpp batch/grid_values.cpp batch/studies.cpp batch/batch_runner.cpp
            batch/batch_parts.cpp batch/batch_merge.cpp ${LWR_STUDIES_INC})
target_include_directories(lwr_batch PUBLIC ${PROJECT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
find_package(Threads REQUIRED)
target_link_libraries(lwr_batch PUBLIC lwr_runner lwr_options lwr_hdf5 lwr_version Threads::Threads PRIVATE lwr_warnings)

# A scenario rebuilt from a stored run (lwr-sim --from).
add_library(lwr_stored_run io/stored_run.cpp)
target_include_directories(lwr_stored_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lwr_stored_run PUBLIC lwr_hdf5 lwr_options PRIVATE lwr_warnings)
