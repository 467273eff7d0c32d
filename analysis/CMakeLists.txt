# Metrics over an in-memory run result (pure: no Simbody, no HDF5).
add_library(lwr_metrics metrics.cpp pipeline_metrics.cpp contact_episodes.cpp run_warnings.cpp iso15066_verdict.cpp)
target_include_directories(lwr_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lwr_metrics PUBLIC Eigen3::Eigen lwr_sections lwr_model PRIVATE lwr_warnings)  # lwr_model: the spike filter

# lwr-report: a thin wrapper around the Python (matplotlib, h5py) report.
# Its viewer page (--viewer) embeds three.js r111 and OrbitControls, bundled here so that a report
# needs no /usr/share/javascript at run time: Debian's libjs-three (scripts/setup.sh), or npm's
# three@0.111 package folder given as -DLWR_THREE_DIR=.../node_modules/three.
set(LWR_THREE_DIR "/usr/share/javascript/three" CACHE PATH "three.js r111 folder embedded in lwr-report's viewer")
if(EXISTS "${LWR_THREE_DIR}/three.min.js")
  set(_lwr_three_js "${LWR_THREE_DIR}/three.min.js")
else()
  set(_lwr_three_js "${LWR_THREE_DIR}/build/three.min.js")
endif()
set(_lwr_orbit_js "${LWR_THREE_DIR}/examples/js/controls/OrbitControls.js")
foreach(_f IN ITEMS "${_lwr_three_js}" "${_lwr_orbit_js}")
  if(NOT EXISTS "${_f}")
    set(_alt "")
    if(_f STREQUAL _lwr_three_js)
      set(_alt " (nor '${LWR_THREE_DIR}/three.min.js')")
    endif()
    message(FATAL_ERROR "lwr-report's viewer needs three.js: '${_f}' not found${_alt}. Install Debian's libjs-three "
                        "(scripts/setup.sh does) or give -DLWR_THREE_DIR=<folder of npm's three@0.111>.")
  endif()
endforeach()
set(_lwr_report_dir ${PROJECT_SOURCE_DIR}/analysis/report/lwr_report)
set(LWR_VIEWER_PAGE ${CMAKE_BINARY_DIR}/share/lwr-report/viewer_page.html)
add_custom_command(OUTPUT ${LWR_VIEWER_PAGE}
  COMMAND /usr/bin/python3 -B ${_lwr_report_dir}/viewer_bundle.py ${LWR_THREE_DIR} ${LWR_VIEWER_PAGE}
  DEPENDS ${_lwr_report_dir}/viewer_bundle.py ${_lwr_report_dir}/viewer_template.html
          ${_lwr_report_dir}/viewer_scene.js ${_lwr_report_dir}/viewer_ui.js "${_lwr_three_js}" "${_lwr_orbit_js}"
  COMMENT "Bundling three.js into lwr-report's viewer page" VERBATIM)
add_custom_target(lwr_viewer_page ALL DEPENDS ${LWR_VIEWER_PAGE})
configure_file(report/lwr-report.in ${CMAKE_BINARY_DIR}/bin/lwr-report @ONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
