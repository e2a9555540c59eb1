// Visit order of the chosen views on a path-length matrix (OMPL has no tour
// solver, so vpbench has one): nearest-neighbour construction, then 2-opt and
// Or-opt until no move improves; open tours (start fixed, end free) or closed
// (return to the start); K robots by an optimal split of one giant tour
// (route-first, cluster-second) followed by per-tour improvement and moves of
// single views between tours, minimising the longest tour (min-max) or the sum.
// Held-Karp dynamic programming gives the exact optimum for small instances.
#pragma once
#include <cstddef>
#include <vector>

namespace vp {

// d[i][j]: path length between nodes; node 0 is the start (depot), nodes
// 1..n the views. Infinite entries are allowed only where no tour needs them.
using DistanceMatrix = std::vector<std::vector<double>>;

enum class TourObjective { MinMax, Sum };

struct OrderOptions {
  bool closed = false;  // return to the start
  int robots = 1;
  TourObjective objective = TourObjective::MinMax;
};

struct Ordering {
  std::vector<std::vector<std::size_t>> tours;  // per robot: node ids (>= 1) in visit order
  std::vector<double> lengths;                  // per robot, from the start (and back when closed)
};

double route_length(const DistanceMatrix& d, const std::vector<std::size_t>& route, bool closed);

// Nearest neighbour alone (the baseline the improvement is measured against).
std::vector<std::size_t> nearest_neighbour(const DistanceMatrix& d, const std::vector<std::size_t>& nodes);

// 2-opt and Or-opt (segments of 1-3 nodes, both orientations) to a local optimum.
void improve_route(const DistanceMatrix& d, std::vector<std::size_t>& route, bool closed);

// The whole method: every node 1..n visited exactly once by exactly one robot.
Ordering order_views(const DistanceMatrix& d, const OrderOptions& opt);

// Exact single-robot optimum by Held-Karp (n <= 16).
std::vector<std::size_t> held_karp(const DistanceMatrix& d, bool closed);

}  // namespace vp
