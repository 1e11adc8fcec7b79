#include "classifiers/smo_solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace centrist::classifiers {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTau = 1e-12;  // LIBSVM's TAU: floor of a non-positive curvature

// A same-label pair moves along a_i + a_j = sum: LIBSVM clips it to the box
// in two symmetric steps, a above its bound C_a or b below 0 (this function
// once with (a_i, a_j), once with (a_j, a_i)).
void clip_same_label(double& a, double& b, double sum, double Ca) {
  if (sum > Ca) {
    if (a > Ca) {
      a = Ca;
      b = sum - Ca;
    }
  } else if (b < 0.0) {
    b = 0.0;
    a = sum;
  }
}

enum Status : std::uint8_t { kLower, kUpper, kFree };

// LIBSVM's Solver for C-SVC, written over an explicit active list instead of
// swapping variables (the kernel rows stay in the caller's order).
class Solver {
 public:
  Solver(KernelRows& K, const std::vector<std::int8_t>& y, const std::vector<double>& C, const SmoParams& params,
         const std::function<void()>& poll)
      : K_(K), n_(K.size()), y_(y), C_(C), params_(params), poll_(poll) {
    QD_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      QD_[i] = K_.diagonal(i);
      yd_.push_back(y_[i]);
    }
    alpha_.assign(n_, 0.0);
    G_.assign(n_, -1.0);  // gradient of the objective at a = 0: Q a - e
    G_bar_.assign(n_, 0.0);
    status_.assign(n_, kLower);
    active_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) active_[i] = static_cast<std::uint32_t>(i);
    in_active_.assign(n_, 1);
  }

  SmoResult run() {
    std::int64_t iter = 0;
    std::int64_t counter = static_cast<std::int64_t>(std::min<std::size_t>(n_, 1000)) + 1;
    bool converged = false;
    while (iter < params_.max_iterations) {
      if (--counter == 0) {
        counter = static_cast<std::int64_t>(std::min<std::size_t>(n_, 1000));
        if (params_.shrinking) shrink();
        if (poll_) poll_();
      }
      std::size_t i = 0, j = 0;
      if (select_working_set(i, j)) {
        // Optimal on the active set: check the whole problem.
        reconstruct_gradient();
        activate_all();
        if (select_working_set(i, j)) {
          converged = true;
          break;
        }
        counter = 1;  // shrink again at the next iteration
      }
      ++iter;
      update(i, j);
    }
    if (!converged) {
      reconstruct_gradient();
      activate_all();
    }
    SmoResult result;
    result.alpha = alpha_;
    result.bias = -rho();
    result.stats.iterations = iter;
    result.stats.converged = converged;
    double v = 0;
    for (std::size_t t = 0; t < n_; ++t) v += alpha_[t] * (G_[t] - 1.0);
    result.stats.objective = v / 2.0;
    result.stats.max_violation = violation();
    for (std::size_t t = 0; t < n_; ++t) {
      result.stats.support_vectors += alpha_[t] > 0.0;
      result.stats.bounded_support_vectors += status_[t] == kUpper;
    }
    return result;
  }

 private:
  bool is_upper(std::size_t i) const noexcept { return status_[i] == kUpper; }
  bool is_lower(std::size_t i) const noexcept { return status_[i] == kLower; }
  void update_status(std::size_t i) noexcept {
    status_[i] = alpha_[i] >= C_[i] ? kUpper : (alpha_[i] <= 0.0 ? kLower : kFree);
  }

  // Fan, Chen & Lin's WSS 2 (LIBSVM select_working_set). Returns true when
  // the active set is optimal within the tolerance.
  bool select_working_set(std::size_t& out_i, std::size_t& out_j) {
    double Gmax = -kInf;   // max over I_up of -y G
    double Gmax2 = -kInf;  // max over I_low of y G
    std::int64_t Gmax_idx = -1;
    std::int64_t Gmin_idx = -1;
    double obj_diff_min = kInf;
    for (const std::uint32_t t : active_) {
      if (y_[t] == +1) {
        if (!is_upper(t) && -G_[t] >= Gmax) {
          Gmax = -G_[t];
          Gmax_idx = t;
        }
      } else if (!is_lower(t) && G_[t] >= Gmax) {
        Gmax = G_[t];
        Gmax_idx = t;
      }
    }
    const std::size_t i = Gmax_idx >= 0 ? static_cast<std::size_t>(Gmax_idx) : 0;
    const float* Ki = Gmax_idx >= 0 ? K_.row(i) : nullptr;
    // The second index: the largest decrease of the objective (LIBSVM's
    // second-order choice) among the violating t.
    const auto consider = [&](std::uint32_t t, double grad_diff) {
      if (!(grad_diff > 0.0) || Ki == nullptr) return;
      const double quad = QD_[i] + QD_[t] - 2.0 * static_cast<double>(Ki[t]);
      const double obj = -(grad_diff * grad_diff) / (quad > 0.0 ? quad : kTau);
      if (obj <= obj_diff_min) {
        Gmin_idx = t;
        obj_diff_min = obj;
      }
    };
    for (const std::uint32_t t : active_) {
      if (y_[t] == +1) {
        if (!is_lower(t)) {
          if (G_[t] >= Gmax2) Gmax2 = G_[t];
          consider(t, Gmax + G_[t]);
        }
      } else if (!is_upper(t)) {
        if (-G_[t] >= Gmax2) Gmax2 = -G_[t];
        consider(t, Gmax - G_[t]);
      }
    }
    if (Gmax + Gmax2 < params_.tolerance || Gmin_idx < 0) return true;
    out_i = i;
    out_j = static_cast<std::size_t>(Gmin_idx);
    return false;
  }

  // Two-variable subproblem, clipped to the box (LIBSVM Solver::Solve).
  void update(std::size_t i, std::size_t j) {
    const float* Ki = K_.row(i);
    const float* Kj = K_.row(j);
    const double Ci = C_[i];
    const double Cj = C_[j];
    const double old_ai = alpha_[i];
    const double old_aj = alpha_[j];
    double& ai = alpha_[i];
    double& aj = alpha_[j];
    double quad = QD_[i] + QD_[j] - 2.0 * static_cast<double>(Ki[j]);
    if (quad <= 0.0) quad = kTau;
    if (y_[i] != y_[j]) {
      const double delta = (-G_[i] - G_[j]) / quad;
      const double diff = ai - aj;
      ai += delta;
      aj += delta;
      if (diff > 0.0) {
        if (aj < 0.0) {
          aj = 0.0;
          ai = diff;
        }
      } else if (ai < 0.0) {
        ai = 0.0;
        aj = -diff;
      }
      if (diff > Ci - Cj) {
        if (ai > Ci) {
          ai = Ci;
          aj = Ci - diff;
        }
      } else if (aj > Cj) {
        aj = Cj;
        ai = Cj + diff;
      }
    } else {
      const double delta = (G_[i] - G_[j]) / quad;
      const double sum = ai + aj;
      ai -= delta;
      aj += delta;
      clip_same_label(ai, aj, sum, Ci);
      clip_same_label(aj, ai, sum, Cj);
    }
    // G += Q_i da_i + Q_j da_j over the active set, Q_it = y_i y_t K_it.
    const double ci = yd_[i] * (ai - old_ai);
    const double cj = yd_[j] * (aj - old_aj);
    if (active_.size() == n_) {
      for (std::size_t t = 0; t < n_; ++t) {
        G_[t] += yd_[t] * (static_cast<double>(Ki[t]) * ci + static_cast<double>(Kj[t]) * cj);
      }
    } else {
      for (const std::uint32_t t : active_) {
        G_[t] += yd_[t] * (static_cast<double>(Ki[t]) * ci + static_cast<double>(Kj[t]) * cj);
      }
    }
    // G_bar = sum over upper-bounded a_t of C_t Q_t, over all variables.
    const bool ui = is_upper(i);
    const bool uj = is_upper(j);
    update_status(i);
    update_status(j);
    if (ui != is_upper(i)) add_to_G_bar(Ki, (ui ? -1.0 : 1.0) * Ci * yd_[i]);
    if (uj != is_upper(j)) add_to_G_bar(Kj, (uj ? -1.0 : 1.0) * Cj * yd_[j]);
  }

  void add_to_G_bar(const float* Kr, double scale) noexcept {
    for (std::size_t t = 0; t < n_; ++t) G_bar_[t] += scale * yd_[t] * static_cast<double>(Kr[t]);
  }

  bool be_shrunk(std::size_t i, double Gmax1, double Gmax2) const noexcept {
    if (is_upper(i)) return y_[i] == +1 ? -G_[i] > Gmax1 : -G_[i] > Gmax2;
    if (is_lower(i)) return y_[i] == +1 ? G_[i] > Gmax2 : G_[i] > Gmax1;
    return false;
  }

  void shrink() {
    double Gmax1 = -kInf;  // max over I_up of -y G
    double Gmax2 = -kInf;  // max over I_low of y G
    for (const std::uint32_t t : active_) {
      if (y_[t] == +1) {
        if (!is_upper(t)) Gmax1 = std::max(Gmax1, -G_[t]);
        if (!is_lower(t)) Gmax2 = std::max(Gmax2, G_[t]);
      } else {
        if (!is_upper(t)) Gmax2 = std::max(Gmax2, -G_[t]);
        if (!is_lower(t)) Gmax1 = std::max(Gmax1, G_[t]);
      }
    }
    if (!unshrunk_ && Gmax1 + Gmax2 <= params_.tolerance * 10.0) {
      // Close to the end: bring everything back once, with exact gradients.
      unshrunk_ = true;
      reconstruct_gradient();
      activate_all();
    }
    std::size_t kept = 0;
    for (const std::uint32_t t : active_) {
      if (be_shrunk(t, Gmax1, Gmax2)) {
        in_active_[t] = 0;
      } else {
        active_[kept++] = t;
      }
    }
    active_.resize(kept);
  }

  // Exact gradients of the inactive variables: G = G_bar - e + sum over
  // free a_i of a_i Q_i (shrunk variables are all at a bound).
  void reconstruct_gradient() {
    if (active_.size() == n_) return;
    for (std::size_t t = 0; t < n_; ++t) {
      if (!in_active_[t]) G_[t] = G_bar_[t] - 1.0;
    }
    for (const std::uint32_t i : active_) {
      if (status_[i] != kFree) continue;
      const float* Ki = K_.row(i);
      const double c = alpha_[i] * yd_[i];
      for (std::size_t t = 0; t < n_; ++t) {
        if (!in_active_[t]) G_[t] += c * yd_[t] * static_cast<double>(Ki[t]);
      }
    }
  }

  void activate_all() {
    if (active_.size() == n_) return;
    active_.resize(n_);
    for (std::size_t t = 0; t < n_; ++t) active_[t] = static_cast<std::uint32_t>(t);
    std::fill(in_active_.begin(), in_active_.end(), 1);
  }

  double rho() const noexcept {
    double ub = kInf, lb = -kInf, sum_free = 0;
    std::size_t nr_free = 0;
    for (std::size_t t = 0; t < n_; ++t) {
      const double yG = yd_[t] * G_[t];
      if (is_upper(t)) {
        if (y_[t] == -1) ub = std::min(ub, yG);
        else lb = std::max(lb, yG);
      } else if (is_lower(t)) {
        if (y_[t] == +1) ub = std::min(ub, yG);
        else lb = std::max(lb, yG);
      } else {
        ++nr_free;
        sum_free += yG;
      }
    }
    return nr_free > 0 ? sum_free / static_cast<double>(nr_free) : (ub + lb) / 2.0;
  }

  // m(a) - M(a) over all variables: max over I_up of -y G minus min over I_low.
  double violation() const noexcept {
    double m = -kInf, M = kInf;
    for (std::size_t t = 0; t < n_; ++t) {
      const double v = -yd_[t] * G_[t];
      const bool up = (y_[t] == +1) ? !is_upper(t) : !is_lower(t);
      const bool low = (y_[t] == +1) ? !is_lower(t) : !is_upper(t);
      if (up) m = std::max(m, v);
      if (low) M = std::min(M, v);
    }
    return (m == -kInf || M == kInf) ? 0.0 : m - M;
  }

  KernelRows& K_;
  std::size_t n_;
  const std::vector<std::int8_t>& y_;
  const std::vector<double>& C_;
  const SmoParams& params_;
  const std::function<void()>& poll_;
  std::vector<double> yd_;
  std::vector<double> QD_;
  std::vector<double> alpha_;
  std::vector<double> G_;
  std::vector<double> G_bar_;
  std::vector<std::uint8_t> status_;
  std::vector<std::uint32_t> active_;
  std::vector<std::uint8_t> in_active_;
  bool unshrunk_ = false;
};

}  // namespace

void SmoParams::validate() const {
  if (!(std::isfinite(tolerance) && tolerance > 0.0)) {
    throw std::invalid_argument("SmoParams: tolerance must be finite and > 0, got " + std::to_string(tolerance));
  }
  if (max_iterations < 1) {
    throw std::invalid_argument("SmoParams: max_iterations must be >= 1, got " + std::to_string(max_iterations));
  }
}

SmoResult solve_smo(KernelRows& K, const std::vector<std::int8_t>& y, const std::vector<double>& C,
                    const SmoParams& params, const std::function<void()>& poll) {
  params.validate();
  const std::size_t n = K.size();
  if (y.size() != n || C.size() != n) {
    throw std::invalid_argument("solve_smo: " + std::to_string(n) + " kernel rows, " + std::to_string(y.size()) +
                                " labels, " + std::to_string(C.size()) + " bounds");
  }
  bool pos = false, neg = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (y[i] != 1 && y[i] != -1) throw std::invalid_argument("solve_smo: label " + std::to_string(y[i]) + " is not +-1");
    if (!(std::isfinite(C[i]) && C[i] > 0.0)) throw std::invalid_argument("solve_smo: C must be finite and > 0");
    pos |= y[i] == 1;
    neg |= y[i] == -1;
  }
  if (!pos || !neg) throw std::invalid_argument("solve_smo: both labels +1 and -1 are needed");
  return Solver(K, y, C, params, poll).run();
}

}  // namespace centrist::classifiers
