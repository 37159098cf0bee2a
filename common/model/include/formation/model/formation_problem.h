#pragma once
// The formation NLP over a receding horizon of K stages, for one or more
// vehicles (§3 of the seed paper, as interpreted in docs/model.md):
//
//   min  Σ_i ω_i Σ_k [ w_t ‖p_i,k+1 − p_ref‖² + ‖u_i,k‖²_M + w_e E_i,k(p) ]
//   s.t. x_i,k+1 = x_i,k + Δt (v cos ψ, v sin ψ, v_z, ω)     (dynamics)
//        v ∈ [v_min, v_max], |ω| <= ω_max, |v_z| <= climb, |Δv| <= dv_max
//        g1 terrain, g2 radar keep-out, g4 collision, g5 link range
//
// Terrain and keep-out rows are elastic: g(p) <= e with e >= 0 per stage
// and vehicle, and ω_i ρ e in the cost (an exact ℓ1 penalty: e = 0 whenever
// the rows can be met). A threat injected on top of a UAV, or a radar that
// appears with the formation inside it, then leaves a feasible problem
// whose solution leaves the threat as fast as the vehicle can.
//
// Every constraint is one InequalityRow; the problem builders
// (problem_builder.h) decide which rows exist: exact pair rows in the
// centralized problem, their local splits in an agent's problem.
//
// Variables are stage-major, (k·N + i)·8 + [v, ω, v_z, p_x, p_y, p_z, ψ, e],
// the state being x_{k+1}; equalities (k·N + i)·4 + [p_x, p_y, p_z, ψ].

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "formation/model/scenario.h"
#include "formation/model/threat_geometry.h"
#include "formation/solver/nlp_problem.h"

namespace formation::model {

// One optimised vehicle: where it is now and what it should track.
struct PlanVehicle {
  int uav_index = 0;              // into Scenario::uavs
  int id = 0;
  Eigen::Vector4d state0{0, 0, 0, 0};  // p_x, p_y, p_z, ψ at the current time
  double speed0 = 40;             // speed flown over the last step (|Δv| limit)
  double weight = 1;              // ω_i
  std::vector<Eigen::Vector3d> reference;  // p_ref at stages 1..K
};

enum class RowKind : std::uint8_t {
  kSpeedIncrease,  // v_k − v_{k−1} − dv_max                   <= 0
  kSpeedDecrease,  // v_{k−1} − v_k − dv_max                   <= 0
  kTerrain,        // S(p_x, p_y) − p_z / bound − e            <= 0  (g1, bound = h + clearance)
  kKeepOut,        // 1 − ‖p − point‖² / bound² − e            <= 0  (g2)
  kHalfSpace,      // (point·p − bound) / scale                <= 0  (local split of g4)
  kBall,           // (‖p − point‖² / bound² − 1) / scale      <= 0  (a guard's pin or reach ball)
  kLateral,        // ‖(I − a aᵀ)(p − point)‖² / bound² − 1    <= 0  (lateral trust region of a g5 split, a = axis)
  kPairCollision,  // 1 − ‖p_a − p_b‖² / bound²                <= 0  (g4)
  kPairLink,       // ‖p_a − p_b‖² / bound² − 1                <= 0  (g5)
  // (sin α √(‖(I − a aᵀ)u‖² + ε²) + cos α a·u) / (bound scale) <= 0, u = p − point,
  // a = axis, sin α = cone_sin, ε = cone_smoothing: p moves only away from
  // a ball seen from `point` within a half-angle α around a (the polar cone
  // of the directions toward it; a guarded stage, common/planning/coupling.h).
  // ε rounds the apex; the row is then inside the cone, never outside it.
  kAwayCone,
};
const char* to_string(RowKind kind);

// Identifies a row across solves (warm starts match rows by tag and stage):
// a kind and the two ids the row is between (UAV ids, or a UAV id and a
// threat index). The tag's kind names the row's warm-start family, which
// is not always the row's own kind: a link split is a half-space row
// tagged kBall, like the guard ball of the same pair, so a pair that goes
// from guarded to split or back keeps its multipliers.
struct RowTag {
  RowKind kind = RowKind::kKeepOut;
  int a = 0, b = 0;
  auto operator<=>(const RowTag&) const = default;
};

// Which elastic variable a row gives way on (g <= e), if any.
enum class Elastic : std::uint8_t {
  kRigid,
  kOnThreatSlack,    // the vehicle's e of the stage, with its terrain and keep-out rows
  kOnFallbackSlack,  // its fallback slack of the stage (FormationProblem::fallback_slack)
};

struct InequalityRow {
  RowKind kind = RowKind::kKeepOut;
  int stage = 0;        // k: the row constrains x_{k+1} (or v_k)
  int vehicle = 0;      // index into the problem's vehicles
  int other = -1;       // partner vehicle (pair rows)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double bound = 1;
  double scale = 1;     // half-space, ball and away-cone rows: the row's value is divided by it
  int mountain = -1;    // index into FormationProblemData::mountains
  RowTag tag;  // the stage is kept separately
  // A half-space, pair-link, ball or away-cone row made elastic (terrain
  // and keep-out rows always are, on e): the planner's fallback when its
  // split rows cannot all be met (common/planning/round_problem.h), and the
  // joint reference's when its links cannot (common/reference/reference_mission.h).
  Elastic elastic = Elastic::kRigid;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // kLateral: the unit link direction; kAwayCone: toward the ball
  double cone_sin = 0;        // kAwayCone only: sin α
  double cone_smoothing = 0;  // kAwayCone only: ε [m]
};

// Missile exposure cost of vehicle i at stage k (docs/model.md, g3).
struct ExposureTerm {
  int stage = 0;
  // The exposed UAV: a vehicle of the problem, or −1 for a UAV outside it
  // at `exposed`, weighted by `weight` (its ω): a beneficiary's exposure in
  // its shielding jammer's problem (a shield coupled to the jammer).
  int vehicle = 0;
  Eigen::Vector3d exposed = Eigen::Vector3d::Zero();
  double weight = 0;
  Eigen::Vector3d site = Eigen::Vector3d::Zero();
  double range = 0;
  bool has_jammer = false;
  Eigen::Vector3d jammer = Eigen::Vector3d::Zero();  // its planned position at the stage
  int jammer_uav = -1;      // the shielding jammer's scenario index (has_jammer)
  int jammer_vehicle = -1;  // ≥ 0: the shield is at this vehicle's stage position, not at `jammer`
  double cos_aperture = 1;
};

// A missile site's exposure term, its geometry filled in (site, range,
// aperture); stage, UAV and shield are the caller's.
ExposureTerm site_exposure_term(const Threat& site);

// A linear cost gradient·p on vehicle i's position at stage k: a
// neighbour's price on a coupling, priced into a local problem
// (common/planning/coupling.h). Already in cost units: not weighted by ω_i.
struct LinearCost {
  int stage = 0;
  int vehicle = 0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
};

struct FormationProblemData {
  int horizon = 20;
  double dt = 1;
  VehicleLimits limits;
  CostWeights weights;
  EnergyModel energy;  // for weights.energy
  double terrain_buffer = 200;
  std::vector<PlanVehicle> vehicles;
  std::vector<InequalityRow> rows;
  std::vector<ExposureTerm> exposure;
  std::vector<LinearCost> linear_costs;
  std::vector<Threat> mountains;
  Eigen::VectorXd initial_guess;  // optional; else a constant-control rollout
};

class FormationProblem final : public solver::NlpProblem {
 public:
  explicit FormationProblem(FormationProblemData data);

  const FormationProblemData& data() const { return data_; }
  int num_vehicles() const { return static_cast<int>(data_.vehicles.size()); }
  int horizon() const { return data_.horizon; }
  static constexpr int kV = 0, kOmega = 1, kVz = 2, kPx = 3, kPy = 4, kPz = 5, kPsi = 6, kE = 7;
  static constexpr int kVarsPerStage = 8, kEqPerStage = 4;
  int var(int stage, int vehicle) const { return (stage * num_vehicles() + vehicle) * kVarsPerStage; }
  // The fallback slack of a vehicle's stage: one more variable per stage and
  // vehicle after the stage blocks, in problems with rows that give way on
  // it (Elastic::kOnFallbackSlack) and only in them. It keeps a separation
  // apart from e, which the threats' rows (terrain, keep-out) set: a UAV
  // inside a radar's range does not get its separation relaxed for free,
  // nor a separation it gives up relax the terrain. Penalised as e.
  bool has_fallback_slack() const { return has_fallback_slack_; }
  int fallback_slack(int stage, int vehicle) const {
    return data_.horizon * num_vehicles() * kVarsPerStage + stage * num_vehicles() + vehicle;
  }
  // x with every elastic variable (e and the fallback slack) at 0: what the
  // rows' own values are measured at.
  Eigen::VectorXd without_slack(Eigen::VectorXd x) const;
  int eq(int stage, int vehicle) const { return (stage * num_vehicles() + vehicle) * kEqPerStage; }

  // The plan of a vehicle in a solution vector.
  Eigen::Vector3d position(const Eigen::VectorXd& x, int stage, int vehicle) const;
  Eigen::Vector3d control(const Eigen::VectorXd& x, int stage, int vehicle) const;
  // A dynamically consistent rollout of constant control (v0, 0, 0).
  Eigen::VectorXd rollout(const std::vector<double>& speeds) const;
  // Sets every elastic variable `margin` above the violation of its rows at
  // x (a warm start wants it strictly inside; margin 0 gives the exact
  // ℓ1 penalty of the plan, for evaluating it).
  void fit_elastic(Eigen::VectorXd& x, double margin = 1e-3) const;

  solver::ProblemDimensions dimensions() const override;
  void variable_bounds(Eigen::Ref<Eigen::VectorXd> lower,
                       Eigen::Ref<Eigen::VectorXd> upper) const override;
  void initial_point(Eigen::Ref<Eigen::VectorXd> x) const override;
  solver::SparsityPattern equality_jacobian_pattern() const override { return jac_eq_; }
  solver::SparsityPattern inequality_jacobian_pattern() const override { return jac_ineq_; }
  solver::SparsityPattern hessian_pattern() const override { return hess_; }
  bool objective(const Eigen::VectorXd& x, double& value) override;
  bool gradient(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> grad) override;
  bool equalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> h) override;
  bool inequalities(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) override;
  bool equality_jacobian(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> values) override;
  bool inequality_jacobian(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> values) override;
  bool hessian(const Eigen::VectorXd& x, double objective_factor,
               const Eigen::VectorXd& eq_multipliers, const Eigen::VectorXd& ineq_multipliers,
               Eigen::Ref<Eigen::VectorXd> values) override;

  // The objective split per vehicle (tracking + effort + exposure, weighted),
  // without the linear price terms and the exposure of UAVs outside the
  // problem: the formation's own cost.
  double vehicle_objective(const Eigen::VectorXd& x, int vehicle) const;

 private:
  void build_patterns();
  double stage_energy(double v) const;  // weights.energy's term and its v-derivatives
  double stage_energy_dv(double v) const;
  double stage_energy_dv2(double v) const;
  // An exposure term's two positions at x (each a variable or data), its
  // value there, and the ω it is weighted by.
  Eigen::Vector3d exposed_position(const Eigen::VectorXd& x, const ExposureTerm& term) const;
  Eigen::Vector3d shield_position(const Eigen::VectorXd& x, const ExposureTerm& term) const;
  double exposure_value(const Eigen::VectorXd& x, const ExposureTerm& term) const;
  double exposure_weight(const ExposureTerm& term) const {
    return term.vehicle >= 0 ? data_.vehicles[term.vehicle].weight : term.weight;
  }
  double psi0(int vehicle) const { return data_.vehicles[vehicle].state0[3]; }
  // Hessian slot helpers.
  int slot_p(int stage, int vehicle, int a, int b) const;  // a, b in 0..2, any order

  FormationProblemData data_;
  std::vector<MountainFootprint> footprints_;  // of data_.mountains, in its order
  int n_ = 0;
  bool has_fallback_slack_ = false;
  // The elastic variable a row gives way on: e, the fallback slack, or −1 (rigid).
  int slack_of(const InequalityRow& row) const;
  solver::SparsityPattern jac_eq_, jac_ineq_, hess_;
  std::vector<int> ineq_offset_;   // first Jacobian value of each row
  std::vector<int> block_slot_;    // per (stage, vehicle): 11 slots, see build_patterns()
  std::vector<int> pair_slot_;     // per row: first of 9 cross slots (pair rows), else −1
  std::vector<int> exposure_slot_;  // per exposure term: its 9 cross slots (both positions variable), else −1
};

}  // namespace formation::model
