// uav_agent --scenario FILE --id K [--lockstep | --realtime]
//
// One UAV of the formation as its own process: owns its simulated vehicle,
// solves its local subproblem with the interior-point solver every round,
// and exchanges state, plan and dual prices with the UAVs it can hear over
// Fast DDS (docs/distributed.md). The threat map comes from the ground
// station over DDS, like the commands (step, stop, kill, cut, restore).
// Exit codes: 0 done (or killed by command), 2 bad input, 1 failure.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>
#include <thread>

#include "formation/dds/conversions.h"
#include "formation/dds/node.h"
#include "formation/model/formation_problem.h"
#include "formation/model/problem_builder.h"
#include "formation/model/scenario.h"
#include "formation/model/vehicle.h"
#include "formation/solver/interior_point_solver.h"
#include "mailbox.h"
#include "reference_mission.h"

namespace {

using namespace formation;
using Clock = std::chrono::steady_clock;
using agent::Heard;
using agent::Stamp;
using formation::dds::finite;
using formation::dds::from_msg;
using formation::dds::to_msg;

std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted = true; }

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Options {
  std::string scenario;
  int id = 0;
  bool realtime = false;
  int domain = 0;
  std::string qos = FORMATION_DEFAULT_QOS_FILE;
  int rounds = 3;
  int timeout_ms = 2000;
};

// A neighbour's plan as of `step`: a plan computed `lag` steps ago loses its
// first `lag` stages and is extrapolated at the end.
model::Plan plan_at(const msg::PredictedPlan& m, int step, double dt) {
  model::Plan received, plan;
  for (const auto& v : m.positions()) received.positions.push_back(from_msg(v));
  const int lag = std::max(0, step - m.step());
  model::VehicleState unused;
  for (size_t k = 0; k < received.positions.size(); ++k)
    plan.positions.push_back(model::planned_position(received, static_cast<int>(k) + lag, unused, dt));
  return plan;
}

class UavAgent {
 public:
  UavAgent(const model::Scenario& scenario, const Options& options)
      : s_(scenario), opt_(options), self_(scenario.uav_index(options.id)),
        node_("uav" + std::to_string(options.id), options.qos, options.domain),
        solver_(reference::solver_settings_for(scenario)) {
    const int n = static_cast<int>(s_.uavs.size());
    for (const auto& uav : s_.uavs) states_.push_back(model::initial_state(uav));
    for (int u = 0; u < n; ++u) plans_.push_back(model::extrapolate(states_[u], 0, s_.time.horizon, s_.time.dt));
    const int id = options.id;
    node_.set_minimum_deadline(3.0 * s_.time.dt);
    state_w_ = node_.make_writer<msg::UavState, msg::UavStatePubSubType>(formation::dds::state_topic(id), "stream_writer");
    plan_w_ = node_.make_writer<msg::PredictedPlan, msg::PredictedPlanPubSubType>(formation::dds::plan_topic(id), "stream_writer");
    prices_w_ = node_.make_writer<msg::DualPrices, msg::DualPricesPubSubType>(formation::dds::prices_topic(id), "stream_writer");
    for (const auto& uav : s_.uavs) {
      if (uav.id == id) continue;
      const int other = uav.id;
      state_readers_[other] = node_.make_reader<msg::UavState, msg::UavStatePubSubType>(
          formation::dds::state_topic(other), "stream_reader", [this, other](const msg::UavState& m) {
            if (valid(m, other)) mail_.put_state(m);
          });
      node_.make_reader<msg::PredictedPlan, msg::PredictedPlanPubSubType>(
          formation::dds::plan_topic(other), "stream_reader", [this, other](const msg::PredictedPlan& m) {
            if (valid(m, other)) mail_.put_plan(m);
          });
      node_.make_reader<msg::DualPrices, msg::DualPricesPubSubType>(
          formation::dds::prices_topic(other), "stream_reader", [this, other](const msg::DualPrices& m) {
            if (valid(m, other)) mail_.put_prices(m);
          });
    }
    node_.make_reader<msg::Threat, msg::ThreatPubSubType>(
        formation::dds::kThreatTopic, "latched_reader", [this](const msg::Threat& m) {
          const auto parsed = formation::dds::from_msg(m);
          if (!parsed.threat) {
            // Said a few times, then only counted: a flood must not flood the log.
            if (++rejected_threats_ <= 3)
              std::fprintf(stderr, "uav %d: threat sample refused: %s%s\n", opt_.id, parsed.error.c_str(),
                           rejected_threats_ == 3 ? " (further refusals only counted)" : "");
            ++rejected_;
            return;
          }
          mail_.put_threat(m);
        });
    command_reader_ = node_.make_reader<msg::Command, msg::CommandPubSubType>(
        formation::dds::kCommandTopic, "latched_reader", [this](const msg::Command& c) { mail_.put_command(c); });
  }

  int run() {
    if (!wait_for_peers()) return g_interrupted ? 130 : 1;
    const int steps = s_.time.steps();
    for (int step = 0; step < steps; ++step) {
      if (g_interrupted) return 130;
      const auto wait_start = Clock::now();
      if (opt_.realtime) {
        std::this_thread::sleep_until(step_start(step));
        if (mail_.stopped()) return 0;
      } else {
        // The ground station drives time; it may have stopped (end or
        // Ctrl-C), or be gone: its writer's liveliness lapses within 1 s.
        const auto silent_since = Clock::now();
        while (!mail_.wait_for_step(step, Clock::now() + std::chrono::milliseconds(200))) {
          if (mail_.stopped() || g_interrupted) return mail_.stopped() ? 0 : 130;
          const bool gone = ground_station_lost();
          if (gone || Clock::now() - silent_since > std::chrono::seconds(60)) {
            std::fprintf(stderr, "uav %d: ground station %s before step %d; stopping\n", opt_.id,
                         gone ? "lost" : "silent for 60 s", step);
            return 1;
          }
        }
      }
      wait_s_ += seconds_since(wait_start);
      apply_commands(step);
      if (killed_) {
        std::fprintf(stderr, "uav %d: lost by ground-station command at step %d, leaving the formation\n", opt_.id,
                     step);
        return 0;
      }
      apply_threats();
      if (!fly_step(step)) return 1;
    }
    return 0;
  }

 private:
  template <class M>
  bool valid(const M& m, int sender) {
    if (m.id() != sender) return ++rejected_, false;  // a sample claiming another id is dropped
    return true;
  }
  bool valid(const msg::UavState& m, int sender) {
    if (m.id() != sender || !finite(m.position()) || !std::isfinite(m.heading()) || !std::isfinite(m.speed()) ||
        !std::isfinite(m.omega()) || !std::isfinite(m.vz()))
      return ++rejected_, false;
    return true;
  }
  bool valid(const msg::PredictedPlan& m, int sender) {
    if (m.id() != sender || static_cast<int>(m.positions().size()) != s_.time.horizon) return ++rejected_, false;
    for (const auto& p : m.positions())
      if (!finite(p)) return ++rejected_, false;
    return true;
  }
  bool valid(const msg::DualPrices& m, int sender) {
    if (m.id() != sender) return ++rejected_, false;
    for (const auto& c : m.couplings()) {
      if (c.price().size() != c.share().size() || c.kind() > 1) return ++rejected_, false;
      for (double v : c.price())
        if (!std::isfinite(v) || v < 0) return ++rejected_, false;
      for (double v : c.share())
        if (!std::isfinite(v) || v <= 0 || v >= 1) return ++rejected_, false;
    }
    return true;
  }

  // Real time: step k starts at the ground station's epoch + k dt of the
  // system clock (shared across machines when their clocks are synchronised).
  Clock::time_point step_start(int step) const {
    const auto sys_now = std::chrono::system_clock::now();
    const auto start = std::chrono::system_clock::time_point(std::chrono::nanoseconds(epoch_ns_)) +
                       std::chrono::duration_cast<std::chrono::system_clock::duration>(
                           std::chrono::duration<double>(step * s_.time.dt));
    return Clock::now() + std::chrono::duration_cast<Clock::duration>(start - sys_now);
  }

  // Announces itself (hello, step −1) once every writer has matched its
  // readers, until the ground station starts step 0 (lockstep) or sends
  // the start epoch (real time).
  bool wait_for_peers() {
    const int n = static_cast<int>(s_.uavs.size());
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    while (state_w_->matched() < n || plan_w_->matched() < n - 1 || prices_w_->matched() < n - 1) {
      if (Clock::now() > deadline || g_interrupted || mail_.stopped()) {
        std::fprintf(stderr, "uav %d: peers not discovered within 60 s\n", opt_.id);
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    while (true) {
      if (Clock::now() > deadline || g_interrupted || mail_.stopped()) return false;
      if (ground_station_lost()) {
        std::fprintf(stderr, "uav %d: ground station lost before the start; stopping\n", opt_.id);
        return false;
      }
      publish_state(-1, 0, {});
      const auto poll = Clock::now() + std::chrono::milliseconds(100);
      if (opt_.realtime) {
        if (const auto epoch = mail_.wait_for_epoch(poll)) {
          epoch_ns_ = *epoch;
          return true;
        }
      } else if (mail_.wait_for_step(0, poll)) {
        return true;
      }
    }
  }

  void apply_commands(int step) {
    for (const auto& c : mail_.take_commands(step)) {
      if (c.kind == "kill" && !c.uavs.empty()) {
        if (c.uavs[0] == opt_.id) killed_ = true;
        else dead_.insert(c.uavs[0]);
      } else if ((c.kind == "cut" || c.kind == "restore") && c.uavs.size() == 2) {
        const int a = c.uavs[0], b = c.uavs[1];
        const int other = a == opt_.id ? b : b == opt_.id ? a : -1;
        if (other < 0) continue;
        if (c.kind == "cut") cut_.insert(other);
        else cut_.erase(other);
      }
    }
  }

  // The ground station's threat map replaces the file's, in its order.
  void apply_threats() {
    auto map = mail_.threats_if_changed();
    if (!map) return;
    std::vector<std::pair<int, model::Threat>> ordered;
    for (const auto& m : *map) {
      const auto parsed = formation::dds::from_msg(m);
      if (parsed.threat) ordered.emplace_back(m.order(), *parsed.threat);
    }
    std::sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    s_.threats.clear();
    for (auto& [order, threat] : ordered) s_.threats.push_back(std::move(threat));
    previous_.reset();  // the rows changed: a cold start is cheaper than mapping
  }

  bool publish(auto& writer, const auto& sample) {
    const auto t0 = Clock::now();
    const bool ok = writer->write(sample);
    if (ok) ++sent_;
    publish_s_ += seconds_since(t0);
    return ok;
  }

  void publish_state(int step, int round, const model::Control& applied) {
    msg::UavState m;
    const model::VehicleState& v = states_[self_];
    m.id(opt_.id);
    m.step(step);
    m.round(round);
    m.sim_time(std::max(0, step) * s_.time.dt);
    m.position(to_msg(v.position()));
    m.heading(v.pose[3]);
    m.speed(round < 0 ? applied.v : v.speed);
    m.omega(applied.omega);
    m.vz(applied.vz);
    m.role(model::to_string(s_.uavs[self_].role));
    m.alive(v.alive);
    for (const auto& [other, d] : link_table_) {
      msg::LinkEntry e;
      e.neighbour(other);
      e.distance(d);
      e.usable(true);
      m.links().push_back(e);
    }
    m.sent(sent_ + 1);
    m.received(mail_.received());
    m.dropped(dropped_ + rejected_);
    m.misses(misses_);
    m.mean_age_s(age_n_ ? age_sum_ / age_n_ : 0.0);
    m.solve_ms(last_solve_ms_);
    m.solver_status(last_status_);
    m.solve_s(solve_s_);
    m.wait_s(wait_s_);
    m.publish_s(publish_s_);
    m.bytes_sent(bytes_sent());
    publish(state_w_, m);
  }

  unsigned long long bytes_sent() const {
    return state_w_->bytes_written() + plan_w_->bytes_written() + prices_w_->bytes_written();
  }

  void publish_plan_and_prices(int step, int round) {
    msg::PredictedPlan plan;
    plan.id(opt_.id);
    plan.step(step);
    plan.round(round);
    for (const auto& p : plans_[self_].positions) plan.positions().push_back(to_msg(p));
    publish(plan_w_, plan);
    msg::DualPrices prices;
    prices.id(opt_.id);
    prices.step(step);
    prices.round(round);
    for (const auto& [key, sigma] : shares_) {
      msg::CouplingPrice c;
      c.other(key.other_id);
      c.kind(key.kind == model::RowKind::kHalfSpace ? 0 : 1);
      const auto it = own_prices_.find(key);
      c.price(it != own_prices_.end() ? it->second : std::vector<double>(sigma.size(), 0.0));
      c.share(sigma);
      prices.couplings().push_back(c);
    }
    publish(prices_w_, prices);
  }

  // The ground station's command writer was alive and is not any more.
  bool ground_station_lost() const {
    return command_reader_->ever_alive() && command_reader_->alive_writers() == 0;
  }

  // A UAV whose DDS writer lost liveliness (process gone, radio silent for
  // the lease) is not waited for.
  bool silent(int id) const {
    const auto it = state_readers_.find(id);
    return it != state_readers_.end() && it->second->ever_alive() && it->second->alive_writers() == 0;
  }

  // Waits until every UAV in `who` has published its data of (step, round)
  // (state at round 0, plan and prices at every round), or the deadline
  // passes; what is missing is then replaced by older data.
  void wait_round(int step, int round, const std::set<int>& who, Clock::time_point deadline) {
    const auto t0 = Clock::now();
    const Stamp want = Stamp::of(step, round);
    mail_.wait_until(deadline, [&](const std::map<int, Heard>& heard) {
      for (int id : who) {
        if (silent(id)) continue;
        const auto it = heard.find(id);
        if (it == heard.end()) return false;
        const Heard& h = it->second;
        if (round == 0 && !h.states.reached(Stamp::of(step, 0))) return false;
        if (!h.plans.reached(want) || !h.prices.reached(want)) return false;
      }
      return true;
    });
    wait_s_ += seconds_since(t0);
  }

  Clock::time_point round_deadline(int step, int round) const {
    if (!opt_.realtime) return Clock::now() + std::chrono::milliseconds(opt_.timeout_ms);
    // Real time: the exchange must end within 80 % of the period.
    return step_start(step) + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                                  0.8 * s_.time.dt * (round + 1) / opt_.rounds));
  }

  bool fly_step(int step) {
    const double dt = s_.time.dt;
    const double t = step * dt;
    std::set<int> expected;
    for (const auto& uav : s_.uavs)
      if (uav.id != opt_.id && !dead_.count(uav.id)) expected.insert(uav.id);
    publish_state(step, 0, {});
    publish_plan_and_prices(step, 0);
    wait_round(step, 0, expected, round_deadline(step, 0));

    // The radio: only UAVs within comm range over links not cut are heard;
    // the rest of their samples of this step are discarded.
    std::vector<int> neighbours, unheard;
    link_table_.clear();
    const Eigen::Vector3d here = states_[self_].position();
    mail_.with_heard([&](const std::map<int, Heard>& heard) {
      for (const auto& [id, h] : heard) {
        const int u = s_.uav_index(id);
        const msg::UavState* st = h.states.at_or_before(Stamp::of(step, 0));
        if (u < 0 || u == self_ || !st || dead_.count(id) || silent(id)) continue;
        const Eigen::Vector3d there = from_msg(st->position());
        const double d = (there - here).norm();
        if (d > s_.safety.comm_range || !st->alive() || cut_.count(id)) {
          unheard.push_back(id);
          continue;
        }
        if (st->step() != step || st->round() != 0) ++misses_;
        states_[u].pose << there, st->heading();
        states_[u].speed = st->speed();
        states_[u].alive = st->alive();
        link_table_[id] = d;
        neighbours.push_back(u);
      }
      return 0;
    });
    std::sort(neighbours.begin(), neighbours.end());

    model::Plan own = plans_[self_];
    for (int round = 1; round <= opt_.rounds; ++round) {
      // Exactly the neighbours' round − 1 (or, if late, their newest older data).
      const Stamp want = Stamp::of(step, round - 1);
      std::map<model::CouplingKey, std::vector<double>> theirs;
      mail_.with_heard([&](const std::map<int, Heard>& heard) {
        for (int u : neighbours) {
          const auto it = heard.find(s_.uavs[u].id);
          if (it == heard.end()) continue;
          const Heard& h = it->second;
          const msg::PredictedPlan* plan = h.plans.at_or_before(want);
          if (plan) plans_[u] = plan_at(*plan, step, dt);
          if (!plan || plan->step() != step || plan->round() != round - 1) ++misses_;
          age_sum_ += std::chrono::duration<double>(Clock::now() - h.received).count();
          ++age_n_;
          const msg::DualPrices* prices = h.prices.at_or_before(want);
          if (round > 1 && prices)
            for (const auto& c : prices->couplings())
              if (c.other() == opt_.id)
                theirs[model::CouplingKey{s_.uavs[u].id, c.kind() == 0 ? model::RowKind::kHalfSpace
                                                                       : model::RowKind::kBall}] = c.price();
        }
        return 0;
      });
      // Price update with the prices both sides published after round − 1.
      if (round > 1) model::update_shares(shares_, own_prices_, theirs);

      const auto solve_start = Clock::now();
      model::WorldSnapshot world{&s_, t, states_, plans_};
      auto problem = std::make_unique<model::FormationProblem>(
          model::build_local(world, self_, neighbours, own, shares_, model::Policy::kFormation));
      solver::PrimalDualPoint warm;
      if (previous_) warm = model::map_warm_start(*previous_, previous_solution_, *problem, round == 1 ? 1 : 0);
      const auto result = solver_.solve(*problem, previous_ ? &warm : nullptr);
      last_solve_ms_ = result.timings.total_s * 1e3;
      const bool ok = reference::plan_usable(result);
      last_status_ = solver::succeeded(result.status) ? 0 : ok ? 1 : 2;
      if (ok) {
        own = model::plan_of(*problem, result.solution.x, 0, t);
        own_prices_ = model::coupling_prices(*problem, result.solution);
        previous_ = std::move(problem);
        previous_solution_ = result.solution;
      } else {
        previous_.reset();
      }
      plans_[self_] = own;
      solve_s_ += seconds_since(solve_start);
      if (round < opt_.rounds) {
        std::set<int> who;
        for (int u : neighbours) who.insert(s_.uavs[u].id);
        publish_plan_and_prices(step, round);
        wait_round(step, round, who, round_deadline(step, round));
      }
    }
    // What the radio lost this step (the samples that arrived by now).
    mail_.with_heard([&](const std::map<int, Heard>& heard) {
      for (int id : unheard) {
        const Heard& h = heard.at(id);
        dropped_ += h.states.count_step(step) + h.plans.count_step(step) + h.prices.count_step(step);
      }
      return 0;
    });
    // Fly the first control of the plan; report what was flown.
    const model::Control c = model::saturate(own.controls.front(), states_[self_], s_.limits);
    publish_state(step, -1, c);
    states_[self_] = model::step(states_[self_], c, dt);
    plans_[self_] = model::shift_plan(own, dt);
    model::shift_shares(shares_);
    return true;
  }

  model::Scenario s_;  // the threats are the ground station's map, not the file's
  Options opt_;
  int self_;
  std::atomic<unsigned long long> rejected_{0}, rejected_threats_{0};
  // Declared before the node: DDS threads write into it until the node is gone.
  agent::Mailbox mail_;
  formation::dds::Node node_;
  solver::InteriorPointSolver solver_;
  std::unique_ptr<formation::dds::Writer<msg::UavState>> state_w_;
  std::unique_ptr<formation::dds::Writer<msg::PredictedPlan>> plan_w_;
  std::unique_ptr<formation::dds::Writer<msg::DualPrices>> prices_w_;
  std::map<int, formation::dds::Reader<msg::UavState>*> state_readers_;
  formation::dds::Reader<msg::Command>* command_reader_ = nullptr;
  std::vector<model::VehicleState> states_;
  std::vector<model::Plan> plans_;
  model::CouplingShares shares_;
  std::map<model::CouplingKey, std::vector<double>> own_prices_;
  std::unique_ptr<model::FormationProblem> previous_;
  solver::PrimalDualPoint previous_solution_;
  std::map<int, double> link_table_;
  std::set<int> dead_, cut_;
  bool killed_ = false;
  long long epoch_ns_ = 0;
  unsigned long long sent_ = 0, dropped_ = 0, misses_ = 0;
  double solve_s_ = 0, wait_s_ = 0, publish_s_ = 0;
  double age_sum_ = 0, last_solve_ms_ = 0;
  long age_n_ = 0;
  int last_status_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"One UAV of the formation: local solver + DDS exchange"};
  Options opt;
  bool lockstep = false;
  app.add_option("--scenario", opt.scenario, "scenario YAML file")->required();
  app.add_option("--id", opt.id, "this UAV's id in the scenario")->required();
  auto* ls = app.add_flag("--lockstep", lockstep, "the ground station drives time (default)");
  app.add_flag("--realtime", opt.realtime, "run on the wall clock with period dt")->excludes(ls);
  app.add_option("--domain", opt.domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--qos", opt.qos, "QoS profiles XML")->check(CLI::ExistingFile);
  app.add_option("--rounds", opt.rounds, "exchange rounds per control step")->check(CLI::Range(1, 50));
  app.add_option("--timeout-ms", opt.timeout_ms, "lockstep: wait per round before falling back")
      ->check(CLI::Range(1, 600000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  formation::model::Scenario scenario;
  try {
    scenario = formation::model::load_scenario(opt.scenario);
  } catch (const formation::model::ScenarioError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  if (scenario.uav_index(opt.id) < 0) {
    std::cerr << "error: " << opt.scenario << ": uavs: no UAV with id " << opt.id << "\n";
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    UavAgent agent(scenario, opt);
    return agent.run();
  } catch (const std::exception& e) {
    std::cerr << "uav " << opt.id << ": error: " << e.what() << "\n";
    return 1;
  }
}
