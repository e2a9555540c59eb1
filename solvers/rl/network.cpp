#include "solvers/rl/network.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"

namespace vp::rl {

namespace {
double uniform01(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}
Eigen::VectorXd sigmoid(const Eigen::VectorXd& z) { return (1.0 + (-z.array()).exp()).inverse().matrix(); }
}  // namespace

ValueNetwork::ValueNetwork(int inputs, int hidden, std::uint64_t seed)
    : w_(hidden),
      bias_(hidden),
      W_(hidden, inputs),
      e_w_(Eigen::VectorXd::Zero(hidden)),
      e_bias_(Eigen::VectorXd::Zero(hidden)),
      col_slot_(inputs, -1) {
  // "theta <- random network weights" (Alg. 2-3): uniform in [-0.1, 0.1],
  // from a platform-independent generator so runs repeat everywhere.
  std::uint64_t s = seed * 0x2545f4914f6cdd1dULL + 12345;
  auto r = [&] { return 0.2 * uniform01(s) - 0.1; };
  out_bias_ = r();
  for (int i = 0; i < hidden; ++i) w_[i] = r();
  for (int i = 0; i < hidden; ++i) bias_[i] = r();
  for (int j = 0; j < inputs; ++j)
    for (int i = 0; i < hidden; ++i) W_(i, j) = r();
}

Eigen::VectorXd ValueNetwork::preactivation(const std::vector<std::int32_t>& active) const {
  Eigen::VectorXd z = bias_;
  for (auto j : active) z += W_.col(j);
  return z;
}

double ValueNetwork::value(const Eigen::VectorXd& z, std::int32_t extra) const {
  if (extra < 0) return out_bias_ + w_.dot(sigmoid(z));
  return out_bias_ + w_.dot(sigmoid(z + W_.col(extra)));
}

double ValueNetwork::value_dense(const Eigen::VectorXd& x) const { return out_bias_ + w_.dot(sigmoid(bias_ + W_ * x)); }

void ValueNetwork::clear_traces() {
  e_out_ = 0;
  e_w_.setZero();
  e_bias_.setZero();
  for (auto j : e_cols_) col_slot_[j] = -1;
  e_cols_.clear();
  e_col_vals_.clear();
}

void ValueNetwork::decay_traces(double f) {
  e_out_ *= f;
  e_w_ *= f;
  e_bias_ *= f;
  for (auto& v : e_col_vals_) v *= f;
}

void ValueNetwork::accumulate(const Eigen::VectorXd& z0, const std::vector<std::int32_t>& active, std::int32_t extra) {
  Eigen::VectorXd z = extra >= 0 ? Eigen::VectorXd(z0 + W_.col(extra)) : z0;
  Eigen::VectorXd sig = sigmoid(z);
  Eigen::VectorXd g = (w_.array() * sig.array() * (1.0 - sig.array())).matrix();  // eq. 6a: dPhi/db_i
  e_out_ += 1.0;                                                                  // dPhi/db = 1
  e_w_ += sig;                                                                    // eq. 6b: dPhi/dw_i = sigma_i
  e_bias_ += g;
  auto add_col = [&](std::int32_t j) {  // eq. 6b: dPhi/dw_ij = g_i x_j
    if (col_slot_[j] < 0) {
      col_slot_[j] = static_cast<std::int32_t>(e_cols_.size());
      e_cols_.push_back(j);
      e_col_vals_.push_back(Eigen::VectorXd::Zero(hidden()));
    }
    e_col_vals_[col_slot_[j]] += g;
  };
  for (auto j : active) add_col(j);
  if (extra >= 0) add_col(extra);
}

void ValueNetwork::apply(double step) {
  out_bias_ += step * e_out_;
  w_ += step * e_w_;
  bias_ += step * e_bias_;
  for (std::size_t k = 0; k < e_cols_.size(); ++k) W_.col(e_cols_[k]) += step * e_col_vals_[k];
}

Eigen::VectorXd ValueNetwork::gradient_dense(const Eigen::VectorXd& x) const {
  const int H = hidden(), D = inputs();
  Eigen::VectorXd sig = sigmoid(bias_ + W_ * x);
  Eigen::VectorXd g = (w_.array() * sig.array() * (1.0 - sig.array())).matrix();
  Eigen::VectorXd out(1 + 2 * H + H * D);
  out[0] = 1.0;
  out.segment(1, H) = sig;
  out.segment(1 + H, H) = g;
  for (int j = 0; j < D; ++j) out.segment(1 + 2 * H + j * H, H) = g * x[j];
  return out;
}

Eigen::VectorXd ValueNetwork::parameters() const {
  const int H = hidden(), D = inputs();
  Eigen::VectorXd t(1 + 2 * H + H * D);
  t[0] = out_bias_;
  t.segment(1, H) = w_;
  t.segment(1 + H, H) = bias_;
  t.segment(1 + 2 * H, H * D) = Eigen::Map<const Eigen::VectorXd>(W_.data(), H * D);
  return t;
}

void ValueNetwork::set_parameters(const Eigen::VectorXd& t) {
  const int H = hidden(), D = inputs();
  out_bias_ = t[0];
  w_ = t.segment(1, H);
  bias_ = t.segment(1 + H, H);
  W_ = Eigen::Map<const Eigen::MatrixXd>(t.data() + 1 + 2 * H, H, D);
}

nlohmann::json ValueNetwork::to_json() const {
  Eigen::VectorXd t = parameters();
  return {
      {"inputs", inputs()}, {"hidden", hidden()}, {"parameters", std::vector<double>(t.data(), t.data() + t.size())}};
}

ValueNetwork ValueNetwork::from_json(const nlohmann::json& j, const std::string& src) {
  auto bad = [&](const std::string& why) { throw InputError(src, "field \"network\"", why); };
  if (!j.is_object() || !j.contains("inputs") || !j.contains("hidden") || !j.contains("parameters")) bad("incomplete");
  if (!j["inputs"].is_number_integer() || !j["hidden"].is_number_integer() || !j["parameters"].is_array())
    bad("wrong types");
  auto D = j["inputs"].get<std::int64_t>(), H = j["hidden"].get<std::int64_t>();
  if (D < 1 || H < 1 || D > 10'000'000 || H > 100'000) bad("sizes out of range");
  const auto& p = j["parameters"];
  if (p.size() != static_cast<std::size_t>(1 + 2 * H + H * D)) bad("parameter count does not match the sizes");
  Eigen::VectorXd t(p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!p[k].is_number()) bad(fmt::format("parameter {} is not a number", k));
    t[static_cast<Eigen::Index>(k)] = p[k].get<double>();
    if (!std::isfinite(t[static_cast<Eigen::Index>(k)])) bad(fmt::format("parameter {} is not finite", k));
  }
  ValueNetwork net(static_cast<int>(D), static_cast<int>(H), 0);
  net.set_parameters(t);
  return net;
}

}  // namespace vp::rl
