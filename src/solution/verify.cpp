#include "solution/verify.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vp {

double required_weight(double coverable, double rcc) { return rcc * coverable * (1.0 - kCoverageTolerance); }

bool meets_target(double covered, double coverable, double rcc) { return covered >= required_weight(coverable, rcc); }

namespace {
bool integral(const std::vector<double>& costs) {
  return std::all_of(costs.begin(), costs.end(), [](double c) { return c == std::floor(c); });
}

// The independent components of an instance: every coverable face's (by
// union-find over each view's faces; -1 for a face no view sees) and every
// view's (-1 for a view that sees nothing).
struct Parts {
  std::vector<std::int32_t> of_face, of_view;
  std::int32_t count = 0;
};

Parts independent_parts(const Instance& inst) {
  std::vector<std::int32_t> parent(inst.num_faces());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::int32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (std::size_t j = 0; j < inst.num_views(); ++j) {
    const auto faces = inst.faces_of(ViewId(static_cast<std::int32_t>(j)));
    for (std::size_t k = 1; k < faces.size(); ++k) parent[root(faces[k].value())] = root(faces[0].value());
  }
  Parts parts;
  parts.of_face.assign(inst.num_faces(), -1);
  std::vector<std::int32_t> id(inst.num_faces(), -1);
  for (std::size_t i = 0; i < inst.num_faces(); ++i) {
    if (!inst.coverable(FaceId(static_cast<std::int32_t>(i)))) continue;
    const std::int32_t r = root(static_cast<std::int32_t>(i));
    if (id[r] < 0) id[r] = parts.count++;
    parts.of_face[i] = id[r];
  }
  parts.of_view.assign(inst.num_views(), -1);
  for (std::size_t j = 0; j < inst.num_views(); ++j) {
    const auto faces = inst.faces_of(ViewId(static_cast<std::int32_t>(j)));
    if (!faces.empty()) parts.of_view[j] = parts.of_face[faces[0].index()];
  }
  return parts;
}

// L(u) of every part (`parts` null: one part, the whole instance): the
// part's views' min(0, c_j - sum of u over S_j), plus min { u^T y :
// a^T y >= need, 0 <= y <= 1 } over its faces, the fractional knapsack
// taking faces by u_i / a_i ascending (weightless faces never help: y_i = 0).
std::vector<double> lagrangian_parts(const Instance& inst, const std::vector<double>& u, const Parts* parts,
                                     std::vector<double> need) {
  auto face_part = [&](std::size_t i) {
    return parts ? parts->of_face[i] : inst.coverable(FaceId(static_cast<std::int32_t>(i))) ? 0 : -1;
  };
  std::vector<double> part(need.size(), 0.0);
  for (std::size_t j = 0; j < inst.num_views(); ++j) {
    const std::int32_t p = parts ? parts->of_view[j] : 0;
    if (p < 0) continue;
    double reduced = inst.view_cost[j];
    for (FaceId f : inst.faces_of(ViewId(static_cast<std::int32_t>(j)))) reduced -= u[f.index()];
    part[p] += std::min(0.0, reduced);
  }
  std::vector<std::int32_t> order;
  for (std::size_t i = 0; i < inst.num_faces(); ++i)
    if (face_part(i) >= 0 && inst.face_weight[i] > 0) order.push_back(static_cast<std::int32_t>(i));
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    const double ra = u[a] / inst.face_weight[a], rb = u[b] / inst.face_weight[b];
    return ra != rb ? ra < rb : a < b;
  });
  auto open = std::count_if(need.begin(), need.end(), [](double n) { return n > 0; });
  for (auto i : order) {
    if (open == 0) break;
    const std::int32_t p = face_part(static_cast<std::size_t>(i));
    if (need[p] <= 0) continue;
    const double w = inst.face_weight[i];
    const double y = w <= need[p] ? 1.0 : need[p] / w;
    need[p] -= w * y;
    part[p] += u[i] * y;
    if (need[p] <= 0) --open;
  }
  return part;
}

// Full cover: L_c(u) of every component, each needing its coverable weight
// less the instance's whole slack, rounded up (at least 0: no component
// costs less than nothing), summed.
double componentwise_bound(const Instance& inst, const std::vector<double>& u) {
  const Parts parts = independent_parts(inst);
  std::vector<double> need(parts.count, 0.0);
  for (std::size_t i = 0; i < inst.num_faces(); ++i)
    if (parts.of_face[i] >= 0) need[parts.of_face[i]] += inst.face_weight[i];
  const double slack = inst.coverable_weight() - required_weight(inst.coverable_weight(), 1.0);
  for (double& n : need) n -= slack;
  double bound = 0;
  for (double l : lagrangian_parts(inst, u, &parts, std::move(need))) bound += std::max(0.0, std::ceil(l - 1e-6));
  return bound;
}
}  // namespace

double lagrangian_bound(const Instance& inst, double rcc, const std::vector<double>& u) {
  return lagrangian_parts(inst, u, nullptr, {required_weight(inst.coverable_weight(), rcc)})[0];
}

double certified_bound(const Instance& inst, double rcc, const std::vector<double>& u) {
  return certified_bound(inst, rcc, u, lagrangian_bound(inst, rcc, u));
}

double certified_bound(const Instance& inst, double rcc, const std::vector<double>& u, double lagrangian) {
  if (!integral(inst.view_cost)) return lagrangian;
  const double whole = std::ceil(lagrangian - 1e-6);
  return rcc >= 1.0 ? std::max(whole, componentwise_bound(inst, u)) : whole;
}

namespace {

// Checks the certificate and the claimed bound against it; fills the verdict's
// certified_bound and bound_note.
void check_bound(const Instance& inst, const Solution& sol, double objective, Verdict& v) {
  auto problem = [&](std::string s) { v.problems.push_back(std::move(s)); };
  if (sol.certificate) {
    std::vector<double> u(inst.num_faces(), 0.0);
    bool ids_ok = true;
    for (const auto& [f, value] : sol.certificate->multipliers) {
      if (f.value() < 0 || f.index() >= inst.num_faces()) {
        problem(fmt::format("bound certificate names face {} (instance has {} faces)", f.value(), inst.num_faces()));
        ids_ok = false;
        break;
      }
      u[f.index()] += value;
    }
    if (ids_ok) {
      const double bound = lagrangian_bound(inst, sol.rcc, u);
      if (std::abs(bound - sol.certificate->value) > 1e-6 * std::max(1.0, std::abs(bound)))
        problem(fmt::format("bound certificate records L(u) = {}, recomputed {}", sol.certificate->value, bound));
      v.certified_bound = certified_bound(inst, sol.rcc, u, bound);
    }
  }
  if (!sol.lower_bound) return;
  const double lb = *sol.lower_bound;
  if (lb > objective * (1 + 1e-9) + 1e-9)
    problem(fmt::format("lower bound {} exceeds the objective {}", lb, objective));
  if (v.certified_bound && lb <= *v.certified_bound + 1e-9 * std::max(1.0, std::abs(*v.certified_bound))) {
    v.bound_note = fmt::format("certified by the Lagrangian multipliers (L(u) proves {})", *v.certified_bound);
  } else if (!sol.bound_proof.empty()) {
    v.bound_note = v.certified_bound ? fmt::format("proven by {} (the multipliers alone prove {})", sol.bound_proof,
                                                   *v.certified_bound)
                                     : fmt::format("proven by {}", sol.bound_proof);
  } else if (v.certified_bound) {
    problem(fmt::format("lower bound {} is not certified: its multipliers prove only {}, and no search proof is named",
                        lb, *v.certified_bound));
  } else {
    problem(fmt::format("lower bound {} comes with neither a certificate nor a named proof", lb));
  }
}
}  // namespace

Verdict verify(const Instance& inst, const Solution& sol) {
  Verdict v;
  auto problem = [&](std::string s) { v.problems.push_back(std::move(s)); };
  if (sol.instance_fingerprint != inst.fingerprint())
    problem(fmt::format("solution belongs to another instance (fingerprint {} , instance has {})",
                        sol.instance_fingerprint, inst.fingerprint()));
  if (!(sol.rcc > 0 && sol.rcc <= 1)) problem(fmt::format("rcc {} outside (0, 1]", sol.rcc));
  std::vector<char> chosen(inst.num_views(), 0), covered(inst.num_faces(), 0);
  for (ViewId j : sol.selected) {
    if (j.value() < 0 || j.index() >= inst.num_views()) {
      problem(fmt::format("unknown view {} (instance has {} views)", j.value(), inst.num_views()));
      continue;
    }
    if (chosen[j.index()]) {
      problem(fmt::format("view {} selected twice", j.value()));
      continue;
    }
    chosen[j.index()] = 1;
    v.objective += inst.view_cost[j.index()];
    for (FaceId f : inst.faces_of(j)) covered[f.index()] = 1;
  }
  for (std::size_t i = 0; i < inst.num_faces(); ++i)
    if (covered[i]) v.covered_weight += inst.face_weight[i];
  v.coverage = inst.coverable_weight() > 0 ? v.covered_weight / inst.coverable_weight() : 1.0;
  bool feasible_status = sol.status == SolveStatus::Optimal || sol.status == SolveStatus::Feasible ||
                         sol.status == SolveStatus::TimeLimit || sol.status == SolveStatus::Interrupted;
  if (feasible_status && !sol.selected.empty()) {
    if (!meets_target(v.covered_weight, inst.coverable_weight(), sol.rcc))
      problem(fmt::format("coverage {:.9f} misses the target rcc {}", v.coverage, sol.rcc));
    if (std::abs(v.objective - sol.objective) > 1e-9 * std::max(1.0, std::abs(v.objective)))
      problem(fmt::format("objective {} recorded, {} recomputed", sol.objective, v.objective));
    if (std::abs(v.coverage - sol.coverage) > 1e-6)
      problem(fmt::format("coverage {} recorded, {} recomputed", sol.coverage, v.coverage));
    check_bound(inst, sol, v.objective, v);
    if (sol.status == SolveStatus::Optimal && !(sol.lower_bound && *sol.lower_bound >= v.objective * (1 - 1e-9) - 1e-9))
      problem(fmt::format("status optimal, but the lower bound ({}) does not reach the objective {}",
                          sol.lower_bound ? fmt::format("{}", *sol.lower_bound) : "none", v.objective));
  } else if (feasible_status) {
    if (!(inst.coverable_weight() == 0)) problem("status claims a solution but no view is selected");
  } else {
    problem(fmt::format("status is {}: no solution to verify", to_string(sol.status)));
  }
  for (const AlternativeAnswer& alt : sol.alternatives)
    for (const std::string& why : verify_alternative(inst, sol, alt).problems)
      problem(fmt::format("alternative answer '{}': {}", alt.name, why));
  v.ok = v.problems.empty();
  return v;
}

Verdict verify_alternative(const Instance& inst, const Solution& sol, const AlternativeAnswer& alt) {
  // Only what verify reads for an answer without a bound (not the
  // solution's trace and solver fields, which can be large).
  Solution as;
  as.instance_fingerprint = sol.instance_fingerprint;
  as.rcc = sol.rcc;
  as.status = SolveStatus::Feasible;
  as.selected = alt.selected;
  as.objective = alt.objective;
  as.coverage = alt.coverage;
  return verify(inst, as);
}

}  // namespace vp
