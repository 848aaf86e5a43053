#include "riembez/methods/paper_composite.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "riembez/core/error.hpp"
#include "riembez/geometry/manifold_model.hpp"
#include "riembez/geometry/quaternion.hpp"
#include "riembez/geometry/special_orthogonal.hpp"
#include "riembez/methods/flat_paper.hpp"

namespace riembez::paper {

double c1_tie_coefficient(int j, int N, const std::vector<double>& steps) {
  if (!steps.empty()) return -flat::c1_tie_ratio(steps, j);
  // Degree 2 against 3 at knot 1: 2 Log(Z1-) = -3 Log(Z1+), so -2/3;
  // degree 3 against 2 at knot N-1: -3/2; cubic against cubic: -1.
  // For N = 2 (not used by the paper) both ends are quadratic: -1.
  if (N == 2) return -1.0;
  if (j == 1) return -2.0 / 3.0;
  if (j == N - 1) return -1.5;
  return -1.0;
}

Mat c1_plus(const Manifold& M, const Mat& Rj, const Mat& Zminus_j, int j, int N, const std::vector<double>& steps) {
  const double c = c1_tie_coefficient(j, N, steps);
  if (c == -1.0) return M.symmetry(Rj, Zminus_j);  // exact geodesic symmetry
  return M.exp(Rj, M.log(Rj, Zminus_j) * c);
}

std::vector<Mat> c1_plus_from_minus(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zminus,
                                    const std::vector<double>& steps) {
  const int N = static_cast<int>(R.size()) - 1;
  std::vector<Mat> Zplus;
  Zplus.reserve(Zminus.size());
  for (int j = 1; j <= N - 1; ++j) Zplus.push_back(c1_plus(M, R[j], Zminus[j - 1], j, N, steps));
  return Zplus;
}

int wrapped_tie(const Manifold& M, const std::vector<Mat>& R, const std::vector<Mat>& Zminus,
                const std::vector<double>& steps) {
  const int N = static_cast<int>(R.size()) - 1;
  for (int j = 1; j <= N - 1; ++j) {
    const double c = std::abs(c1_tie_coefficient(j, N, steps));
    const Mat& Rj = R[static_cast<std::size_t>(j)];
    try {
      if (!(c * M.injectivity_fraction(Rj, M.log(Rj, Zminus[static_cast<std::size_t>(j) - 1])) < 1.0)) return j;
    } catch (const CutLocusError&) {
      return j;  // Z_j^- itself on the cut locus of R_j
    }
  }
  return -1;
}

std::string wrapped_tie_note(int j) {
  if (j < 0) return {};
  return "the C1 tie at knot " + std::to_string(j) + " puts Z_" + std::to_string(j) + "^+ past the cut locus of R_" +
         std::to_string(j) + ": the exponential wraps and the curve is not C1 there";
}

std::vector<std::vector<Mat>> composite_segments(const std::vector<Mat>& R, const std::vector<Mat>& Zminus,
                                                 const std::vector<Mat>& Zplus) {
  const int N = static_cast<int>(R.size()) - 1;
  std::vector<std::vector<Mat>> seg;
  seg.push_back({R[0], Zminus[0], R[1]});
  for (int i = 2; i <= N - 1; ++i) seg.push_back({R[i - 1], Zplus[i - 2], Zminus[i - 1], R[i]});
  seg.push_back({R[N - 1], Zplus[N - 2], R[N]});
  return seg;
}

namespace {
/// The curve of solution.control_points (Z_1^-, Z_1^+, Z_2^-, ...: Z_j^- at
/// 2(j - 1), Z_j^+ at 2(j - 1) + 1) and R. Segment a (0-based) of N:
/// (R_0, Z_1^-, R_1), (R_a, Z_a^+, Z_{a+1}^-, R_{a+1}), (R_{N-1}, Z_{N-1}^+,
/// R_N), as composite_segments, read in place (no nested copy: issue 6).
void curve_from_labelled(Solution& solution, const InterpolationProblem& problem, const std::vector<Mat>& R) {
  const int N = static_cast<int>(R.size()) - 1;
  std::vector<int> degrees(static_cast<std::size_t>(N), 3);
  degrees.front() = 2;
  degrees.back() = 2;
  const LabelledPoints& Z = solution.control_points;
  const auto minus = [&](int j) { return Z.matrix(2 * static_cast<std::size_t>(j - 1)); };
  const auto plus = [&](int j) { return Z.matrix(2 * static_cast<std::size_t>(j - 1) + 1); };
  const auto control = [&](int a, int j) -> Mat {
    const std::size_t ua = static_cast<std::size_t>(a);
    if (j == 0) return R[ua];
    if (j == degrees[ua]) return R[ua + 1];
    if (a == 0) return minus(1);
    if (a == N - 1 && degrees[ua] == 2) return plus(N - 1);
    return j == 1 ? plus(a) : minus(a + 1);
  };
  if (problem.uniform_times())
    solution.curve = std::make_shared<BezierSpline>(problem.manifold, problem.t0, problem.dt, degrees, control);
  else
    solution.curve = std::make_shared<BezierSpline>(problem.manifold, problem.times, degrees, control);
}

void fill_labelled(Solution& solution, const std::vector<Mat>& Zminus, const std::vector<Mat>& Zplus) {
  solution.control_points.clear();
  solution.control_points.reserve(2 * Zminus.size(), Zminus.empty() ? 0 : static_cast<std::size_t>(Zminus[0].size()),
                                  4 + std::to_string(Zminus.size()).size());
  for (std::size_t j = 0; j < Zminus.size(); ++j) {
    solution.control_points.emplace_back("Z" + std::to_string(j + 1) + "-", Zminus[j]);
    solution.control_points.emplace_back("Z" + std::to_string(j + 1) + "+", Zplus[j]);
  }
}
}  // namespace

void fill_solution(Solution& solution, const InterpolationProblem& problem, const std::vector<Mat>& R,
                   const std::vector<Mat>& Zminus, const std::vector<Mat>& Zplus) {
  fill_labelled(solution, Zminus, Zplus);
  curve_from_labelled(solution, problem, R);
}

void fill_solution(Solution& solution, const InterpolationProblem& problem, const std::vector<Mat>& R,
                   std::vector<Mat>&& Zminus, std::vector<Mat>&& Zplus) {
  fill_labelled(solution, Zminus, Zplus);
  std::vector<Mat>().swap(Zminus);  // the labelled copy is the only one now
  std::vector<Mat>().swap(Zplus);
  curve_from_labelled(solution, problem, R);
}

Eigen::RowVectorXd flatten(const Mat& m) {
  return Eigen::Map<const Eigen::RowVectorXd>(m.data(), m.size());
}

Mat unflatten(const Eigen::RowVectorXd& v, int rows, int cols) {
  return Eigen::Map<const Mat>(v.data(), rows, cols);
}

Mat to_frame(const Manifold& M, const Mat& p, const Mat& v) { return M.is_lie_group() ? M.to_algebra(p, v) : v; }
Mat from_frame(const Manifold& M, const Mat& p, const Mat& xi) {
  return M.is_lie_group() ? M.from_algebra(p, xi) : xi;
}

Mat data_log(const Manifold& M, const std::vector<Mat>& R, int i, int k, const std::string& who, double* length) {
  try {
    const Mat v = M.log(R[i], R[k]);
    if (length) *length = M.norm(R[i], v);
    return to_frame(M, R[i], v);
  } catch (const CutLocusError& e) {
    std::ostringstream os;
    os << who << ": data points " << i << " and " << k << " are on each other's cut locus, so Log_{R_" << i
       << "}(R_" << k << ") is not unique (Theorem 1 needs the data sufficiently close): " << e.what();
    throw CutLocusError(os.str(), R[i], R[k]);
  }
}

VectorReading vector_reading(const Manifold& M, const Options& options) {
  const std::string r = options.get_string("transport", M.is_lie_group() ? "left" : "parallel");
  if (r == "parallel") return VectorReading::ParallelTransport;
  if (r == "left") {
    if (!M.is_lie_group())
      throw InputError("option 'transport'", "'left' needs a Lie group; " + M.name() + " has none (use parallel)");
    return VectorReading::LeftTrivialisation;
  }
  throw InputError("option 'transport'", "expected left or parallel, got '" + r + "'");
}

Mat carry(const Manifold& M, VectorReading reading, const Mat& from, const Mat& v, const Mat& to) {
  if (reading == VectorReading::LeftTrivialisation) return M.from_algebra(to, M.to_algebra(from, v));
  return M.transport(from, to, v);
}

std::pair<Mat, Mat> recursion_vectors(const Manifold& M, VectorReading reading, const Mat& Ri, const Mat& a,
                                      const Mat& b, const Mat& base) {
  const Mat vel_end = -M.log(b, a);  // alpha'(1, a, b), a vector at b
  const Mat W = M.symmetry(Ri, b);
  const Mat v1 = M.dsymmetry(Ri, b, vel_end), v2 = M.log(b, Ri);
  if (reading == VectorReading::LeftTrivialisation) return {M.to_algebra(W, v1), M.to_algebra(b, v2)};
  return {to_frame(M, base, carry(M, reading, W, v1, base)), to_frame(M, base, carry(M, reading, b, v2, base))};
}

namespace {
/// The pair (R_i, R_k) at distance d added to `far` when d exceeds pi/2.
void note_distance(FarPairs& far, int i, int k, double d, bool& this_solve_far) {
  if (!(d > FarPairs::kDistance)) return;
  ++far.pairs;
  this_solve_far = true;
  if (d > far.max_distance) {
    far.max_distance = d;
    far.max_i = i;
    far.max_k = k;
  }
}

/// Log_{R_i} R_k in the frame at R_i (data_log), its length added to `far`
/// when it exceeds pi/2: the length of the principal log is the distance.
Mat solve_term(const Manifold& M, const std::vector<Mat>& R, int i, int k, const char* who, FarPairs* far,
               bool& this_solve_far) {
  if (!far) return data_log(M, R, i, k, who);
  double d = 0.0;
  const Mat v = data_log(M, R, i, k, who, &d);
  note_distance(*far, i, k, d, this_solve_far);
  return v;
}
}  // namespace

std::string FarPairs::note(int total_solves) const {
  if (pairs == 0) return {};
  std::ostringstream os;
  os.precision(3);
  os << "Theorem 1 hypothesis broken: " << solves << " of " << total_solves
     << " tangent-space solves used data points more than pi/2 apart (" << pairs << " pairs; farthest R_" << max_i
     << " and R_" << max_k << ", distance " << max_distance << ")";
  return os.str();
}

Mat algorithm1_control(const Manifold& M, const std::vector<Mat>& R, int i, FarPairs* far,
                       const std::vector<double>& steps) {
  const int N = static_cast<int>(R.size()) - 1;
  const Eigen::VectorXd w = steps.empty() ? flat::msa_weights_row(N, i) : flat::msa_weights_row(steps, i);
  Mat y = Mat::Zero(R[i].rows(), R[i].cols());
  bool this_solve_far = false;
  for (int k = 0; k <= N; ++k) {
    if (k == i || w(k) == 0.0) continue;  // Log_{R_i}(R_i) = 0
    y += w(k) * solve_term(M, R, i, k, "Algorithm 1", far, this_solve_far);
  }
  if (this_solve_far) ++far->solves;
  return M.exp(R[i], from_frame(M, R[i], y));
}

Mat algorithm1_natural_velocity(const Manifold& M, const std::vector<Mat>& R, int i, const std::vector<double>& steps,
                                FarPairs* far) {
  const int N = static_cast<int>(R.size()) - 1;
  const Eigen::VectorXd w = flat::natural_velocity_weights(steps, i);
  Mat y = Mat::Zero(R[i].rows(), R[i].cols());
  bool this_solve_far = false;
  for (int k = 0; k <= N; ++k) {
    if (k == i || w(k) == 0.0) continue;
    y += w(k) * solve_term(M, R, i, k, "Algorithm 1", far, this_solve_far);
  }
  if (this_solve_far) ++far->solves;
  return from_frame(M, R[i], y);
}

namespace {
/// Algorithm 1 at knot i with the weights of `win`.
Mat windowed_control(const Manifold& M, const std::vector<Mat>& R, int i, const flat::WeightWindow& win,
                     FarPairs* far) {
  Mat y = Mat::Zero(R[i].rows(), R[i].cols());
  bool this_solve_far = false;
  for (Eigen::Index j = 0; j < win.weights.size(); ++j) {
    const int k = win.k_begin + static_cast<int>(j);
    if (k == i || win.weights(j) == 0.0) continue;
    y += win.weights(j) * solve_term(M, R, i, k, "sa-c1-local", far, this_solve_far);
  }
  if (this_solve_far) ++far->solves;
  return M.exp(R[i], from_frame(M, R[i], y));
}

/// algorithm1_controls_local on SO(3). In the algebra Log_{R_i} R_k is
/// hat(w_ik), w_ik the rotation vector of R_i^T R_k: 2 log(d) for the unit
/// quaternion d = q_i* q_k taken with d.w >= 0 (the principal log: angles in
/// [0, pi]). q_k* q_i is the conjugate of d, to the bit (the same products,
/// summed in the same order, negated), so w_ki = -w_ik: each pair is
/// computed once, in the row of the earlier point, and the later knot reads
/// it negated. Row a holds w_{a,a+d}, d = 1..h+1; knot i reads rows
/// i-h-1..i, so h + 2 rows (and the quaternions of h + 2 points) are kept.
/// A pair within 0.02 of pi (d.w < sin 0.01 ~ 0.01), where the log is
/// ill-conditioned and the cut locus near, is taken from data_log when a
/// knot uses it: that log, its cut-locus test and its error are the
/// knot-by-knot path's.
class So3WindowedControls {
 public:
  /// The pair store grows like h^2 (40 bytes a pair): wider windows take
  /// the knot-by-knot path, whose memory is O(h).
  static constexpr int kMaxHalfWidth = 128;

  So3WindowedControls(const Manifold& M, const std::vector<Mat>& R, int half_width, FarPairs* far)
      : M_(M), R_(R), N_(static_cast<int>(R.size()) - 1), h_(half_width), far_(far), windows_(N_, half_width),
        q_(static_cast<std::size_t>(h_ + 2)), rows_(static_cast<std::size_t>(h_ + 2) * (h_ + 1)) {}

  std::vector<Mat> run() {
    std::vector<Mat> Z;
    Z.reserve(static_cast<std::size_t>(N_ - 1));
    for (int b = 0; b <= std::min(N_, h_ + 1); ++b) q_[slot(b)] = quat::from_rotation(R_[b]);
    fill_row(0);
    for (int i = 1; i <= N_ - 1; ++i) {
      if (i + h_ + 1 <= N_) q_[slot(i + h_ + 1)] = quat::from_rotation(R_[i + h_ + 1]);
      fill_row(i);
      Z.push_back(control(i));
    }
    return Z;
  }

 private:
  struct PairLog {
    Eigen::Vector3d w;  ///< w_{a,b} (unused when near_pi)
    double length = 0;  ///< |Log_{R_a} R_b| = sqrt(2) |w| (the Frobenius metric)
    bool near_pi = false;
  };
  static constexpr double kNearPiCosHalf = 0.01;

  // The ring slot of point (or row) a; the loops step slots by next_slot
  // rather than dividing for every pair.
  std::size_t slot(int a) const { return static_cast<std::size_t>(a % (h_ + 2)); }
  std::size_t next_slot(std::size_t s) const { return s + 1 == q_.size() ? 0 : s + 1; }
  PairLog* row(std::size_t s) { return rows_.data() + s * static_cast<std::size_t>(h_ + 1); }

  void fill_row(int a) {
    const quat::Quaternion<double> qa_conj = conj(q_[slot(a)]);
    PairLog* out = row(slot(a));
    std::size_t sb = slot(a);
    for (int d = 1; d <= h_ + 1 && a + d <= N_; ++d) {
      sb = next_slot(sb);
      quat::Quaternion<double> rel = qa_conj * q_[sb];
      if (rel.w < 0.0) rel = -rel;
      PairLog& p = out[d - 1];
      p.near_pi = rel.w < kNearPiCosHalf;
      if (p.near_pi) continue;
      p.w = 2.0 * quat::log_unit(rel);
      p.length = std::sqrt(2.0 * p.w.squaredNorm());
    }
  }

  Mat control(int i) {
    const flat::WeightWindow& win = windows_(i);
    Eigen::Vector3d y = Eigen::Vector3d::Zero();
    bool this_solve_far = false;
    const PairLog* row_i = row(slot(i));
    std::size_t sk = slot(win.k_begin);  // the row of k while k < i
    for (Eigen::Index j = 0; j < win.weights.size(); ++j) {
      const int k = win.k_begin + static_cast<int>(j);
      const PairLog* row_k = row(sk);
      if (k < i) sk = next_slot(sk);
      if (k == i || win.weights(j) == 0.0) continue;
      const PairLog& p = k > i ? row_i[k - i - 1] : row_k[i - k - 1];
      Eigen::Vector3d w;
      double length = p.length;
      if (p.near_pi) {
        w = so::vee(so::Mat3<double>(data_log(M_, R_, i, k, "sa-c1-local", &length)));
      } else {
        w = k > i ? p.w : Eigen::Vector3d(-p.w);
      }
      if (far_) note_distance(*far_, i, k, length, this_solve_far);
      y += win.weights(j) * w;
    }
    if (this_solve_far) ++far_->solves;
    return R_[i] * so::exp3(y);
  }

  const Manifold& M_;
  const std::vector<Mat>& R_;
  int N_, h_;
  FarPairs* far_;
  flat::WeightWindows windows_;
  std::vector<quat::Quaternion<double>> q_;
  std::vector<PairLog> rows_;
};
}  // namespace

Mat algorithm1_control_local(const Manifold& M, const std::vector<Mat>& R, int i, int half_width, FarPairs* far,
                             const std::vector<double>& steps) {
  const int N = static_cast<int>(R.size()) - 1;
  return windowed_control(
      M, R, i, steps.empty() ? flat::msa_weights_window(N, i, half_width) : flat::msa_weights_window(steps, i, half_width),
      far);
}

std::vector<Mat> algorithm1_controls_local(const Manifold& M, const std::vector<Mat>& R, int half_width,
                                           FarPairs* far, const std::vector<double>& steps) {
  const int N = static_cast<int>(R.size()) - 1;
  // The SO(3) pair store holds pairs up to h + 1 apart; non-uniform windows
  // may widen beyond that, so they take the knot-by-knot path.
  if (steps.empty() && M.is<SpecialOrthogonal>() && M.rows() == 3 && N >= 3 && half_width >= 1 &&
      half_width <= So3WindowedControls::kMaxHalfWidth)
    return So3WindowedControls(M, R, half_width, far).run();
  std::vector<Mat> Z;
  Z.reserve(static_cast<std::size_t>(std::max(N - 1, 0)));
  flat::WeightWindows windows(N, half_width, steps);
  for (int i = 1; i <= N - 1; ++i) Z.push_back(windowed_control(M, R, i, windows(i), far));
  return Z;
}

}  // namespace riembez::paper
