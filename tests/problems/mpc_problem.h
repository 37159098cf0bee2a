#pragma once
// The MPC-shaped benchmark problem: K stages of the paper's
// discrete unicycle-plus-altitude kinematics (§3),
//   state (px, py, pz, ψ), control (v, ω, v_z),
//   x_{k+1} = x_k + Δt (v_k cos ψ_k, v_k sin ψ_k, v_z,k, ω_k),
// speed / turn-rate / climb bounds, |Δv| <= dv_max per step, radar
// keep-out balls, and collision plus link-range constraints against fixed
// neighbour plans (one agent) or between vehicles (the joint problem).
// Written with analytic sparse derivatives; one definition serves the tests
// and the Ipopt comparison. The formation model proper lives in common/.
//
// Layout is stage-major so that shifting a plan by one stage (warm start)
// is a shift by one block: variables (k*N + i)*7 + [v, ω, v_z, px, py, pz, ψ]
// where the state is x_{k+1}; equalities (k*N + i)*4 + c; inequalities
// per stage in a fixed order (see inequalities_per_stage()).

#include <Eigen/Core>
#include <utility>
#include <vector>

#include "formation/solver/nlp_problem.h"
#include "formation/solver/result.h"

namespace formation::testing {

struct MpcVehicle {
  Eigen::Vector4d state0{0, 0, 1000, 0};  // px, py, pz [m], ψ [rad]
  double speed0 = 40.0;                   // v_{-1} for the |Δv| limit [m/s]
  Eigen::Vector3d ref_start{0, 0, 1000};  // reference position at stage 0 [m]
  Eigen::Vector3d ref_velocity{40, 0, 0};  // [m/s]
};

struct MpcRadar {
  Eigen::Vector3d center{0, 0, 0};
  double range = 1000.0;  // keep-out radius [m]
};

// A neighbour's predicted positions at stages 1..K.
struct MpcNeighbourPlan {
  std::vector<Eigen::Vector3d> positions;
};

struct MpcProblemConfig {
  int horizon = 20;
  double dt = 1.0;
  double v_min = 15.0, v_max = 80.0, dv_max = 5.0;
  double yaw_rate_max_deg = 2.0, climb_rate_max = 10.0;
  double d_min = 40.0, link_range = 9500.0;
  double v_ref = 40.0;
  // Cost weights: tracking per m², speed per (m/s)², turn per (rad/s)², climb per (m/s)².
  double w_track = 1e-4, w_speed = 1e-2, w_turn = 1e2, w_climb = 1e-2;
  std::vector<MpcVehicle> vehicles;
  std::vector<MpcRadar> radars;
  std::vector<MpcNeighbourPlan> neighbours;  // fixed, coupled to every vehicle
  std::vector<std::pair<int, int>> links;    // link-range pairs among vehicles
};

// One agent's problem: K stages, one radar, two neighbours (about 7K
// variables, 4K equalities, 7K inequalities).
MpcProblemConfig single_agent_benchmark(int horizon);
// Six vehicles jointly, all-pairs collision, a spanning tree of links.
MpcProblemConfig six_uav_benchmark(int horizon);

class MpcProblem final : public solver::NlpProblem {
 public:
  explicit MpcProblem(MpcProblemConfig config);

  const MpcProblemConfig& config() const { return config_; }
  int inequalities_per_stage() const { return ineq_per_stage_; }

  // The problem one step later: vehicles advanced to the first predicted
  // state of `solution`, references and neighbour plans moved by Δt.
  MpcProblemConfig advanced(const Eigen::VectorXd& solution) const;
  // `solution` shifted one stage (the last stage extrapolated): the
  // receding-horizon warm start for advanced().
  solver::PrimalDualPoint shifted(const solver::PrimalDualPoint& solution) const;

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

 private:
  // Index helpers (stage k = 0..K-1, vehicle i).
  int var(int k, int i) const { return (k * num_vehicles_ + i) * 7; }
  static constexpr int kV = 0, kOmega = 1, kVz = 2, kPx = 3, kPy = 4, kPz = 5, kPsi = 6;
  Eigen::Vector3d reference(int i, int k) const;  // at stage k+1
  void build_patterns();

  // One inequality row: which kind, the stage, and the partners involved.
  enum class Kind { kSpeedUp, kSpeedDown, kRadar, kNeighbourCollision, kNeighbourLink,
                    kPairCollision, kPairLink };
  struct Row {
    Kind kind;
    int k, i, j;  // stage, vehicle, partner (radar, neighbour or vehicle)
  };

  MpcProblemConfig config_;
  int horizon_ = 0, num_vehicles_ = 0, ineq_per_stage_ = 0;
  std::vector<Row> rows_;
  solver::SparsityPattern jac_eq_, jac_ineq_, hess_;
  // Hessian slots of the (ψ, ψ), (v, ψ) pairs per stage/vehicle and of the
  // position blocks, so values can be written without searching.
  std::vector<int> hess_psipsi_, hess_vpsi_;
  std::vector<int> hess_diag_;  // diagonal slot of every variable
  std::vector<std::vector<int>> hess_pair_;  // per (k, pair index a<b): 3 slots (p_b, p_a) cross
  std::vector<std::pair<int, int>> coupled_pairs_;  // all vehicle pairs a<b
};

}  // namespace formation::testing
