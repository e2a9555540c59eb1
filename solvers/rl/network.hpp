// The value network of Kaba et al. 2017 §5.1: one hidden layer of sigmoid units
// and an affine output, Phi = b + sum_i w_i sigma_i (eq. 5), with the gradients
// of eq. 6. Inputs are binary and sparse (the chosen views, plus a one-hot
// action for SARSA / Watkins-Q), so a forward pass sums the weight columns of
// the active inputs: z = b_hidden + sum_{j active} W.col(j). Eligibility traces
// are nonzero only on columns that were active during the episode, so they are
// kept as a short list of columns and every update touches only those.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vp::rl {

class ValueNetwork {
 public:
  ValueNetwork() = default;
  ValueNetwork(int inputs, int hidden, std::uint64_t seed);

  int inputs() const { return static_cast<int>(W_.cols()); }
  int hidden() const { return static_cast<int>(W_.rows()); }

  // Hidden pre-activation of a set of active inputs.
  Eigen::VectorXd preactivation(const std::vector<std::int32_t>& active) const;
  // Phi for pre-activation z plus (optionally, extra >= 0) one more active input.
  double value(const Eigen::VectorXd& z, std::int32_t extra = -1) const;
  // Phi by a full dense forward pass over x (tests compare it to the sparse path).
  double value_dense(const Eigen::VectorXd& x) const;
  Eigen::Ref<const Eigen::VectorXd> weight_column(std::int32_t j) const { return W_.col(j); }

  // --- eligibility traces (eq. 6 gradients accumulated) ---
  void clear_traces();
  void decay_traces(double factor);
  // e += grad Phi at (active inputs, extra) with pre-activation z.
  void accumulate(const Eigen::VectorXd& z, const std::vector<std::int32_t>& active, std::int32_t extra);
  // theta += step * e.
  void apply(double step);

  // Gradient of Phi with respect to every parameter, flattened as
  // [out_bias, w (H), hidden_bias (H), W column-major (H x D)] (tests).
  Eigen::VectorXd gradient_dense(const Eigen::VectorXd& x) const;
  Eigen::VectorXd parameters() const;
  void set_parameters(const Eigen::VectorXd& theta);

  nlohmann::json to_json() const;
  static ValueNetwork from_json(const nlohmann::json& j, const std::string& source);

 private:
  double out_bias_ = 0;   // b of eq. 5
  Eigen::VectorXd w_;     // w_i of eq. 5
  Eigen::VectorXd bias_;  // b_i of eq. 6a
  Eigen::MatrixXd W_;     // w_ij of eq. 6b, hidden x inputs, column-major
  // traces
  double e_out_ = 0;
  Eigen::VectorXd e_w_, e_bias_;
  std::vector<std::int32_t> e_cols_;
  std::vector<Eigen::VectorXd> e_col_vals_;
  std::vector<std::int32_t> col_slot_;  // input -> index in e_cols_, -1
};

}  // namespace vp::rl
