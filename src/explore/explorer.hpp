// Online multi-robot exploration with the directional descriptor (Tamassia et
// al. §IV): greedy maximisation of the utility u = A g - B |t - t'| -
// C (ang(tilt) + ang(yaw)) (eq. 9) over a discretised set of reachable ground
// poses, the gain g of eq. (15) from the expected points E (eq. 11), coverage
// cov (eq. 13) and U (eq. 14); travel along OMPL paths on the navigation map;
// strategies coordinated / uncoordinated / random / semi-random; a per-robot
// travel budget with rotation costs; the fraction of points observed versus
// distance (Fig. 5) as the metric.
#pragma once
#include <nlohmann/json.hpp>

#include <memory>
#include <string>
#include <vector>

#include "explore/descriptor.hpp"
#include "explore/pointcloud.hpp"
#include "tours/nav_map.hpp"
#include "tours/planner.hpp"

namespace vp {

enum class Strategy { Coordinated, Uncoordinated, Random, SemiRandom, Offline };
Strategy parse_strategy(const std::string& s);
std::string to_string(Strategy s);

struct ExploreSettings {
  // §V-B defaults, in metres (scene units x metres_per_unit).
  double metres_per_unit = 1.0;
  double voxel_m = 4.0;
  double sigma_deg = 45.0;
  CameraModel camera;                  // fov 90, near 1 m, far 30 m, epsilon 70 (metres converted at run time)
  double tau = 5;                      // eq. (13)
  double beta = 2000, c = 1, p = 0.1;  // eq. (15)
  // eq. (9): utility weights (gain, per metre, per radian). From `vpbench
  // tune-utility --scene city --robots 1 --budget 400` (Sbplx, 40 runs, seed 1,
  // start B = 20, C = 50: observed 0.1669 -> 0.1726), held fixed as in §V-B.
  double A = 1, B = 20, C = 59.4;
  double budget_m = 400;         // per robot
  double rotation_cost_m = 0.2;  // metres of budget a radian of rotation costs
  double camera_height_m = 1.0;
  double reach_m = 20;   // candidate positions within this distance ...
  double lattice_m = 4;  // ... on a lattice of this spacing
  std::vector<double> tilts_deg{0, 30};
  double random_step_m = 10;  // random / semi-random walk
  double robot_radius_m = 0.5;
  double map_cell_m = 1.0;
  double obstacle_low_m = 0.5, obstacle_high_m = 2.5;  // navigation map band above the floor
  std::uint64_t seed = 1;
  std::string start;  // "x,y" in scene units; empty = the free cell nearest the cloud's centre
  // Coordinated strategy (§IV-B): what another robot's next pose claims,
  // whole voxels as the paper discounts them (`voxel`), or only the
  // direction bin it will observe each voxel from (`bin`, the default:
  // eq. (15) gives a voxel's utility per bin; docs/results.md measures both).
  bool claim_whole_voxels = false;
};

struct RobotRun {
  struct Stop {
    Pose pose;
    double distance = 0;           // cumulative travel cost (metres) when observing here
    double observed_fraction = 0;  // of all points, team-wide, after this observation
  };
  std::vector<Stop> stops;
  std::vector<Vec3> path;  // travelled polyline (scene units)
  double distance = 0;
};

struct ExploreResult {
  Strategy strategy = Strategy::Coordinated;
  std::vector<RobotRun> robots;
  std::vector<std::pair<double, double>> curve;  // (distance per robot in metres, observed fraction), by distance
  std::vector<std::uint32_t> observed;           // point ids observed
  double observed_fraction = 0;
  std::size_t decisions = 0, poses_evaluated = 0, observations = 0;  // work done (benchmarks)
};

// The prepared scene: cloud, sensing structures and the navigation map.
struct ExploreScene {
  PointCloud cloud;
  PrepareReport prepared;
  std::string source;
  double floor = 0;
  std::unique_ptr<SensedScene> sensed;
  std::shared_ptr<NavMap> map;
  CameraModel camera;  // in scene units
  // Free cells of the map's largest 4-connected free region: where robots
  // can drive (building interiors and isolated pockets are excluded).
  std::vector<std::uint8_t> drivable;
  bool can_drive(double x, double y) const;
  // The navigation map is projected from `mesh` when given (embedded scenes),
  // else from the points themselves (BAL and PLY clouds).
  ExploreScene(PointCloud pc, const PrepareReport& rep, const ExploreSettings& s, const TriMesh* mesh = nullptr);
};

ExploreResult explore(const ExploreScene& scene, const ExploreSettings& s, Strategy strategy, int robots);

// The OMPL ground planner on the scene's navigation map (robot radius, map bounds, seed).
PlannerSettings ground_planner_settings(const ExploreScene& scene, const ExploreSettings& s);

// Where the robots start: the free cell of the drivable region nearest the
// cloud's centre (or `s.start`), and free cells close to it in sight of it.
std::vector<Vec3> start_positions(const ExploreScene& scene, const ExploreSettings& s, const PathPlanner& planner,
                                  int robots);

// Points on the near-vertical faces of a mesh (facades), with their normals.
PointCloud sample_facades(const TriMesh& mesh, double density, std::uint64_t seed, const std::string& source);

nlohmann::json result_json(const ExploreScene& scene, const ExploreSettings& s, const ExploreResult& r);
nlohmann::json settings_json(const ExploreSettings& s);

// Top-down map (Fig. 6/7): obstacles grey, points green when observed and
// red otherwise, robot paths in colours, starts black; axes and a scale bar
// in metres, and a caption band with the key.
void render_map_png(const ExploreScene& scene, const std::vector<ExploreResult>& runs, const std::string& path,
                    int width, double metres_per_unit);

}  // namespace vp
