# The mission report (report.html, docs/report.md): a run's output directory
# drawn as one self-contained page. The page's code (web/) and uPlot, the
# chart library (npm, installed by deploy/install-web-deps.sh into
# build-web/), are compiled into the library, so the page needs no network
# and the programs no installed share directory.
set(FORMATION_WEB_MODULES "${PROJECT_SOURCE_DIR}/build-web/node_modules" CACHE PATH
    "node_modules with uplot (deploy/install-web-deps.sh)")
set(uplot_js "${FORMATION_WEB_MODULES}/uplot/dist/uPlot.iife.min.js")
set(uplot_css "${FORMATION_WEB_MODULES}/uplot/dist/uPlot.min.css")
if(NOT EXISTS "${uplot_js}")
  message(FATAL_ERROR "${uplot_js} not found: run deploy/install-web-deps.sh (deploy/build.sh does)")
endif()
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
set(asset_list
  "kReportHtml=${web}/report.html;kReportCss=${web}/report.css;kReportJs=${web}/report.js;kMapJs=${web}/map.js;kUplotJs=${uplot_js};kUplotCss=${uplot_css}")
string(REPLACE ";" "\\;" asset_arg "${asset_list}")
add_custom_command(OUTPUT ${assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${assets_cpp} -DNAMESPACE=formation::report::assets
          "-DASSETS=${asset_arg}" -P ${PROJECT_SOURCE_DIR}/common/cmake/EmbedAssets.cmake
  DEPENDS ${web}/report.html ${web}/report.css ${web}/report.js ${web}/map.js ${uplot_js} ${uplot_css}
          ${PROJECT_SOURCE_DIR}/common/cmake/EmbedAssets.cmake
  COMMENT "Embedding the report's web assets")

add_library(formation_report STATIC src/run_record.cpp src/report_data.cpp src/report_html.cpp ${assets_cpp})
add_library(formation::report ALIAS formation_report)
target_include_directories(formation_report PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(formation_report PUBLIC formation::model formation::planning PRIVATE formation::compiler_options)
