// Tours after selection: the chosen views of a solution chained into
// collision-free tours (OMPL paths, tours/planner.hpp; visit order,
// tours/order.hpp) for one or K robots, and the coverage a capture gains per
// metre travelled (docs/formats.md, "vpbench-tour/1").
#pragma once
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "instance/instance.hpp"
#include "solution/solution.hpp"
#include "tours/order.hpp"
#include "tours/planner.hpp"

namespace vp {

struct TourSettings {
  PlannerSettings planner;  // space, planner, seed (bounds and radius filled in when 0)
  int robots = 1;
  bool closed = false;  // return to the start
  TourObjective objective = TourObjective::MinMax;
  std::string start = "auto";  // auto | x,y,z | view:ID
  double padding = 0.1;        // bounding box grown by this fraction of its diagonal
  double total_time = 600;     // planning seconds in total
  bool verbose = false;
};

struct TourLeg {
  std::vector<Vec3> states;
  double length = 0;
  bool straight = true;
};

struct RobotTour {
  std::vector<ViewId> views;    // in visit order
  std::vector<double> arrival;  // distance travelled when each view is reached
  double length = 0;            // whole tour (back to the start when closed)
  std::vector<Vec3> path;
};

struct TourPlan {
  std::string instance, instance_fingerprint, solution, solver;
  TourSettings settings;
  Vec3 start = Vec3::Zero();
  std::vector<RobotTour> tours;
  std::vector<ViewId> unreachable;  // chosen views no collision-free path reaches
  double total_length = 0, max_length = 0;
  std::size_t queries = 0, straight = 0, planned = 0, via_start = 0, roadmap_vertices = 0;
  double planning_s = 0;
  double nn_length = 0;  // nearest-neighbour order alone (single robot), for comparison
};

// Plans the tours of `sol` on `inst` (which must carry its mesh and poses).
TourPlan plan_tours(const Instance& inst, const Solution& sol, const std::string& instance_path,
                    const std::string& solution_path, const TourSettings& s);

nlohmann::json to_json(const TourPlan& t, const nlohmann::json& summary);
void write_tour(const TourPlan& t, const nlohmann::json& summary, const std::string& path);

// Evaluation: simulated traversal, K robots advancing in parallel; at each view
// the faces it sees become covered.
struct EvalOptions {
  double speed = 1.0;  // scene units per second
  double dwell = 0.0;  // seconds at each view
  double budget = -1;  // travel budget per robot in metres (<0: none)
  double metres_per_unit = 1.0;
};

struct CurvePoint {
  double distance;        // per robot (they advance in parallel), scene units
  double total_distance;  // summed over robots
  double time_s;
  int robot;          // -1 for the start
  std::int64_t view;  // -1 for the start / a return
  double coverage;    // covered fraction of the coverable weight
};

struct Evaluation {
  std::vector<CurvePoint> curve;  // by distance
  nlohmann::json summary;
};

// `tour` is a parsed vpbench-tour/1 file.
// tour_file names the tour in errors ("" when it is not a file).
Evaluation evaluate_tour(const Instance& inst, const nlohmann::json& tour, const EvalOptions& opt,
                         const std::string& tour_file = "");
nlohmann::json read_tour(const std::string& path);
nlohmann::json parse_tour(const std::string& text, const std::string& path);  // read_tour's checks, from text

}  // namespace vp
