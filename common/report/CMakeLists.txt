# The mission report (report.html, docs/report.md): a run's output directory
# drawn as one self-contained page. The page's code (web/), uPlot, the chart
# library, and three.js, the 3D view's (npm, installed by
# deploy/install-web-deps.sh into build-web/), are compiled into the
# library, so the page needs no network and the programs no installed share
# directory. three.js is an ES module only: esbuild (npm) bundles it with
# web/scene3d.js into one minified classic script.
set(FORMATION_WEB_MODULES "${PROJECT_SOURCE_DIR}/build-web/node_modules" CACHE PATH
    "node_modules with uplot (deploy/install-web-deps.sh)")
set(uplot_js "${FORMATION_WEB_MODULES}/uplot/dist/uPlot.iife.min.js")
set(uplot_css "${FORMATION_WEB_MODULES}/uplot/dist/uPlot.min.css")
if(NOT EXISTS "${uplot_js}")
  message(FATAL_ERROR "${uplot_js} not found: run deploy/install-web-deps.sh (deploy/build.sh does)")
endif()
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(esbuild "${FORMATION_WEB_MODULES}/esbuild/bin/esbuild")
if(NOT EXISTS "${esbuild}" OR NOT EXISTS "${FORMATION_WEB_MODULES}/three/build/three.module.js")
  message(FATAL_ERROR "esbuild or three not in ${FORMATION_WEB_MODULES}: run deploy/install-web-deps.sh (deploy/build.sh does)")
endif()
set(scene3d_js ${CMAKE_CURRENT_BINARY_DIR}/scene3d.bundle.js)
add_custom_command(OUTPUT ${scene3d_js}
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${FORMATION_WEB_MODULES}
          ${esbuild} ${web}/scene3d.js --bundle --format=iife --global-name=FormationScene3D --minify
          --target=es2020 --log-level=warning --outfile=${scene3d_js}
  DEPENDS ${web}/scene3d.js ${FORMATION_WEB_MODULES}/three/package.json
  COMMENT "Bundling the report's 3D view with three.js")
set(assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
set(asset_list
  "kReportHtml=${web}/report.html;kReportCss=${web}/report.css;kReportJs=${web}/report.js;kMapJs=${web}/map.js;kUplotJs=${uplot_js};kUplotCss=${uplot_css};kScene3dJs=${scene3d_js}")
string(REPLACE ";" "\\;" asset_arg "${asset_list}")
add_custom_command(OUTPUT ${assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${assets_cpp} -DNAMESPACE=formation::report::assets
          "-DASSETS=${asset_arg}" -P ${PROJECT_SOURCE_DIR}/common/cmake/EmbedAssets.cmake
  DEPENDS ${web}/report.html ${web}/report.css ${web}/report.js ${web}/map.js ${uplot_js} ${uplot_css} ${scene3d_js}
          ${PROJECT_SOURCE_DIR}/common/cmake/EmbedAssets.cmake
  COMMENT "Embedding the report's web assets")

# The bundled three.js is one string literal of about 0.6 MB, beyond the
# 64 KiB ISO C++ asks compilers to support (GCC and clang take it).
set_source_files_properties(${assets_cpp} PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)
add_library(formation_report STATIC src/run_record.cpp src/report_data.cpp src/report_html.cpp ${assets_cpp})
add_library(formation::report ALIAS formation_report)
target_include_directories(formation_report PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(formation_report PUBLIC formation::model formation::planning PRIVATE formation::compiler_options)
