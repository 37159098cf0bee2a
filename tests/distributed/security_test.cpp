// DDS Security on real processes (docs/security.md): a keystore from
// deploy/keystore.sh, the paper mission flown with it, participants without
// an identity of the keystore's CA, an identity writing topics its signed
// permissions do not grant or that speaks for another UAV, and keystores
// refused at start.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include <atomic>
#include <unistd.h>

#include "eventually.h"
#include "formation/dds/node.h"
#include "formation/dds/qos_file.h"
#include "formation/dds/security.h"
#include "mission_harness.h"

namespace {
using namespace formation::test;
namespace fs = std::filesystem;

const std::string kKeystoreScript = FORMATION_KEYSTORE;
const std::string kRogue = FORMATION_ROGUE_BIN;
const std::string kAgent = std::string(FORMATION_BUILD_DIR) + "/agent/uav_agent";

// A fresh keystore for UAVs 1..6 at kWork/name.
fs::path keystore(const std::string& name) {
  const fs::path dir = kWork / name;
  fs::remove_all(dir);
  EXPECT_EQ(shell(kKeystoreScript + " create " + dir.string() + " 1 2 3 4 5 6 > /dev/null"), 0);
  return dir;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Lockstep is deterministic: with security on, the same plans, bit for bit.
TEST(Security, TheMissionFliesTheSameWithSecurityOn) {
  const fs::path keys = keystore("keys-fly");
  const fs::path file = scenario("paper-secure", 20);
  const auto plain = run_distributed("plain", file);
  const auto secure = run_distributed("secure", file, "--security " + keys.string());
  EXPECT_EQ(secure["steps"], 20);
  EXPECT_EQ(secure["collisions"], 0);
  EXPECT_EQ(secure["comms"]["messages_dropped"], 0);
  EXPECT_EQ(file_text(kWork / "plain" / "trajectory.csv"), file_text(kWork / "secure" / "trajectory.csv"));
  EXPECT_EQ(plain["steps"], secure["steps"]);
}

// Outsiders: one with no identity at all and one with an identity of
// another CA. Both know the mission's identity (5eed) and the topics; they
// publish bad states, plans, prices, threats and a forged stop while the
// mission flies, and listen to UAV 2's states. Nothing of theirs may arrive
// (not even to be refused: messages_dropped stays 0), and they hear nothing.
TEST(Security, ParticipantsWithoutAnIdentityOfTheCaGetAndInjectNothing) {
  const fs::path keys = keystore("keys-outsiders"), foreign = keystore("keys-foreign");
  const int domain = 81 + (static_cast<int>(::getpid()) % 20);
  const std::string common = " --domain " + std::to_string(domain) + " --mission 5eed --victim 2 --seconds 8 --forge-stop";
  const fs::path plain_log = kWork / "outsider-plain.log", foreign_log = kWork / "outsider-foreign.log";
  // Verdicts on stdout, Fast DDS's log on stderr: in one file a log line could split a verdict.
  ASSERT_EQ(shell(kRogue + common + " > " + plain_log.string() + " 2> " + plain_log.string() + ".err &"), 0);
  ASSERT_EQ(shell(kRogue + common + " --security " + foreign.string() + " --identity uav2 > " + foreign_log.string() +
                  " 2> " + foreign_log.string() + ".err &"),
            0);
  // A squatter: it announces another mission on the domain before the
  // launch (a plain launch would yield to it, exit 4); unauthenticated, it
  // must not count.
  ASSERT_EQ(shell(kRogue + " --domain " + std::to_string(domain) + " --mission 0bad --seconds 8 > /dev/null 2>&1 &"), 0);
  const fs::path out = kWork / "outsiders";
  ASSERT_EQ(shell(run_local(scenario("paper-outsiders", 20), out,
                            "--domain " + std::to_string(domain) + " --mission 5eed --security " + keys.string())),
            0);
  const auto r = results(out);
  EXPECT_EQ(r["steps"], 20) << "a forged stop ended the mission";
  EXPECT_EQ(r["comms"]["messages_dropped"], 0) << "a sample of an outsider arrived";
  EXPECT_EQ(r["threat_map_changes"], 0);
  EXPECT_TRUE(r["lost_uavs"].empty());
  // Until both outsiders have finished and said what they heard.
  for (int i = 0; i < 150; ++i) {
    if (file_text(plain_log).find("rogue: received") != std::string::npos &&
        file_text(foreign_log).find("rogue: received") != std::string::npos)
      break;
    shell("sleep 0.1");
  }
  for (const fs::path& log : {plain_log, foreign_log}) {
    const std::string text = file_text(log);
    EXPECT_NE(text.find("bad samples published"), std::string::npos) << log << ": " << text;
    EXPECT_NE(text.find("rogue: received 0 states of uav2"), std::string::npos) << log << ": " << text;
  }
}

// Insiders hold a valid identity but may write only what their signed
// permissions grant: uav2 neither another UAV's topics nor the ground
// station's, and it may read the other UAVs' rounds; the ground
// station's identity may write formation/* (the control: the check can tell
// the two apart) and no UAV's topics.
TEST(Security, AnIdentityWritesOnlyTheTopicsItsPermissionsGrant) {
  const fs::path keys = keystore("keys-insiders");
  const int domain = 81 + (static_cast<int>(::getpid()) % 20);
  // The rogue's verdicts only (stdout): it sends Fast DDS's own log, which
  // writes from another thread in pieces, to stderr (rogue_publisher.cpp).
  const auto refusals = [&](const std::string& identity) {
    const fs::path log = kWork / ("insider-" + identity + ".log");
    EXPECT_EQ(shell(kRogue + " --domain " + std::to_string(domain) + " --victim 3 --seconds 1 --security " +
                    keys.string() + " --identity " + identity + " > " + log.string() + " 2> " + log.string() + ".err"),
              0);
    return file_text(log);
  };
  const std::string uav2 = refusals("uav2");
  for (const char* topic : {"uav/state of uav3:", "uav/round of uav3:", "formation/threats:"})
    EXPECT_NE(uav2.find(std::string("rogue: refused ") + topic), std::string::npos) << topic << "\n" << uav2;
  // It may read UAV 3's rounds (each sample reaches only the readers it
  // names: the writer filters; docs/security.md says what that means).
  EXPECT_EQ(uav2.find("rogue: refused reading uav/round:"), std::string::npos) << uav2;
  const std::string station = refusals("ground_station");
  for (const char* topic : {"uav/state of uav3:", "uav/round of uav3:"})
    EXPECT_NE(station.find(std::string("rogue: refused ") + topic), std::string::npos) << topic << "\n" << station;
  EXPECT_NE(station.find("rogue: refused reading uav/round:"), std::string::npos) << station;
  EXPECT_EQ(station.find("rogue: refused formation/threats"), std::string::npos) << station;
  // The observer (keystore.sh issue DIR observer) reads every topic, the
  // rounds included, and may write none.
  EXPECT_EQ(shell(std::string(FORMATION_KEYSTORE) + " issue " + keys.string() + " observer > " +
                  (kWork / "observer-issue.log").string() + " 2>&1"),
            0)
      << file_text(kWork / "observer-issue.log");
  const std::string observer = refusals("observer");
  for (const char* topic : {"uav/state of uav3:", "uav/round of uav3:", "formation/threats:"})
    EXPECT_NE(observer.find(std::string("rogue: refused ") + topic), std::string::npos) << topic << "\n" << observer;
  EXPECT_EQ(observer.find("rogue: refused reading"), std::string::npos) << observer;
  // A UAV's identity may write its own topics.
  const fs::path own = kWork / "insider-own.log";
  EXPECT_EQ(shell(kRogue + " --domain " + std::to_string(domain) + " --victim 2 --seconds 1 --security " + keys.string() +
                  " --identity uav2 > " + own.string() + " 2> " + own.string() + ".err"),
            0);
  EXPECT_EQ(count(file_text(own), "rogue: refused uav/state of uav2"), 0) << file_text(own);
  EXPECT_EQ(count(file_text(own), "rogue: refused uav/round of uav2"), 0) << file_text(own);
}

// Who wrote it, under DDS Security: uav2's identity may not make a writer
// that speaks for UAV 3 (its permissions grant only the partition uav2),
// and a sample it writes for itself that names UAV 3 is refused by the
// reader (counted, never handed on), while its own are taken.
TEST(Security, AUavCannotSpeakForAnother) {
  namespace dds = formation::dds;
  namespace msg = formation::msg;
  const fs::path keys = keystore("keys-speak-for");
  const int domain = 81 + (static_cast<int>(::getpid()) % 20);
  const dds::MissionId mission = dds::mission_of_text("speak-for " + std::to_string(::getpid()));
  std::atomic<int> as2{0}, as3{0};
  {
    dds::Node reader_node("uav1", dds::default_qos_file(), domain, mission, dds::Transport::kDefault,
                          dds::load_credentials(keys.string(), "uav1"));
    dds::Node forger("uav2", dds::default_qos_file(), domain, mission, dds::Transport::kDefault,
                     dds::load_credentials(keys.string(), "uav2"));
    EXPECT_THROW(forger.writer(dds::state_topic(3)), dds::DdsError);
    auto own = forger.writer(dds::state_topic(2));
    reader_node.reader(dds::state_topic(), [&](const msg::UavState& m) { ++(m.id() == 2 ? as2 : as3); });
    ASSERT_TRUE(eventually([&] { return own->matched() > 0; }, std::chrono::seconds(30))) << "no handshake";
    msg::UavState m;
    m.recipients("*");
    for (int k = 0; k < 5; ++k) {
      m.step(k);
      m.id(3);
      ASSERT_TRUE(own->write(m));
      m.id(2);
      ASSERT_TRUE(own->write(m));
    }
    ASSERT_TRUE(eventually([&] { return as2 == 5; })) << as2 << " of UAV 2's own samples arrived";
    EXPECT_EQ(as3, 0) << "a sample uav2 wrote naming UAV 3 was taken";
    EXPECT_EQ(reader_node.misattributed_samples(), 5u);
  }
}

// A keystore that is missing, tampered with, expired, or holding another
// CA's identity is refused at start (exit 2, the file and the reason), by
// every program and by the launcher, before anything runs.
TEST(Security, BadKeystoresAreRefusedAtStart) {
  const fs::path keys = keystore("keys-bad"), foreign = keystore("keys-bad-foreign");
  const std::string file = scenario("paper-bad-keys", 10).string();
  const fs::path log = kWork / "bad-keys.log";
  const auto agent = [&](const fs::path& dir, int id = 1) {
    return shell(kAgent + " --scenario " + file + " --id " + std::to_string(id) + " --check --security " + dir.string() +
                 " > " + log.string() + " 2>&1");
  };
  EXPECT_EQ(agent(keys), 0) << file_text(log);

  EXPECT_EQ(agent(kWork / "no-such-keystore"), 2);
  EXPECT_NE(file_text(log).find("no keystore directory"), std::string::npos) << file_text(log);

  // Permissions edited after signing: uav2 granting itself every UAV's partition.
  const fs::path tampered = kWork / "keys-tampered";
  fs::remove_all(tampered);
  fs::copy(keys, tampered, fs::copy_options::recursive);
  {
    const fs::path p = tampered / "uav2" / "permissions.p7s";
    const std::string text = file_text(p);
    std::ofstream(p) << std::regex_replace(text, std::regex("<partition>uav2</partition>"), "<partition>*</partition>");
    ASSERT_NE(file_text(p), text);
  }
  EXPECT_EQ(agent(tampered, 2), 2);
  EXPECT_NE(file_text(log).find("permissions's signature does not verify"), std::string::npos) << file_text(log);
  EXPECT_NE(file_text(log).find("uav2/permissions.p7s"), std::string::npos) << file_text(log);

  // An identity that expired yesterday (issued for a day in 2020).
  const fs::path expired = kWork / "keys-expired";
  fs::remove_all(expired);
  fs::copy(keys, expired, fs::copy_options::recursive);
  ASSERT_EQ(shell(kKeystoreScript + " issue " + expired.string() +
                  " uav1 --not-before 20200101000000Z --not-after 20200102000000Z > /dev/null"),
            0);
  EXPECT_EQ(agent(expired), 2);
  EXPECT_NE(file_text(log).find("expired on Jan  2 00:00:00 2020"), std::string::npos) << file_text(log);

  // Another CA's identity for uav1 in this keystore.
  const fs::path mixed = kWork / "keys-mixed";
  fs::remove_all(mixed);
  fs::copy(keys, mixed, fs::copy_options::recursive);
  for (const char* f : {"cert.pem", "key.pem"})
    fs::copy_file(foreign / "uav1" / f, mixed / "uav1" / f, fs::copy_options::overwrite_existing);
  EXPECT_EQ(agent(mixed), 2);
  EXPECT_NE(file_text(log).find("not issued by the keystore's CA"), std::string::npos) << file_text(log);

  // The launcher checks every identity first: nothing starts, nothing is written.
  const fs::path out = kWork / "bad-keys-out";
  EXPECT_EQ(shell(run_local(file, out, "--security " + mixed.string()) + " > " + log.string() + " 2>&1"), 2);
  EXPECT_FALSE(fs::exists(out / "results.json"));
  EXPECT_NE(file_text(log).find("uav1/cert.pem"), std::string::npos) << file_text(log);
  EXPECT_NE(shell("pgrep -f '[u]av_agent --scenario " + file + "' > /dev/null"), 0) << "an agent was left running";

  // keystore.sh itself: an existing keystore is never overwritten; a UAV
  // named twice is refused; neither leaves a half-made keystore.
  EXPECT_EQ(shell(kKeystoreScript + " create " + keys.string() + " 1 2 > " + log.string() + " 2>&1"), 2);
  EXPECT_TRUE(fs::exists(keys / "uav6" / "cert.pem"));
  const fs::path twice = kWork / "keys-twice";
  fs::remove_all(twice);
  EXPECT_EQ(shell(kKeystoreScript + " create " + twice.string() + " 1 2 1 > " + log.string() + " 2>&1"), 2);
  EXPECT_NE(file_text(log).find("UAV 1 named twice"), std::string::npos) << file_text(log);
  EXPECT_FALSE(fs::exists(twice));
}

}  // namespace
