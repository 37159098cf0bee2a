# ground_station: threats, lockstep clock, logs and results (docs/distributed.md).
# The operator protocol is a library so that its parser is unit-tested.
add_library(formation_operator_commands STATIC operator_commands.cpp)
target_include_directories(formation_operator_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formation_operator_commands PUBLIC formation::model PRIVATE formation::compiler_options)

# The live dashboard (cpp-httplib, header-only in Debian's libcpp-httplib-dev);
# its page (web/) and the map shared with report.html are compiled in.
# (Debian builds it as a library with TLS, zlib and brotli support: its
# pkg-config flags make the header match that library.)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
find_package(Threads REQUIRED)
set(web ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(map_js ${PROJECT_SOURCE_DIR}/common/report/web/map.js)
set(assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/dashboard_assets.cpp)
set(asset_list "kDashboardHtml=${web}/dashboard.html;kDashboardCss=${web}/dashboard.css;kDashboardJs=${web}/dashboard.js;kMapJs=${map_js}")
string(REPLACE ";" "\\;" asset_arg "${asset_list}")
add_custom_command(OUTPUT ${assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${assets_cpp} -DNAMESPACE=formation::ground_station::assets
          "-DASSETS=${asset_arg}" -P ${PROJECT_SOURCE_DIR}/common/cmake/EmbedAssets.cmake
  DEPENDS ${web}/dashboard.html ${web}/dashboard.css ${web}/dashboard.js ${map_js}
          ${PROJECT_SOURCE_DIR}/common/cmake/EmbedAssets.cmake
  COMMENT "Embedding the dashboard's web assets")
add_library(formation_dashboard STATIC dashboard.cpp request_guard.cpp ${assets_cpp})
target_include_directories(formation_dashboard PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formation_dashboard PUBLIC nlohmann_json::nlohmann_json Threads::Threads
                      PRIVATE PkgConfig::HTTPLIB formation::compiler_options)

# The Foxglove bridge (the Foxglove WebSocket protocol over websocketpp and
# standalone asio, header-only in Debian; C++17, which websocketpp 0.8
# needs), with the JSON schemas of @foxglove/schemas (npm, build-web/)
# compiled in.
find_program(NODE_EXECUTABLE node REQUIRED)
set(foxglove_schemas ${CMAKE_CURRENT_BINARY_DIR}/foxglove_schemas.json)
set(foxglove_package ${FORMATION_WEB_MODULES}/@foxglove/schemas/package.json)
if(NOT EXISTS "${foxglove_package}")
  message(FATAL_ERROR "${foxglove_package} not found: run deploy/install-web-deps.sh (deploy/build.sh does)")
endif()
add_custom_command(OUTPUT ${foxglove_schemas}
  COMMAND ${NODE_EXECUTABLE} ${web}/foxglove-schemas.cjs ${FORMATION_WEB_MODULES} ${foxglove_schemas}
  DEPENDS ${web}/foxglove-schemas.cjs ${foxglove_package}
  COMMENT "The Foxglove schemas the bridge serves")
set(foxglove_assets_cpp ${CMAKE_CURRENT_BINARY_DIR}/foxglove_assets.cpp)
add_custom_command(OUTPUT ${foxglove_assets_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${foxglove_assets_cpp} -DNAMESPACE=formation::ground_station::assets
          "-DASSETS=kFoxgloveSchemas=${foxglove_schemas}" -P ${PROJECT_SOURCE_DIR}/common/cmake/EmbedAssets.cmake
  DEPENDS ${foxglove_schemas} ${PROJECT_SOURCE_DIR}/common/cmake/EmbedAssets.cmake
  COMMENT "Embedding the Foxglove schemas")
add_library(formation_foxglove_bridge STATIC foxglove_bridge.cpp ${foxglove_assets_cpp})
set_target_properties(formation_foxglove_bridge PROPERTIES CXX_STANDARD 17)
# GCC reports asio's own scheduler, inlined here, as a potential null
# dereference (a false positive in a system header, after inlining).
set_source_files_properties(foxglove_bridge.cpp PROPERTIES COMPILE_OPTIONS "-Wno-null-dereference")
target_include_directories(formation_foxglove_bridge PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formation_foxglove_bridge PUBLIC Threads::Threads
                      PRIVATE formation_dashboard nlohmann_json::nlohmann_json formation::log formation::compiler_options)

# The station's parts that need no DDS entity, unit-tested alone: the
# report collector, the clock check, the sums of the agents' reports, the
# journals of trajectory.csv and events.csv.
add_library(formation_station_parts STATIC clocks.cpp comms_totals.cpp journal.cpp report_collector.cpp station_record.cpp)
target_include_directories(formation_station_parts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formation_station_parts PUBLIC formation::dds nlohmann_json::nlohmann_json
                      PRIVATE formation::compiler_options)

add_executable(ground_station
  main.cpp
  command_scheduler.cpp
  resume.cpp
  results_writer.cpp
  start_gate.cpp
  station.cpp
  station_dashboard.cpp
  station_foxglove.cpp)
target_link_libraries(ground_station PRIVATE
  formation_station_parts formation::dds formation_operator_commands formation_dashboard formation_foxglove_bridge formation::model formation::report CLI11::CLI11 formation::log
  formation::compiler_options)
