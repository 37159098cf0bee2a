#include "formation/planning/step_runner.h"

#include <algorithm>
#include <chrono>

namespace formation::planning {

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

double StepReport::solve_ms() const {
  double ms = 0;
  for (const RoundReport& r : rounds) ms += r.solve_ms;
  return ms;
}

StepRunner::StepRunner(LocalPlanner& planner, Exchange& exchange, const mission::Radio& radio)
    : planner_(planner), exchange_(exchange), radio_(radio) {}

void StepRunner::start(int step, RoundLimits limits, bool send_last) {
  step_ = step;
  limits_ = limits;
  round_ = 0;
  send_last_ = send_last;
  report_ = StepReport{};
  report_.step = step;
  phase_ = Phase::kOpen;
}

bool StepRunner::advance() {
  switch (phase_) {
    case Phase::kOpen:
      open();
      phase_ = Phase::kBegin;
      break;
    case Phase::kBegin:
      begin();
      phase_ = limits_.max > 0 ? Phase::kRound : Phase::kFly;
      break;
    case Phase::kRound:
      if (plan(++round_)) phase_ = Phase::kFly;
      break;
    case Phase::kFly:
      fly();
      phase_ = Phase::kDone;
      break;
    case Phase::kDone:
      break;
  }
  return phase_ != Phase::kDone;
}

std::set<int> StepRunner::state_scope(int step) const {
  std::set<int> scope;
  for (const auto& uav : planner_.scenario().uavs)
    if (uav.id != planner_.id() && !radio_.is_dead(uav.id) && planner_.exchanges_state(uav.id, step))
      scope.insert(uav.id);
  return scope;
}

StateMessage StepRunner::hello() const {
  StateMessage hello;
  hello.id = planner_.id();
  hello.step = -1;
  hello.position = planner_.state().position();
  hello.heading = planner_.state().pose[3];
  hello.speed = planner_.state().speed;
  return hello;
}

Exchange::Keep StepRunner::kept_by_radio() const {
  // The hello (step −1) is the handshake before the start, which a mission
  // does not begin without: the radio's loss is the flight's. A UAV whose
  // hello were lost to a neighbour would be unknown to it, uncoupled, and
  // the two would plan their first steps as strangers (docs/faults.md).
  return [this](int sender, mission::Channel channel, Stamp at) {
    return at.step < 0 || !radio_.drops(planner_.id(), sender, channel, at.step, at.round);
  };
}

void StepRunner::open() {
  const std::set<int> scope = state_scope(step_);
  const LocalPlanner::Round0 r0 = planner_.open_step(step_);
  exchange_.send_state(r0.state, model::Control{}, scope);
  exchange_.await(Awaited::kStates, Stamp::of(step_, 0), scope);
}

void StepRunner::begin() {
  // The newest state of everyone alive at or before round 0; the radio
  // inside the planner decides who is heard.
  std::map<int, StateMessage> states = exchange_.states(Stamp::of(step_, 0), kept_by_radio());
  std::erase_if(states, [&](const auto& entry) { return radio_.is_dead(entry.first); });
  report_.unheard = planner_.begin_step(states, radio_);
  report_.heard = planner_.heard();
  report_.heard_other_epoch = planner_.heard_other_epoch();
  report_.recipients = static_cast<int>(planner_.recipients().size());
  for (const auto& [id, distance] : report_.heard) {
    const StateMessage& st = states.at(id);
    if (st.step != step_ || st.round != 0) ++report_.state_misses;
  }
  telemetry_.state_misses += report_.state_misses;
  // Round 0's plan and prices (fixed by open_step) go out once the planner
  // knows whom to send them to; the couplings' senders are awaited.
  exchange_.send_round(planner_.plan_message(), planner_.price_message(), planner_.recipients());
  ++report_.rounds_sent;
  exchange_.await(Awaited::kPlansAndPrices, Stamp::of(step_, 0), planner_.awaited());
}

bool StepRunner::plan(int round) {
  // Exactly the neighbours' round − 1 (or, if late, their newest older data).
  const std::map<int, RoundInputs> inputs =
      exchange_.rounds(planner_.awaited(), Stamp::of(step_, round - 1), kept_by_radio());
  std::map<int, NeighbourRound> heard;
  for (const auto& [id, in] : inputs) {
    NeighbourRound& n = heard[id];
    if (in.plan) n.plan = &*in.plan;
    if (in.prices) n.prices = &*in.prices;
  }
  const auto t0 = Clock::now();
  report_.rounds.push_back(planner_.plan_round(round, heard));
  const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  report_.plan_s += seconds;
  telemetry_.add(report_.rounds.back(), seconds);
  const bool capped = round >= limits_.max;
  const bool last = capped || (limits_.until_settled && round >= limits_.min && planner_.may_end_step());
  // Before the cap, neighbours may plan on: the last plan goes out marked
  // so, and stands for their later rounds.
  if (last && !capped) planner_.end_step();
  if (!capped || send_last_) {
    exchange_.send_round(planner_.plan_message(), planner_.price_message(), planner_.recipients());
    ++report_.rounds_sent;
  }
  if (!last) exchange_.await(Awaited::kPlansAndPrices, Stamp::of(step_, round), planner_.awaited());
  return last;
}

void StepRunner::fly() {
  report_.before = planner_.state();
  StateMessage end;
  end.id = planner_.id();
  end.step = step_;
  end.round = -1;
  end.epoch = planner_.epoch();
  end.position = report_.before.position();
  end.heading = report_.before.pose[3];
  end.alive = report_.before.alive;
  // The report goes where the next step's round-0 state goes: receivers
  // fall back on it when that state is lost.
  const std::set<int> next = state_scope(step_ + 1);
  report_.applied = planner_.fly();
  telemetry_.last_rounds = static_cast<int>(report_.rounds.size());
  end.speed = report_.applied.v;
  report_.flown = true;
  exchange_.send_state(end, report_.applied, next);
}

void StepRunner::coast(int step) {
  planner_.open_step(step);
  planner_.fly();
}

}  // namespace formation::planning
