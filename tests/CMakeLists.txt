find_package(GTest REQUIRED)
find_package(CLI11 REQUIRED)
include(GoogleTest)

# ctest runs with -j 2·nproc (deploy/test.sh). A test that computes takes two
# slots, so no more of them run at once than there are cores. So do the
# fault and namespace tests' real-time missions, which wait for the wall
# clock most of the time but whose lateness is what they judge (below);
# another real-time run takes one.
set(COMPUTES PROCESSORS 2)

# Test problems defined once, shared by the tests and the benchmark.
add_library(formation_test_problems STATIC
  problems/hs_problems.cpp
  problems/mpc_problem.cpp)
target_include_directories(formation_test_problems PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(formation_test_problems
  PUBLIC formation::solver
  PRIVATE formation::compiler_options)
if(FORMATION_SANITIZE)
  # The Hock-Schittkowski problems' nested-AutoDiff evaluations are test
  # fixtures, not product code: instrumented, this one file took 88 s of the
  # sanitizer build (34 s without). The solver that calls them stays
  # instrumented, and Eigen's own index assertions stay on (a Debug build).
  # A source property, so that it comes after the target's -fsanitize= flags.
  set_source_files_properties(problems/hs_problems.cpp TARGET_DIRECTORY formation_test_problems
                              PROPERTIES COMPILE_OPTIONS -fno-sanitize=all)
endif()

if(FORMATION_BUILD_TESTS)
  add_executable(solver_tests
    solver/derivative_checker_test.cpp
    solver/hock_schittkowski_test.cpp
    solver/ldl_factorization_test.cpp
    solver/solver_behaviour_test.cpp
    solver/mpc_problem_test.cpp)
  # The solver's private LdlFactorization (src/) is tested directly.
  target_include_directories(solver_tests PRIVATE ${PROJECT_SOURCE_DIR}/common/solver/src)
  target_link_libraries(solver_tests PRIVATE
    formation_test_problems formation::solver SuiteSparse::LDL
    GTest::gtest_main formation::compiler_options)
  # Compiled alone under CMAKE_UNITY_BUILD: inlined beside the other solver
  # tests, GCC 12 reports a -Wnull-dereference that is not there.
  set_source_files_properties(solver/solver_behaviour_test.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
  gtest_discover_tests(solver_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ${COMPUTES})
endif()

if(FORMATION_BUILD_TESTS)
  add_executable(model_tests
    model/model_derivatives_test.cpp
    model/bad_scenario_test.cpp
    model/schema_test.cpp
    model/geometry_property_test.cpp
    model/reach_test.cpp
    model/reference_mission_test.cpp
    model/stage_cost_test.cpp)
  target_compile_definitions(model_tests PRIVATE
    FORMATION_REFERENCE_BIN="$<TARGET_FILE:formation_reference>"
    FORMATION_SCHEMA_DOC="${PROJECT_SOURCE_DIR}/docs/scenario-schema.md"
    FORMATION_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/scenarios/paper-six-uav.yaml")
  target_link_libraries(model_tests PRIVATE
    formation_reference_mission formation::model yaml-cpp GTest::gtest_main formation::compiler_options)
  add_dependencies(model_tests formation_reference)
  gtest_discover_tests(model_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ${COMPUTES})
  add_test(NAME formation_reference_paper_short
           COMMAND formation_reference --scenario ${PROJECT_SOURCE_DIR}/deploy/scenarios/paper-six-uav.yaml
                   --steps 20 --out ${CMAKE_CURRENT_BINARY_DIR}/reference-out)
  set_tests_properties(formation_reference_paper_short PROPERTIES LABELS "integration" ${COMPUTES})
endif()

if(FORMATION_BUILD_TESTS)
  add_executable(dds_tests dds/replace_reader_test.cpp dds/reader_liveliness_test.cpp dds/domain_ports_test.cpp)
  target_link_libraries(dds_tests PRIVATE formation::dds GTest::gtest_main formation::compiler_options)
  gtest_discover_tests(dds_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "integration" ${COMPUTES})

  add_executable(agent_tests agent/mailbox_test.cpp)
  target_include_directories(agent_tests PRIVATE ${PROJECT_SOURCE_DIR}/agent)
  target_link_libraries(agent_tests PRIVATE formation::dds GTest::gtest_main formation::compiler_options)
  gtest_discover_tests(agent_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ${COMPUTES})
  # The readers the agents of one process share, on the real transport.
  add_executable(agent_dds_tests agent/shared_inbox_test.cpp ${PROJECT_SOURCE_DIR}/agent/shared_inbox.cpp)
  target_include_directories(agent_dds_tests PRIVATE ${PROJECT_SOURCE_DIR}/agent ${CMAKE_CURRENT_SOURCE_DIR}/dds)
  target_link_libraries(agent_dds_tests PRIVATE formation::dds GTest::gtest_main formation::compiler_options)
  gtest_discover_tests(agent_dds_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "integration" ${COMPUTES})
endif()

if(FORMATION_BUILD_TESTS)
  add_executable(ground_station_tests ground_station/operator_commands_test.cpp ground_station/station_parts_test.cpp
    ground_station/journal_test.cpp)
  target_compile_definitions(ground_station_tests PRIVATE
    FORMATION_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/scenarios/paper-six-uav.yaml")
  target_link_libraries(ground_station_tests PRIVATE
    formation_operator_commands formation_station_parts formation::model GTest::gtest_main formation::compiler_options)
  gtest_discover_tests(ground_station_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ${COMPUTES})
endif()

if(FORMATION_BUILD_TESTS)
  # The mission report's pieces (common/report/) and the dashboard's HTTP contract.
  add_executable(report_tests report/report_test.cpp)
  target_compile_definitions(report_tests PRIVATE
    FORMATION_REFERENCE_BIN="$<TARGET_FILE:formation_reference>"
    FORMATION_REPORT_BIN="$<TARGET_FILE:formation_report_tool>"
    FORMATION_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/scenarios/paper-six-uav.yaml")
  target_link_libraries(report_tests PRIVATE formation::report GTest::gtest_main formation::compiler_options)
  add_dependencies(report_tests formation_reference formation_report_tool)
  gtest_discover_tests(report_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ${COMPUTES})
  add_executable(dashboard_tests ground_station/dashboard_test.cpp)
  target_link_libraries(dashboard_tests PRIVATE formation_dashboard PkgConfig::HTTPLIB GTest::gtest_main
                        formation::compiler_options)
  gtest_discover_tests(dashboard_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ${COMPUTES})
endif()

if(FORMATION_BUILD_TESTS)
  # One malformed input, one refusal text, wherever it comes from.
  add_executable(contract_tests contracts/same_refusal_test.cpp contracts/report_telemetry_test.cpp
                                contracts/wire_bounds_test.cpp dds/naming_test.cpp)
  target_compile_definitions(contract_tests PRIVATE
    FORMATION_IDL_FILE="${PROJECT_SOURCE_DIR}/idl/formation.idl"
    FORMATION_REFERENCE_BIN="$<TARGET_FILE:formation_reference>"
    FORMATION_GROUND_STATION_BIN="$<TARGET_FILE:ground_station>")
  target_link_libraries(contract_tests PRIVATE
    formation_operator_commands formation::dds formation::model GTest::gtest_main formation::compiler_options)
  add_dependencies(contract_tests formation_reference ground_station)
  gtest_discover_tests(contract_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ${COMPUTES})
endif()

if(FORMATION_BUILD_TESTS)
  add_executable(rogue_publisher distributed/rogue_publisher.cpp)
  target_link_libraries(rogue_publisher PRIVATE formation::dds CLI11::CLI11 formation::compiler_options)
  add_executable(distributed_tests distributed/distributed_mission_test.cpp distributed/mission_equivalence_test.cpp
  distributed/random_missions_test.cpp)
  target_compile_definitions(distributed_tests PRIVATE
    FORMATION_ROGUE_BIN="$<TARGET_FILE:rogue_publisher>"
    FORMATION_BUILD_DIR="${PROJECT_BINARY_DIR}"
    FORMATION_RUN_LOCAL="${PROJECT_SOURCE_DIR}/deploy/run-local.sh"
    FORMATION_SHM_CLEAN="${PROJECT_SOURCE_DIR}/deploy/shm-clean.sh"
    FORMATION_REFERENCE_BIN="$<TARGET_FILE:formation_reference>"
    FORMATION_SCENARIO_BIN="$<TARGET_FILE:formation_scenario>"
    FORMATION_TEST_WORK_NAME="formation-distributed-test"
    FORMATION_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/scenarios/paper-six-uav.yaml")
  target_link_libraries(distributed_tests PRIVATE
    formation::model nlohmann_json::nlohmann_json GTest::gtest_main formation::compiler_options)
  add_dependencies(distributed_tests uav_agent ground_station formation_reference formation_scenario rogue_publisher)
  # Real processes over DDS: run these one at a time, never beside each other.
  gtest_discover_tests(distributed_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "integration" RUN_SERIAL TRUE TIMEOUT 180)

  # DDS Security on real processes (docs/security.md).
  add_executable(security_tests distributed/security_test.cpp)
  target_compile_definitions(security_tests PRIVATE
    FORMATION_ROGUE_BIN="$<TARGET_FILE:rogue_publisher>"
    FORMATION_KEYSTORE="${PROJECT_SOURCE_DIR}/deploy/keystore.sh"
    FORMATION_BUILD_DIR="${PROJECT_BINARY_DIR}"
    FORMATION_RUN_LOCAL="${PROJECT_SOURCE_DIR}/deploy/run-local.sh"
    FORMATION_TEST_WORK_NAME="formation-security-test"
    FORMATION_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/scenarios/paper-six-uav.yaml")
  target_include_directories(security_tests PRIVATE dds)
  target_link_libraries(security_tests PRIVATE
    formation::model formation::dds nlohmann_json::nlohmann_json GTest::gtest_main formation::compiler_options)
  add_dependencies(security_tests uav_agent ground_station rogue_publisher)
  gtest_discover_tests(security_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "integration" RUN_SERIAL TRUE TIMEOUT 180)

  # Faults on real processes, in real time (docs/faults.md): label "faults"
  # (pauses, kills, rejoins), and "netns" for the namespace hosts, which
  # need root and skip without it. Wall-clock runs: Release only (a
  # sanitizer build's pace would judge its agents late), so the sanitizer
  # build does not compile them.
  if(NOT FORMATION_SANITIZE)
    add_executable(fault_tests faults/fault_mission_test.cpp)
    target_include_directories(fault_tests PRIVATE distributed)
    target_compile_definitions(fault_tests PRIVATE
      FORMATION_BUILD_DIR="${PROJECT_BINARY_DIR}"
      FORMATION_RUN_LOCAL="${PROJECT_SOURCE_DIR}/deploy/run-local.sh"
      FORMATION_RUN_NETNS="${PROJECT_SOURCE_DIR}/deploy/run-netns.sh"
      FORMATION_RUN_HOST="${PROJECT_SOURCE_DIR}/deploy/run-host.sh"
      FORMATION_TEST_WORK_NAME="formation-fault-test"
      FORMATION_PAPER_SCENARIO="${PROJECT_SOURCE_DIR}/deploy/scenarios/paper-six-uav.yaml")
    target_link_libraries(fault_tests PRIVATE
      formation::model nlohmann_json::nlohmann_json GTest::gtest_main formation::compiler_options)
    add_dependencies(fault_tests uav_agent ground_station)
    # A real-time mission spends most of its wall time waiting for the clock,
    # so two of them may fly side by side, or beside one single-threaded unit
    # test: each namespace rehearsal has its own namespaces, switch and
    # domain, each local one its own mission id and work directory. Not
    # more: with four at once (three local, one across namespaces) on two
    # cores a restarted agent's reports came late enough to be judged lost
    # again and again (12 epochs where 2 are flown). So each takes two of
    # the suite's 2·nproc slots (COMPUTES). The lockstep run (CPU-bound) and
    # the clock measurement (which a loaded machine would skew) run alone.
    gtest_discover_tests(fault_tests DISCOVERY_TIMEOUT 60
      TEST_FILTER "LockstepFaults.*:HostsFile.*:RealTimeFaults.AClockOffTheStationsIsMeasuredAndRefusedAboveTheLimit"
      PROPERTIES LABELS "faults" RUN_SERIAL TRUE TIMEOUT 240)
    gtest_discover_tests(fault_tests DISCOVERY_TIMEOUT 60
      TEST_FILTER "RealTimeFaults.*-RealTimeFaults.AClockOffTheStationsIsMeasuredAndRefusedAboveTheLimit"
      PROPERTIES LABELS "faults" ${COMPUTES} TIMEOUT 240)
    gtest_discover_tests(fault_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "NetnsHosts.*" TEST_PREFIX "root:"
      PROPERTIES LABELS "netns" ${COMPUTES} TIMEOUT 240)
    # docs/deployment.md's multi-machine example, as the page writes it, on
    # namespace hosts at its addresses.
    add_test(NAME root:DocumentedMultiHostExampleFlies
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/launchers/documented_multi_host_test.sh ${PROJECT_SOURCE_DIR}
                     ${PROJECT_BINARY_DIR})
    set_tests_properties(root:DocumentedMultiHostExampleFlies PROPERTIES LABELS "netns" ${COMPUTES} TIMEOUT 240
                         SKIP_RETURN_CODE 77)
  endif()
endif()

if(FORMATION_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()

if(FORMATION_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()

# The main job until the mission exists: a closed-loop receding-horizon demo.
find_package(CLI11 REQUIRED)
add_executable(receding_horizon_demo demo/receding_horizon_demo.cpp)
target_link_libraries(receding_horizon_demo PRIVATE
  formation_test_problems CLI11::CLI11 formation::compiler_options)
if(FORMATION_BUILD_TESTS)
  add_test(NAME receding_horizon_demo_runs
           COMMAND receding_horizon_demo --steps 5 --out ${CMAKE_CURRENT_BINARY_DIR}/demo-out)
  set_tests_properties(receding_horizon_demo_runs PROPERTIES LABELS "integration" ${COMPUTES})
endif()

if(FORMATION_BUILD_TESTS)
  # The mission's services (common/mission/).
  add_executable(mission_tests mission/assignment_test.cpp mission/fault_state_test.cpp)
  target_compile_definitions(mission_tests PRIVATE FORMATION_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
  target_include_directories(mission_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/planning)
  target_link_libraries(mission_tests PRIVATE formation::mission GTest::gtest_main formation::compiler_options)
  gtest_discover_tests(mission_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ${COMPUTES})
  # The distributed method without a transport (common/planning/).
  add_executable(planning_tests
    planning/coupling_test.cpp
    planning/delivery_test.cpp
    planning/local_planner_test.cpp
    planning/messages_test.cpp
    planning/round_problem_test.cpp
    planning/round_residual_test.cpp
    planning/shield_coupling_test.cpp
    planning/state_scope_test.cpp
    planning/step_runner_test.cpp)
  target_compile_definitions(planning_tests PRIVATE
    FORMATION_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
  target_include_directories(planning_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/model)
  target_link_libraries(planning_tests PRIVATE formation::planning formation::sim GTest::gtest_main formation::compiler_options)
  gtest_discover_tests(planning_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ${COMPUTES})
  # The in-process simulation (common/sim/).
  add_executable(sim_tests sim/swarm_test.cpp sim/memory_exchange_test.cpp sim/round_study_test.cpp)
  target_compile_definitions(sim_tests PRIVATE FORMATION_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/deploy/scenarios")
  target_include_directories(sim_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/planning)
  target_link_libraries(sim_tests PRIVATE formation::sim GTest::gtest_main formation::compiler_options)
  gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit" ${COMPUTES})
  # One translation unit per suite: GoogleTest, Eigen and the model's
  # headers are parsed once, not once per file (about 4 s each here, in
  # each of CI's two builds). Not solver_tests: with its AutoDiff fixtures
  # inlined into one unit, GCC's -Wnull-dereference reports Eigen false
  # positives.
  set_target_properties(model_tests planning_tests sim_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
endif()

if(FORMATION_BUILD_TESTS)
  # Pages in Debian's headless chromium, driven by playwright-core (npm,
  # build-web/): report.html offline, and the dashboard on a real-time
  # mission of seven processes (docs/report.md). Screenshots: tests/web-out/.
  find_program(NODE_EXECUTABLE node REQUIRED)
  add_test(NAME web_report_pages
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/report_page_test.cjs ${PROJECT_BINARY_DIR})
  set_tests_properties(web_report_pages PROPERTIES LABELS "integration" TIMEOUT 180 ${COMPUTES})
  add_test(NAME web_dashboard_page
           COMMAND ${NODE_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/web/dashboard_page_test.cjs ${PROJECT_BINARY_DIR})
  set_tests_properties(web_dashboard_page PROPERTIES LABELS "integration" RUN_SERIAL TRUE TIMEOUT 180)
endif()

if(FORMATION_BUILD_TESTS)
  # Every launcher's --help prints its usage and does nothing else.
  add_test(NAME launchers_help COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/launchers/help_test.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(launchers_help PROPERTIES LABELS "unit" ${COMPUTES})
endif()

if(FORMATION_BUILD_TESTS)
  # cmake --install, then the paper mission flown from the prefix alone
  # (as root with the source tree hidden in a private mount namespace).
  add_test(NAME install_from_prefix
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(install_from_prefix PROPERTIES LABELS "integration" RUN_SERIAL TRUE TIMEOUT 180)
endif()

if(FORMATION_BUILD_TESTS)
  # ROS 2 names on the wire (docs/ros2.md): the .msg package in step with
  # the IDL; a --ros2-names mission's samples captured from the wire and
  # decoded from the .msg definitions by @foxglove/rosmsg2-serialization
  # (npm, build-web/); and a second vendor, Cyclone DDS, reading the ROS
  # 2-named state topic with the ROS 2 type name.
  enable_language(C)
  find_package(CycloneDDS REQUIRED)
  add_test(NAME ros2_msgs_in_step_with_idl
           COMMAND ${NODE_EXECUTABLE} ${PROJECT_SOURCE_DIR}/idl/ros2/idl-to-msg.cjs --check
                   ${PROJECT_SOURCE_DIR}/idl/formation.idl ${PROJECT_SOURCE_DIR}/idl/ros2/formation_msgs/msg)
  set_tests_properties(ros2_msgs_in_step_with_idl PROPERTIES LABELS "unit")
  add_executable(wire_capture ros2/wire_capture.cpp)
  target_link_libraries(wire_capture PRIVATE formation::dds CLI11::CLI11 nlohmann_json::nlohmann_json
                        formation::compiler_options)
  idlc_generate(TARGET formation_cyclone_types FILES ${PROJECT_SOURCE_DIR}/idl/formation.idl)
  add_executable(cyclone_state_reader ros2/cyclone_state_reader.c)
  target_link_libraries(cyclone_state_reader PRIVATE formation_cyclone_types CycloneDDS::ddsc)
  add_test(NAME ros2_names_on_the_wire
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ros2/ros2_names_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   $<TARGET_FILE:wire_capture> $<TARGET_FILE:cyclone_state_reader>)
  set_tests_properties(ros2_names_on_the_wire PROPERTIES LABELS "integration" RUN_SERIAL TRUE TIMEOUT 180)
endif()

if(FORMATION_BUILD_TESTS)
  # run.mcap (docs/recording.md): the paper mission on Earth exported and
  # read back with @mcap/core, every message valid against its
  # @foxglove/schemas schema and at trajectory.csv's positions.
  add_test(NAME mcap_recording
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recording/mcap_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(mcap_recording PROPERTIES LABELS "integration" RUN_SERIAL TRUE TIMEOUT 180)
  # A mission recorded live from DDS (docs/recording.md, "Recorded live"),
  # in lockstep and under DDS Security with the observer identity.
  add_test(NAME mcap_live_recording
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/recording/live_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(mcap_live_recording PROPERTIES LABELS "integration" RUN_SERIAL TRUE TIMEOUT 240)
endif()

if(FORMATION_BUILD_TESTS)
  # The ground station's Foxglove bridge (docs/recording.md, "Live"): a
  # client on @foxglove/ws-protocol during a real-time mission.
  add_test(NAME foxglove_bridge_live
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/foxglove/foxglove_bridge_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(foxglove_bridge_live PROPERTIES LABELS "integration" TIMEOUT 120)
endif()
