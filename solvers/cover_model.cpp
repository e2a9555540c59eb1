#include "solvers/cover_model.hpp"

#include <CoinFinite.hpp>
#include <CoinLpIO.hpp>
#include <CoinMpsIO.hpp>
#include <OsiClpSolverInterface.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "solution/verify.hpp"
#include "solvers/child.hpp"
#include "solvers/solvers.hpp"

namespace vp {

CoverModel build_cover_model(const Instance& inst, double rcc) {
  CoverModel m;
  m.views = static_cast<int>(inst.num_views());
  m.partial = rcc < 1.0;
  m.required = required_weight(inst.coverable_weight(), rcc);
  for (std::size_t i = 0; i < inst.num_faces(); ++i)
    if (inst.coverable(FaceId(static_cast<std::int32_t>(i)))) m.faces.push_back(static_cast<int>(i));
  const int ny = m.partial ? static_cast<int>(m.faces.size()) : 0;
  // Row-ordered CSR arrays, handed to CoinPackedMatrix in one call
  // (appending rows one by one is quadratic in CoinUtils).
  std::vector<double> elem;
  std::vector<int> ind, len;
  std::vector<CoinBigIndex> starts;
  for (std::size_t k = 0; k < m.faces.size(); ++k) {
    starts.push_back(static_cast<CoinBigIndex>(ind.size()));
    for (ViewId v : inst.views_of(FaceId(m.faces[k]))) {
      ind.push_back(v.value());
      elem.push_back(m.partial ? -1.0 : 1.0);
    }
    if (m.partial) {
      ind.push_back(m.views + static_cast<int>(k));
      elem.push_back(1.0);
      m.row_lo.push_back(-COIN_DBL_MAX);
      m.row_hi.push_back(0.0);
    } else {
      m.row_lo.push_back(1.0);
      m.row_hi.push_back(COIN_DBL_MAX);
    }
    len.push_back(static_cast<int>(ind.size() - static_cast<std::size_t>(starts.back())));
  }
  if (m.partial) {
    starts.push_back(static_cast<CoinBigIndex>(ind.size()));
    for (int k = 0; k < ny; ++k) {
      ind.push_back(m.views + k);
      elem.push_back(inst.face_weight[m.faces[k]]);
    }
    len.push_back(ny);
    m.row_lo.push_back(m.required);
    m.row_hi.push_back(COIN_DBL_MAX);
  }
  const int ncols = m.views + ny;
  m.matrix = CoinPackedMatrix(false, ncols, static_cast<int>(starts.size()), static_cast<CoinBigIndex>(ind.size()),
                              elem.data(), ind.data(), starts.data(), len.data());
  m.col_lo.assign(ncols, 0.0);
  m.col_hi.assign(ncols, 1.0);
  m.obj.assign(ncols, 0.0);
  m.integer.assign(ncols, 0);
  for (int j = 0; j < m.views; ++j) {
    m.obj[j] = inst.view_cost[j];
    m.integer[j] = 1;
  }
  return m;
}

std::optional<LpBound> lp_bound(const Instance& inst, double rcc, const Termination& term, Progress* progress,
                                std::vector<std::string>* warnings) {
  // Clp checks its time limit only between iterations, and its first
  // factorisation of a large partial-cover LP can outlast a short run: it
  // runs in a child process ended at the deadline (solvers/child.hpp), which
  // sends the value and then the multipliers by face as doubles.
  const ChildResult child = run_in_child(
      term, term.time_limit(),
      [&](const std::function<void(const std::string&)>& send) {
        const CoverModel model = build_cover_model(inst, rcc);
        OsiClpSolverInterface lp;
        lp.messageHandler()->setLogLevel(0);
        lp.getModelPtr()->setLogLevel(0);
        lp.loadProblem(model.matrix, model.col_lo.data(), model.col_hi.data(), model.obj.data(), model.row_lo.data(),
                       model.row_hi.data());
        lp.initialSolve();
        if (!lp.isProvenOptimal()) return;
        std::vector<double> out(1 + inst.num_faces(), 0.0);
        out[0] = lp.getObjValue();
        const double* price = lp.getRowPrice();
        // >= rows of full cover have duals >= 0; the linking rows y_i - sum x <= 0
        // of partial cover have duals <= 0, negated.
        for (std::size_t k = 0; k < model.faces.size(); ++k)
          out[1 + model.faces[k]] = std::max(0.0, model.partial ? -price[k] : price[k]);
        send(std::string(reinterpret_cast<const char*>(out.data()), out.size() * sizeof(double)));
      },
      progress, "LP relaxation (Clp)");
  if (warnings && !child.retried_after.empty())
    warnings->push_back("Clp's process ended early (" + child.retried_after + ") and was run once more");
  if (warnings && !child.finished && !child.ended_by_parent)
    warnings->push_back("Clp's process ended early (" + child.how + ")");
  if (!child.finished || child.output.size() != (1 + inst.num_faces()) * sizeof(double)) return std::nullopt;
  std::vector<double> in(1 + inst.num_faces());
  std::memcpy(in.data(), child.output.data(), child.output.size());
  LpBound b;
  b.value = in[0];
  b.multipliers.assign(in.begin() + 1, in.end());
  return b;
}

namespace {
std::vector<std::string> column_names(const CoverModel& m) {
  std::vector<std::string> names;
  for (int j = 0; j < m.views; ++j) names.push_back(fmt::format("x{}", j));
  if (m.partial)
    for (int f : m.faces) names.push_back(fmt::format("y{}", f));
  return names;
}
std::vector<std::string> row_names(const CoverModel& m) {
  std::vector<std::string> names;
  for (int f : m.faces) names.push_back(fmt::format("{}{}", m.partial ? "link" : "cover", f));
  if (m.partial) names.push_back("coverage");
  return names;
}
std::vector<const char*> pointers(const std::vector<std::string>& names) {
  std::vector<const char*> p;
  for (const auto& s : names) p.push_back(s.c_str());
  return p;
}
}  // namespace

void write_cover_model(const Instance& inst, double rcc, ModelFormat format, const std::string& path) {
  if (!(rcc > 0 && rcc <= 1)) throw InputError(path, "", fmt::format("--rcc {} must be in (0, 1]", rcc));
  if (inst.num_coverable() == 0 || !(inst.coverable_weight() > 0))
    throw InputError(path, "", "the instance cannot be covered: no view sees a face of positive weight");
  const CoverModel m = build_cover_model(inst, rcc);
  const auto cols = column_names(m), rows = row_names(m);
  // CoinUtils writes to a file name: a temporary beside `path`, renamed over
  // it once complete (as write_file_atomic does for streams).
  const std::string tmp = fmt::format("{}.tmp-{}", path, ::getpid());
  int rc = 0;
  if (format == ModelFormat::Mps) {
    CoinMpsIO io;
    io.messageHandler()->setLogLevel(0);
    io.setProblemName("vpbench");
    // The overload taking char* name arrays: CoinUtils 2.11's std::vector
    // overload leaks the names it copies (LeakSanitizer, ctest under ASan).
    const auto col_ptrs = pointers(cols), row_ptrs = pointers(rows);
    io.setMpsData(m.matrix, COIN_DBL_MAX, m.col_lo.data(), m.col_hi.data(), m.obj.data(), m.integer.data(),
                  m.row_lo.data(), m.row_hi.data(), col_ptrs.data(), row_ptrs.data());
    rc = io.writeMps(tmp.c_str(), 0, 1, 2);  // formatType 1: values with full precision
  } else {
    CoinLpIO io;
    io.messageHandler()->setLogLevel(0);
    io.setDecimals(17);
    io.setEpsilon(0.0);  // write every coefficient as it is (no snapping to integers)
    io.setNumberAcross(8);
    io.setLpDataWithoutRowAndColNames(m.matrix, m.col_lo.data(), m.col_hi.data(), m.obj.data(), m.integer.data(),
                                      m.row_lo.data(), m.row_hi.data());
    auto row_ptrs = pointers(rows), col_ptrs = pointers(cols);
    row_ptrs.push_back("cost");  // CoinLpIO takes the objective's name after the rows'
    io.setLpDataRowAndColNames(row_ptrs.data(), col_ptrs.data());
    rc = io.writeLp(tmp.c_str(), true);  // 0 on success
  }
  std::error_code ec;
  if (rc != 0 || !std::filesystem::exists(tmp, ec)) {
    std::filesystem::remove(tmp, ec);
    throw InputError(path, "", "could not write the model file");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(path, "", fmt::format("could not write: {}", ec.message()));
  }
}

}  // namespace vp
