// uav_agent --scenario FILE --id K [--lockstep | --realtime]
//
// One UAV of the formation as its own process: owns its simulated vehicle,
// solves its local subproblem with the interior-point solver every round,
// and exchanges state, plan and dual prices with the UAVs it can hear over
// Fast DDS (docs/distributed.md). Exit codes: 0 done, 2 bad input, 1 failure.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>
#include <thread>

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

std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted = true; }

struct Options {
  std::string scenario;
  int id = 0;
  bool realtime = false;
  int domain = 0;
  std::string qos = FORMATION_DEFAULT_QOS_FILE;
  int rounds = 3;
  int timeout_ms = 2000;
};

msg::Vec3 to_msg(const Eigen::Vector3d& p) {
  msg::Vec3 v;
  v.x(p.x());
  v.y(p.y());
  v.z(p.z());
  return v;
}
Eigen::Vector3d from_msg(const msg::Vec3& v) { return {v.x(), v.y(), v.z()}; }
bool finite(const msg::Vec3& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

// A neighbour's plan as of `step`: a plan computed `lag` steps ago loses its
// first `lag` stages and is extrapolated at the end.
model::Plan plan_at(const msg::PredictedPlan& m, int step, double dt) {
  model::Plan plan;
  std::vector<Eigen::Vector3d> pos;
  for (const auto& v : m.positions()) pos.push_back(from_msg(v));
  const int lag = std::max(0, step - m.step());
  model::VehicleState dummy;
  for (size_t k = 0; k < pos.size(); ++k) {
    model::Plan tmp;
    tmp.positions = pos;
    plan.positions.push_back(model::planned_position(tmp, static_cast<int>(k) + lag, dummy, dt));
  }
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
    state_w_ = node_.make_writer<msg::UavState, msg::UavStatePubSubType>(formation::dds::state_topic(id), "stream_writer");
    plan_w_ = node_.make_writer<msg::PredictedPlan, msg::PredictedPlanPubSubType>(formation::dds::plan_topic(id), "stream_writer");
    prices_w_ = node_.make_writer<msg::DualPrices, msg::DualPricesPubSubType>(formation::dds::prices_topic(id), "stream_writer");
    for (const auto& uav : s_.uavs) {
      if (uav.id == id) continue;
      const int other = uav.id;
      node_.make_reader<msg::UavState, msg::UavStatePubSubType>(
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
    node_.make_reader<msg::Command, msg::CommandPubSubType>(
        formation::dds::kCommandTopic, "latched_reader", [this](const msg::Command& c) { mail_.put_command(c); });
  }

  int run() {
    if (!wait_for_peers()) return 1;
    const int steps = s_.time.steps();
    const auto t0 = Clock::now();
    for (int step = 0; step < steps; ++step) {
      if (g_interrupted) return 130;
      if (opt_.realtime) {
        std::this_thread::sleep_until(t0 + std::chrono::duration_cast<Clock::duration>(
                                               std::chrono::duration<double>(step * s_.time.dt)));
      } else {
        // The ground station drives time; it may have stopped (end or Ctrl-C).
        while (!mail_.wait_for_step(step, Clock::now() + std::chrono::milliseconds(200))) {
          if (mail_.stopped() || g_interrupted) return mail_.stopped() ? 0 : 130;
        }
      }
      if (!fly_step(step)) return 1;
    }
    return 0;
  }

 private:
  template <class M>
  bool valid(const M& m, int sender) {
    if (m.id() != sender) return false;  // a sample claiming another id is dropped
    return true;
  }
  bool valid(const msg::UavState& m, int sender) {
    if (m.id() != sender || !finite(m.position()) || !std::isfinite(m.heading()) ||
        !std::isfinite(m.speed()) || s_.uav_index(m.id()) < 0) {
      ++rejected_;
      return false;
    }
    return true;
  }
  bool valid(const msg::PredictedPlan& m, int sender) {
    if (m.id() != sender || s_.uav_index(m.id()) < 0) return ++rejected_, false;
    for (const auto& p : m.positions())
      if (!finite(p)) return ++rejected_, false;
    return true;
  }

  // Announces itself once every writer has matched its readers.
  bool wait_for_peers() {
    const int n = static_cast<int>(s_.uavs.size());
    const auto deadline = Clock::now() + std::chrono::seconds(30);
    while (state_w_->matched() < n || plan_w_->matched() < n - 1 || prices_w_->matched() < n - 1) {
      if (Clock::now() > deadline || g_interrupted) {
        std::cerr << "uav " << opt_.id << ": peers not discovered within 30 s\n";
        return false;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    if (opt_.realtime) return true;
    // Hello (step −1) until the ground station starts step 0.
    while (!mail_.wait_for_step(0, Clock::now() + std::chrono::milliseconds(100))) {
      if (Clock::now() > deadline || g_interrupted || mail_.stopped()) return false;
      publish_state(-1, 0, {});
    }
    return true;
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
    m.mean_age_s(age_n_ ? age_sum_ / age_n_ : 0.0);
    m.solve_ms(last_solve_ms_);
    m.solver_status(last_status_);
    if (state_w_->write(m)) ++sent_;
  }

  void publish_plan_and_prices(int step, int round) {
    msg::PredictedPlan plan;
    plan.id(opt_.id);
    plan.step(step);
    plan.round(round);
    for (const auto& p : plans_[self_].positions) plan.positions().push_back(to_msg(p));
    if (plan_w_->write(plan)) ++sent_;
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
    if (prices_w_->write(prices)) ++sent_;
  }

  // Waits until every UAV in `who` has published its round-`round` data of
  // this step (state at round 0, plan and prices at every round), or the
  // timeout passes; what is missing is then replaced by older data.
  void wait_round(int step, int round, const std::set<int>& who) {
    const auto at_least = [&](int s, int r) { return s > step || (s == step && (r < 0 || r >= round)); };
    const auto deadline = Clock::now() + std::chrono::milliseconds(opt_.timeout_ms);
    mail_.wait_until(deadline, [&](const std::map<int, Heard>& heard) {
      for (int id : who) {
        const auto it = heard.find(id);
        if (it == heard.end()) return false;
        const Heard& h = it->second;
        if (round == 0 && !(h.has_state && h.state.step() >= step)) return false;
        if (!h.has_plan || !at_least(h.plan.step(), h.plan.round())) return false;
        if (!h.has_prices || !at_least(h.prices.step(), h.prices.round())) return false;
      }
      return true;
    });
  }

  bool fly_step(int step) {
    const double dt = s_.time.dt;
    const double t = step * dt;
    std::set<int> expected;
    for (const auto& uav : s_.uavs)
      if (uav.id != opt_.id && !dead_.count(uav.id)) expected.insert(uav.id);
    publish_state(step, 0, {});
    publish_plan_and_prices(step, 0);
    wait_round(step, 0, expected);

    // The radio: only UAVs within comm range over links not cut are heard.
    auto heard = mail_.snapshot();
    std::vector<int> neighbours;
    link_table_.clear();
    const Eigen::Vector3d here = states_[self_].position();
    for (const auto& [id, h] : heard) {
      const int u = s_.uav_index(id);
      if (u < 0 || !h.has_state || dead_.count(id)) continue;
      const Eigen::Vector3d there = from_msg(h.state.position());
      const double d = (there - here).norm();
      if (d > s_.safety.comm_range || !h.state.alive()) {
        ++dropped_;
        continue;
      }
      if (h.state.step() != step || h.state.round() != 0) ++misses_;
      states_[u].pose << there, h.state.heading();
      states_[u].speed = h.state.speed();
      states_[u].alive = h.state.alive();
      link_table_[id] = d;
      neighbours.push_back(u);
    }
    std::sort(neighbours.begin(), neighbours.end());

    model::Plan own = plans_[self_];
    for (int round = 1; round <= opt_.rounds; ++round) {
      heard = mail_.snapshot();
      for (int u : neighbours) {
        const Heard& h = heard[s_.uavs[u].id];
        if (h.has_plan) plans_[u] = plan_at(h.plan, step, dt);
        age_sum_ += std::chrono::duration<double>(Clock::now() - h.received).count();
        ++age_n_;
      }
      if (round > 1) {
        // Price update with the prices both sides published after round − 1.
        std::map<model::CouplingKey, std::vector<double>> theirs;
        for (int u : neighbours) {
          const Heard& h = heard[s_.uavs[u].id];
          if (!h.has_prices) continue;
          for (const auto& c : h.prices.couplings())
            if (c.other() == opt_.id)
              theirs[model::CouplingKey{s_.uavs[u].id, c.kind() == 0 ? model::RowKind::kHalfSpace : model::RowKind::kBall}] =
                  c.price();
        }
        model::update_shares(shares_, own_prices_, theirs);
      }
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
      if (round < opt_.rounds) {
        std::set<int> who;
        for (int u : neighbours) who.insert(s_.uavs[u].id);
        publish_plan_and_prices(step, round);
        wait_round(step, round, who);
      }
    }
    // Fly the first control of the plan; report what was flown.
    const model::Control c = model::saturate(own.controls.front(), states_[self_], s_.limits);
    publish_state(step, -1, c);
    states_[self_] = model::step(states_[self_], c, dt);
    plans_[self_] = model::shift_plan(own, dt);
    model::shift_shares(shares_);
    return true;
  }

  const model::Scenario& s_;
  Options opt_;
  int self_;
  std::atomic<unsigned long long> rejected_{0};
  // Declared before the node: DDS threads write into it until the node is gone.
  agent::Mailbox mail_;
  formation::dds::Node node_;
  solver::InteriorPointSolver solver_;
  std::unique_ptr<formation::dds::Writer<msg::UavState>> state_w_;
  std::unique_ptr<formation::dds::Writer<msg::PredictedPlan>> plan_w_;
  std::unique_ptr<formation::dds::Writer<msg::DualPrices>> prices_w_;
  std::vector<model::VehicleState> states_;
  std::vector<model::Plan> plans_;
  model::CouplingShares shares_;
  std::map<model::CouplingKey, std::vector<double>> own_prices_;
  std::unique_ptr<model::FormationProblem> previous_;
  solver::PrimalDualPoint previous_solution_;
  std::map<int, double> link_table_;
  std::set<int> dead_;
  unsigned long long sent_ = 0, dropped_ = 0, misses_ = 0;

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
  app.add_option("--timeout-ms", opt.timeout_ms, "wait per round before falling back")->check(CLI::Range(1, 600000));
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
