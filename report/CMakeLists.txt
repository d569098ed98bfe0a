# report: turns a run's output folder (run, sweep or gate) into a static HTML report that works
# from file:// with no server: pages, data scripts (rows, pixel planes as deflated float16) and
# the scripts and styles, Vega included (bundled from Debian's libjs-vega at build time).
find_package(ZLIB REQUIRED)
find_path(FXTRUTH_VEGA_DIR vega-view.min.js PATHS /usr/share/javascript/vega NO_DEFAULT_PATH
          DOC "Folder of Vega 5's module builds (Debian: libjs-vega)")
if(NOT FXTRUTH_VEGA_DIR)
  message(FATAL_ERROR "report: Vega 5 not found (vega-view.min.js in /usr/share/javascript/vega). "
                      "Install Debian's libjs-vega (tools/bootstrap.sh) or set FXTRUTH_VEGA_DIR.")
endif()
# The modules a plain Vega spec (no geo, no force layouts) needs, and vega-interpreter, which
# evaluates expressions without eval() (the pages forbid it: script-src 'self'); the prelude and epilogue in
# web/ wire them together the way Vega's own index module does.
set(vega_modules vega-util vega-canvas vega-loader vega-format vega-time vega-statistics
    vega-dataflow vega-scale vega-scenegraph vega-expression vega-event-selector vega-selection
    vega-functions vega-runtime vega-encode vega-transforms vega-view-transforms vega-view vega-parser
    vega-interpreter)
set(web_files report.css common.js viewer.js overview.js)
set(vega_files "")
foreach(m IN LISTS vega_modules)
  list(APPEND vega_files "${FXTRUTH_VEGA_DIR}/${m}.min.js")
endforeach()
list(TRANSFORM web_files PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/web/" OUTPUT_VARIABLE web_paths)
string(REPLACE ";" "\\;" vega_modules_arg "${vega_modules}")
string(REPLACE ";" "\\;" web_files_arg "${web_files}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/vega.js
  COMMAND ${CMAKE_COMMAND} -DVEGA_DIR=${FXTRUTH_VEGA_DIR} -DVEGA_MODULES=${vega_modules_arg}
          -DWEB_DIR=${CMAKE_CURRENT_SOURCE_DIR}/web -DWEB_FILES=${web_files_arg}
          -DBUNDLE=${CMAKE_CURRENT_BINARY_DIR}/vega.js -DOUT=${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake ${web_paths} ${vega_files}
          ${CMAKE_CURRENT_SOURCE_DIR}/web/vega_prelude.js ${CMAKE_CURRENT_SOURCE_DIR}/web/vega_epilogue.js
  COMMENT "report: bundling Vega and the report's scripts into the library"
  VERBATIM)

add_library(fxtruth_report
  script_data.cpp
  plane_codec.cpp
  run_folder.cpp
  row_images.cpp
  plot_specs.cpp
  report_pages.cpp
  report_writer.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
)
add_library(fxtruth::report ALIAS fxtruth_report)
target_link_libraries(fxtruth_report
  PUBLIC fxtruth::pipeline fxtruth::core nlohmann_json::nlohmann_json
  PRIVATE OpenImageIO::OpenImageIO ZLIB::ZLIB TBB::tbb fxtruth_warnings)
