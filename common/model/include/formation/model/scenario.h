#pragma once
// A mission description: time grid, vehicle limits, safety margins, the
// virtual leader, the UAVs with their roles, and the threats. Loaded from
// the YAML schema of docs/model.md (a contract: keys are extended, never
// renamed). Every field is in SI units: metres, seconds, radians unless the
// key says _deg.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace formation::model {

enum class Role { kReconnaissance, kRadarJammer, kMissileJammer };
enum class ThreatKind { kRadar, kMissile, kMountain };

const char* to_string(Role role);
const char* to_string(ThreatKind kind);
std::optional<Role> role_from_string(const std::string& text);
std::optional<ThreatKind> threat_kind_from_string(const std::string& text);

struct TimeGrid {
  double dt = 1.0;         // control period [s]
  double duration = 200;   // mission length [s]
  int horizon = 20;        // K, prediction stages
  int steps() const;       // number of control steps flown
};

struct VehicleLimits {
  double v_min = 15, v_max = 80;   // airspeed [m/s]
  double dv_max = 5;               // |v(t+1) − v(t)| per step [m/s]
  double yaw_rate_max_deg = 2;     // |ω| [deg/s]
  double climb_rate_max = 10;      // |v_z| [m/s]
  double yaw_rate_max() const;     // [rad/s]
};

struct SafetyMargins {
  double d_min = 40;               // anti-collision distance [m]
  double comm_range = 10000;       // R_comm: a link exists within it [m]
  double link_margin = 500;        // backbone links keep ‖p_i − p_j‖ <= R_comm − margin
  double terrain_clearance = 100;  // altitude kept above a mountain top [m]
  double terrain_buffer = 200;     // horizontal buffer around a footprint [m]
  // The longest a backbone link may be, R_comm − margin [m]: the margin
  // keeps a link in range while the pair's next plans still move.
  double link_limit() const { return comm_range - link_margin; }
};

struct SolverLimits {
  int max_iter = 100;   // C
  double tol = 0.01;    // ξ
};

struct EnergyModel {
  double c1 = 9.26e-4;  // blade profile term, E = Σ (c1 v³ + c2 / v) Δt
  double c2 = 2250;     // induced term
};

// Weights of the per-UAV cost (docs/model.md, "Costs").
struct CostWeights {
  double tracking = 1e-4;        // per m² of ‖p − p_ref‖²
  double speed = 1e-4;           // M: per (m/s)² of v²
  double turn = 10.0;            // M: per (rad/s)² of ω²
  double climb = 1e-3;           // M: per (m/s)² of v_z²
  double missile_exposure = 1.0; // per stage of the smoothed exposure
  // per J of the energy model over a stage, (c1 v³ + c2 / v) Δt: the
  // alternative to `speed` (docs/results.md, "Effort or energy"); 0: off.
  double energy = 0;
  double threat_violation = 1e4; // ρ per stage of elastic terrain / keep-out violation
};

// Piecewise-linear path of the virtual leader P_v(t): it starts at
// `position` and flies through `waypoints` at the speed ‖velocity‖; past
// the last waypoint (or without waypoints) it keeps its last direction.
struct LeaderPath {
  Eigen::Vector3d position{0, 0, 0};
  Eigen::Vector3d velocity{40, 0, 0};
  std::vector<Eigen::Vector3d> waypoints;

  Eigen::Vector3d position_at(double t) const;
  Eigen::Vector3d velocity_at(double t) const;
  double heading_at(double t) const;  // yaw of the horizontal velocity [rad]
};

struct UavSpec {
  int id = 0;
  Role role = Role::kReconnaissance;
  Eigen::Vector3d position{0, 0, 0};
  double heading_deg = 0;
  double speed = 40;
  // Slot in the leader's frame (x along its heading, y to the left, z up).
  Eigen::Vector3d slot{0, 0, 0};
  // Threat ids this jammer works against: the file's `target` (one), plus
  // any it took over from a lost jammer (mission/assignment.h). Empty for
  // reconnaissance UAVs.
  std::vector<std::string> targets;
  // In the formation: its slot counts in the formation's centre. A UAV
  // lost and reconfigured out of the formation is not (assignment.h).
  bool member = true;
  double weight = 1.0;  // ω_i of the weighted sum, normalised to Σω = 1
  // Jammers: the radar jammer's aperture θ and reach; the missile jammer's
  // stand-off in front of the formation.
  double aperture_deg = 30;
  double jamming_range = 8000;
  double standoff = 600;
};

struct Threat {
  std::string id;
  ThreatKind kind = ThreatKind::kRadar;
  Eigen::Vector3d position{0, 0, 0};  // radar, missile site
  double range = 0;          // radar detection / missile engagement range [m]
  double jammed_range = 0;   // radar burn-through range while jammed [m]
  double aperture_deg = 10;  // missile: shielding (interfere) angle
  Eigen::Vector2d center{0, 0};  // mountain footprint centre
  double radius = 0;         // mountain circumradius [m]
  int sides = 6;
  double rotation_deg = 0;
  double height = 0;         // mountain height [m] (no upper limit: any real terrain)
  double appear_at = 0;      // active on [appear_at, disappear_at)
  double disappear_at = 1e300;
  bool active_at(double t) const { return t >= appear_at && t < disappear_at; }
};

// A fault falling due at `at` (docs/faults.md); the ground station and
// formation_reference apply the same list.
struct Fault {
  double at = 0;
  std::string kind;       // kill_uav, cut_link, restore_link, set_loss
  std::vector<int> uavs;  // one id (kill), two (link), none or two (set_loss: every link or one)
  double loss = 0;        // set_loss: the probability from `at` on
};

// The radio's message loss (docs/faults.md): each link loses each sample
// with its probability, decided from `seed`, the same in every transport.
struct LinkLoss {
  struct Pair {
    int a = 0, b = 0;
    double loss = 0;
  };
  double loss = 0;          // every link, unless overridden below
  std::uint64_t seed = 0;
  std::vector<Pair> pairs;  // per-link overrides
};

// Where the scenario frame's origin is on Earth (WGS 84): the frame is the
// east-north-up tangent plane there (x east, y north, z up). The planner
// never uses it; recordings place the mission on a map with it
// (docs/recording.md).
struct GeodeticOrigin {
  double latitude_deg = 0;   // [-90, 90]
  double longitude_deg = 0;  // [-180, 180]
  double altitude_m = 0;     // of z = 0 above the WGS 84 ellipsoid
};

// How a missile jammer's shield enters the problem (docs/model.md, g3;
// docs/distributed.md, "Jamming and shielding"). kFrozen: the jammer's
// position is data, taken from the step's shifted plans, in the joint
// problem and in every round. kCoupled: it is the jammer's own variable, so
// a beneficiary's exposure couples it to the jammer as a cost term; the
// agents coordinate it by block Jacobi (each side the term with the other's
// round r − 1 plan).
enum class ShieldModel { kFrozen, kCoupled };

struct Scenario {
  std::string name;
  std::string source;  // file it was read from
  TimeGrid time;
  VehicleLimits limits;
  SafetyMargins safety;
  SolverLimits solver;
  EnergyModel energy;
  CostWeights weights;
  LeaderPath leader;
  std::vector<UavSpec> uavs;
  std::vector<Threat> threats;
  std::vector<Fault> faults;
  LinkLoss links;
  std::optional<GeodeticOrigin> origin;
  ShieldModel shield = ShieldModel::kFrozen;  // the file's model.shield

  int uav_index(int id) const;                   // −1 when unknown
  int threat_index(const std::string& id) const;  // −1 when unknown
};

}  // namespace formation::model
