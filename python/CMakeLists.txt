# The Python module lwrcollision (docs/python.md): the compiled part
# _lwrcollision and the package's Python files, both in build/python/lwrcollision,
# so that PYTHONPATH=build/python imports it.
set(LWR_PY_DIR ${CMAKE_BINARY_DIR}/python/lwrcollision)
pybind11_add_module(_lwrcollision module.cpp py_scenario.cpp py_result.cpp py_model.cpp py_strategy.cpp
                    py_tick.cpp py_batch.cpp py_grid_text.cpp)
target_include_directories(_lwrcollision PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(_lwrcollision PRIVATE lwr_runner lwr_batch lwr_hdf5 lwr_warnings)
set_target_properties(_lwrcollision PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${LWR_PY_DIR})
set(LWR_PY_FILES __init__.py)
foreach(f IN LISTS LWR_PY_FILES)
  configure_file(lwrcollision/${f} ${LWR_PY_DIR}/${f} COPYONLY)
endforeach()
