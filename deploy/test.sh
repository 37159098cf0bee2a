#!/usr/bin/env bash
# Installs missing Debian packages, builds, and runs the test suite.
# Usage: deploy/test.sh [--sanitize]
#   --sanitize  runs the tests under AddressSanitizer + UBSan instead
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/build.sh" "$@"
# Two slots per core: a test that computes takes two (tests/CMakeLists.txt,
# COMPUTES), and so does a fault or namespace test's real-time mission;
# another real-time run, which mostly waits for the clock, takes one.
slots=$((2 * $(nproc)))

if [ "${1:-}" != "--sanitize" ]; then
  ctest --test-dir "$root/build" --output-on-failure -j "$slots"
  exit 0
fi
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# Unit tests with every check on, but for five long ones that check the
# method's numbers (a reconfiguration beating its ablation, two runs alike, a
# file round trip, exposure against naive, separation on random converging
# missions under loss): they run in the Release pass, and took 630 s of CPU
# here under ASan, while the same code paths run under ASan in shorter tests
# (the joint mission in KeepsSeparationTerrainAndConnectivity, the guarded
# rounds in LocalPlanner's and ThirtyPercentLossOnEveryLink...).
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  ctest --test-dir "$root/build-asan" --output-on-failure -j "$slots" -L unit \
    -E 'Swarm.KillingAJammerReconfiguresAndBeatsTheAblation|Swarm.RandomConvergingMissionsUnderLossKeepDMin|ReferenceMission.RepeatedRunsAreIdentical|ReferenceMission.TrajectoryFileRoundTripsToTheSameResults|ReferenceMission.LowerRadarAndMissileExposureThanNaive' 
# The real processes (agents, ground station) too. Fast DDS 2.9.1 itself
# deletes its StatisticsReaderImpl through a pointer of another size
# (new-delete-type-mismatch inside libfastrtps at participant deletion),
# so that one check is off here; leaks and every other check stay on.
# The three longest integration tests check the method's numbers (within 2 %
# of the reference, two runs alike), not memory: they run in the Release
# pass, and are left out here to keep CI under 30 minutes (they took 174 s
# of its 33 under ASan). The browser tests (web_*) check pages, not memory:
# the dashboard's server code runs under ASan in its unit tests. Of the DDS
# runs checked byte for byte against the in-process swarm, the paper
# mission's stays (the other four took 216 s here; the coupled shield's
# planner code runs under ASan in ShieldCoupling.* and
# ModelDerivatives.CoupledShield...); the install test checks
# files, not memory. Of the DDS Security tests, the two that fly whole
# missions (the same trajectory with security on; outsiders during a
# mission) run in the Release pass; the keystore checks and the permission
# refusals, which run our OpenSSL checks and Fast DDS's crypto, stay. Two
# more whole missions run in the Release pass only (81 s here under ASan):
# two missions on one host (the one-mission run, twice) and a foreign writer
# keeping a dead UAV alive (the foreign-sample refusal runs under ASan in
# BadDdsSamplesAreRefused). So does the second launch refused beside a
# flying mission whose station the test pauses (SIGSTOP) until the refusal:
# under ASan the paused station twice in about twenty runs never heard its
# agents again after SIGCONT, or its launcher exited 1 mid-flight, neither
# seen in Release (docs/faults.md, "A paused ground station"); the start
# gate's refusal then runs in the Release pass only. The 40-step paper
# mission's figures (CompletesSafelyAndConnected, 29 s here under ASan) are
# checked in the Release pass; under ASan the same mission flies 20 steps
# in DdsRunMatchesTheInProcessSwarmOnThePaperMission. Two more check what
# a mission does, not memory (85 s here under ASan): 3000 threats added and
# removed (the operator path runs under ASan in the operator-command and
# wire-bound unit tests) and the full disk (only its few failure lines of
# the results writer are left out; every mission writes the rest). And two
# that check outcomes of whole launches: two launches on one domain (two
# missions at once, like the two on one host) and a
# station killed mid-mission (its journal runs under ASan in its unit tests
# and in every mission). And the launcher's word on a large formation (31
# processes to say one line of the script). Three more fly whole missions
# to check what the radio and an added threat do to the flight (78 s here
# under ASan): an injected threat avoided (the add command runs under ASan
# in the operator-command and wire-bound unit tests and in
# BadFaultCommandsAreRefusedInTheEventLog), a UAV beyond radio range and a
# cut link never used (the radio is unit-tested under ASan, and a cut is
# applied in BadFaultCommandsAreRefusedInTheEventLog). The ROS 2 names and
# the recording fly the whole paper mission (200 steps, about 145 s each
# under ASan) to check names and formats: the names are unit-tested under
# ASan (WireNames.*), and report data, which the recording is made from,
# in the report tests. The Foxglove bridge's test flies a real-time mission,
# which, as the faults label's, runs in the Release pass only; so does the
# live recording's, which flies the paper mission in lockstep and a secure
# one in real time (the recorder's JSON and the MCAP writer it feeds are
# the ROS 2 capture's and run.mcap's). Forty-eight agents in six processes
# check that a shared participant never deadlocks, not memory; under ASan on
# two cores their rounds miss the deadline by slowness alone (the agents that
# share a process run under ASan in AgentsThatShareProcessesFlyWhatTheSwarmFlies).
# The random missions (tests/distributed/random_missions_test.cpp) run in
# Release only: 32 s each under ASan, and their paths (kills, loss, guards,
# fallbacks) run under ASan in the unit tests and in
# AgentsThatShareProcessesFlyWhatTheSwarmFlies.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0 \
  ctest --test-dir "$root/build-asan" --output-on-failure -j "$slots" -L integration \
    -E 'WithinTwoPercentOfTheCentralizedReference|ShortRadioWithinTwoPercentOfTheReference|TwoLockstepRunsGiveIdenticalResults|^web_|DdsRunMatchesTheInProcessSwarm(ThroughTheFallbacks|WithTwelveUavs|UnderLossAndAKill|WithTheShieldCoupled)|^install_from_prefix$|Security.TheMissionFliesTheSameWithSecurityOn|Security.ParticipantsWithoutAnIdentityOfTheCaGetAndInjectNothing|TwoMissionsOnOneHostBothComplete|AForeignWriterDoesNotKeepADeadUavAlive|CompletesSafelyAndConnected|ThreatsAddedAndRemovedAllMissionLongNeverFillTheMap|AFullDiskNamesTheFileKeepsTheVerdictAndLeavesNoPartialFile|OfTwoLaunchesOnOneDomainTheFirstFliesAndTheSecondYields|AnotherMissionOnTheDomainIsRefusedAndNeverMixed|AKilledStationLeavesEveryStepItLoggedOnDisk|ALargeFormationIsToldBeforeTheWaitWhyItTakesLong|AnInjectedThreatIsAvoided|AUavBeyondCommRangeIsNeverUsed|ACutLinkIsNotUsedUntilRestored|^ros2_names_on_the_wire$|^mcap_recording$|^mcap_live_recording$|^foxglove_bridge_live$|EightAgentsAProcessFlyEveryRoundOnTime|RandomMission\.'
