// Flat (R^m) part of Samir & Adouani, GSI 2019, section 2, with ERRATA 1-7.
// See riembez/methods/flat_paper.hpp for the conventions and the derivations.
#include "riembez/methods/flat_paper.hpp"

#include "riembez/core/error.hpp"
#include "riembez/curves/knots.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace riembez::flat {

namespace {

// ---------------------------------------------------------------------------
// Input validation: every public entry point goes through these, so that no
// size mismatch reaches Eigen (whose asserts vanish in Release builds) and no
// NaN silently propagates into a curve.
// ---------------------------------------------------------------------------

void require_N(int N, const char* fn) {
  if (N < kMinSegments) {
    throw MethodError(std::string("riembez::flat::") + fn + ": need N >= 3 segments (at least 4 points p_0..p_3), got N = " +
                                std::to_string(N));
  }
}

int check_P(const Eigen::MatrixXd& P, const char* fn) {
  const Eigen::Index rows = P.rows();
  if (rows - 1 < kMinSegments) {
    throw MethodError(std::string("riembez::flat::") + fn +
                                ": need at least 4 data points (N >= 3), got " + std::to_string(rows));
  }
  if (P.cols() < 1) throw MethodError(std::string("riembez::flat::") + fn + ": data dimension m must be >= 1");
  if (!P.allFinite()) throw MethodError(std::string("riembez::flat::") + fn + ": non-finite entry in data P");
  return static_cast<int>(rows - 1);
}

void check_controls(const Eigen::MatrixXd& B, int N, Eigen::Index m, const char* name, const char* fn) {
  if (B.rows() != N - 1 || B.cols() != m) {
    throw MethodError(std::string("riembez::flat::") + fn + ": " + name + " must be (N-1) x m = " +
                                std::to_string(N - 1) + " x " + std::to_string(m) + ", got " +
                                std::to_string(B.rows()) + " x " + std::to_string(B.cols()));
  }
  if (!B.allFinite()) throw MethodError(std::string("riembez::flat::") + fn + ": non-finite entry in " + name);
}

// ---------------------------------------------------------------------------
// Tridiagonal solver (Thomas algorithm). n x n system with sub-diagonal
// sub(r) = M(r, r-1) (sub(0) unused), diagonal diag(r), super-diagonal
// sup(r) = M(r, r+1) (sup(n-1) unused), several right-hand sides (columns).
// Only called on strictly diagonally dominant matrices, for which every pivot
// is non-zero and |sup(r)/pivot(r)| < 1, so no pivoting is needed and the
// elimination is backward stable.
// ---------------------------------------------------------------------------

Eigen::MatrixXd thomas(const Eigen::VectorXd& sub, const Eigen::VectorXd& diag, const Eigen::VectorXd& sup,
                       Eigen::MatrixXd rhs) {
  const Eigen::Index n = diag.size();
  Eigen::VectorXd c(n);  // modified super-diagonal
  double pivot = diag(0);
  c(0) = n > 1 ? sup(0) / pivot : 0.0;
  rhs.row(0) /= pivot;
  for (Eigen::Index r = 1; r < n; ++r) {
    pivot = diag(r) - sub(r) * c(r - 1);
    c(r) = r + 1 < n ? sup(r) / pivot : 0.0;
    rhs.row(r) = (rhs.row(r) - sub(r) * rhs.row(r - 1)) / pivot;
  }
  for (Eigen::Index r = n - 2; r >= 0; --r) rhs.row(r) -= c(r) * rhs.row(r + 1);
  return rhs;
}

// ---------------------------------------------------------------------------
// The bands of A and C (eqs. (7)-(10), ERRATA 3). Obtained by expanding (5)
// with the ties (2)-(4) substituted and taking grad/4 (tests re-derive them
// by numerical assembly of the energy). Indices are 1-based rows r = 1..N-1.
// ---------------------------------------------------------------------------

struct TriBands {
  Eigen::VectorXd sub, diag, sup;
};

TriBands msa_bands_A(int N) {
  const int n = N - 1;
  TriBands b{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  for (int r = 1; r <= n; ++r) {
    // Hessian/4 of (5): b_1^- gets 8 from the first quadratic and 8 from the
    // first cubic (through b_1^+ = 5/3 p_1 - 2/3 b_1^-); every other b_r^-
    // gets 18 from each of its two neighbouring segments (cubic or, for
    // r = N-1, the last quadratic through tie (4)).
    b.diag(r - 1) = (r == 1) ? 16.0 : 36.0;
    // Coupling b_r^- <-> b_{r+1}^- through the cubic between them; the
    // 2/3 of tie (2) turns the generic 9 into 6 for the first pair.
    if (r < n) b.sup(r - 1) = (r == 1) ? 6.0 : 9.0;
    if (r > 1) b.sub(r - 1) = (r == 2) ? 6.0 : 9.0;
  }
  return b;
}

// Non-zero entries of row r of C: coefficients of p_{r-1}, p_r, p_{r+1}.
// The rules are written so that N = 3 (row 2 is also row N-1) comes out right:
// the p_{r-1} entry is set by the left end (ties (2)), the p_r and p_{r+1}
// entries by the right end (tie (4)).
struct CRow {
  double prev, self, next;
};

CRow msa_C_row(int N, int r) {
  CRow c{};
  c.prev = (r == 1) ? 4.0 : (r == 2 ? 15.0 : 18.0);
  c.self = (r == 1) ? 18.0 : (r == N - 1 ? 33.0 : 36.0);
  c.next = (r == N - 1) ? -6.0 : 0.0;
  return c;
}

// C P without forming C: row r-1 of the result.
Eigen::MatrixXd msa_rhs(const Eigen::MatrixXd& P) {
  const int N = static_cast<int>(P.rows()) - 1;
  Eigen::MatrixXd rhs(N - 1, P.cols());
  for (int r = 1; r <= N - 1; ++r) {
    const CRow c = msa_C_row(N, r);
    rhs.row(r - 1) = c.prev * P.row(r - 1) + c.self * P.row(r) + c.next * P.row(r + 1);
  }
  return rhs;
}

// ---------------------------------------------------------------------------
// The C2 system (ERRATA 7), derived in the header comment of c2_exact_matrix:
// C2 at knot k is  left acceleration(k) = right acceleration(k)  with the C1
// ties substituted; each condition involves b_{k-1}^-, b_k^-, b_{k+1}^- only.
// ---------------------------------------------------------------------------

TriBands c2_bands(int N) {
  const int n = N - 1;
  TriBands b{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  // knot 1: 2 p0 - 4 x1 + 2 p1 = 6 (p1 - 2 b1+ + x2), b1+ = 5/3 p1 - 2/3 x1
  //         => 12 x1 + 6 x2 = 2 p0 + 16 p1, divided by 6.
  b.diag(0) = 2.0;
  b.sup(0) = 1.0;
  if (N == 3) {
    // knot 2 = N-1: 6 (b1+ - 2 x2 + p2) = 2 (p2 - 2 b2+ + p3), b2+ = 5/2 p2 - 3/2 x2
    //         => 2 x1 + 9 x2 = 5 p1 + 7 p2 - p3.
    b.sub(1) = 2.0;
    b.diag(1) = 9.0;
    return b;
  }
  // knot 2: 6 (b1+ - 2 x2 + p2) = 6 (p2 - 2 b2+ + x3), b2+ = 2 p2 - x2
  //         => 2/3 x1 + 4 x2 + x3 = 5/3 p1 + 4 p2.
  b.sub(1) = 2.0 / 3.0;
  b.diag(1) = 4.0;
  b.sup(1) = 1.0;
  // knots 3..N-2: x_{k-1} + 4 x_k + x_{k+1} = 2 p_{k-1} + 4 p_k.
  for (int k = 3; k <= N - 2; ++k) {
    b.sub(k - 1) = 1.0;
    b.diag(k - 1) = 4.0;
    b.sup(k - 1) = 1.0;
  }
  // knot N-1: 6 (b_{N-2}^+ - 2 x_{N-1} + p_{N-1}) = 2 (p_{N-1} - 2 b_{N-1}^+ + p_N)
  //   with b_{N-2}^+ = 2 p_{N-2} - x_{N-2} (N-2 >= 2): x_{N-2} + 3 x_{N-1} = (6 p_{N-2} + 7 p_{N-1} - p_N)/3.
  b.sub(n - 1) = 1.0;
  b.diag(n - 1) = 3.0;
  b.sup(n - 1) = 0.0;
  return b;
}

Eigen::MatrixXd c2_rhs_impl(const Eigen::MatrixXd& P) {
  const int N = static_cast<int>(P.rows()) - 1;
  Eigen::MatrixXd rhs(N - 1, P.cols());
  rhs.row(0) = (P.row(0) + 8.0 * P.row(1)) / 3.0;
  if (N == 3) {
    rhs.row(1) = 5.0 * P.row(1) + 7.0 * P.row(2) - P.row(3);
    return rhs;
  }
  rhs.row(1) = 5.0 / 3.0 * P.row(1) + 4.0 * P.row(2);
  for (int k = 3; k <= N - 2; ++k) rhs.row(k - 1) = 2.0 * P.row(k - 1) + 4.0 * P.row(k);
  rhs.row(N - 2) = (6.0 * P.row(N - 2) + 7.0 * P.row(N - 1) - P.row(N)) / 3.0;
  return rhs;
}

Eigen::MatrixXd tri_dense(const TriBands& b) {
  const Eigen::Index n = b.diag.size();
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index r = 0; r < n; ++r) {
    M(r, r) = b.diag(r);
    if (r > 0) M(r, r - 1) = b.sub(r);
    if (r + 1 < n) M(r, r + 1) = b.sup(r);
  }
  return M;
}

// Plus point j (1-based) from the minus point by the C1 tie (2), (3) or (4).
Eigen::RowVectorXd tie(const Eigen::MatrixXd& P, int N, int j, const Eigen::RowVectorXd& bm) {
  if (j == 1) return 5.0 / 3.0 * P.row(1) - 2.0 / 3.0 * bm;
  if (j == N - 1) return 2.5 * P.row(N - 1) - 1.5 * bm;
  return 2.0 * P.row(j) - bm;
}

// Quadratic and cubic MSA energies (ERRATA 2): exact integrals over [0,1] of
// |beta''|^2 with beta'' constant resp. linear in the Bernstein form.
double quad_energy(const Eigen::RowVectorXd& b0, const Eigen::RowVectorXd& b1, const Eigen::RowVectorXd& b2) {
  return 4.0 * (b0 - 2.0 * b1 + b2).squaredNorm();
}

double cubic_energy(const Eigen::RowVectorXd& b0, const Eigen::RowVectorXd& b1, const Eigen::RowVectorXd& b2,
                    const Eigen::RowVectorXd& b3) {
  const Eigen::RowVectorXd a = b0 - 2.0 * b1 + b2;
  const Eigen::RowVectorXd b = b1 - 2.0 * b2 + b3;
  // beta'' = 6(a(1-u) + b u); int_0^1 36 |a(1-u) + b u|^2 du = 12(|a|^2 + a.b + |b|^2).
  return 12.0 * (a.squaredNorm() + a.dot(b) + b.squaredNorm());
}

// The recursion shared by c2_paper and c2_forward_from.
PaperC2 forward_recursion(const Eigen::MatrixXd& P, const Eigen::RowVectorXd& b1m, bool printed_15a) {
  const int N = static_cast<int>(P.rows()) - 1;
  const Eigen::Index m = P.cols();
  PaperC2 out;
  out.Bminus.resize(N - 1, m);
  out.Bplus.resize(N - 1, m);
  out.Bminus.row(0) = b1m;
  out.Bplus.row(0) = tie(P, N, 1, b1m);
  // (15a): C2 at knot 1 (quadratic | cubic). ERRATA 5: the coefficient of
  // b_1^- is -2 (the printed -1/2 makes the weights sum to 5/2, not 1).
  const double c15a = printed_15a ? -0.5 : -2.0;
  out.Bminus.row(1) = P.row(0) / 3.0 + c15a * b1m + 8.0 / 3.0 * P.row(1);
  out.Bplus.row(1) = tie(P, N, 2, out.Bminus.row(1));
  // (15b): C2 at the cubic-cubic knots i = 2..N-2, solved for b_{i+1}^-.
  for (int i = 2; i <= N - 2; ++i) {
    out.Bminus.row(i) = out.Bplus.row(i - 2) + 4.0 * P.row(i) - 4.0 * out.Bminus.row(i - 1);
    out.Bplus.row(i) = tie(P, N, i + 1, out.Bminus.row(i));
  }
  // (15c): C2 at knot N-1 (cubic | quadratic) solved for a new end point.
  out.moved_pN = 2.0 * P.row(N - 1) + 2.0 * out.Bplus.row(N - 2) - 6.0 * out.Bminus.row(N - 2) +
                 3.0 * out.Bplus.row(N - 3);
  if (!out.Bminus.allFinite() || !out.Bplus.allFinite() || !out.moved_pN.allFinite()) {
    // ERRATA 6: errors grow by 2 + sqrt(3) per knot; beyond a few hundred
    // knots the control points overflow. Returning inf/NaN would be a silent
    // wrong curve.
    throw MethodError("riembez::flat::c2_paper: the forward recursion (15a)-(15c) overflowed at N = " +
                              std::to_string(N) + " (errors grow by 2+sqrt(3) per knot, ERRATA 6); use c2_exact_controls");
  }
  return out;
}

}  // namespace

Eigen::MatrixXd c1_plus_from_minus(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus) {
  const int N = check_P(P, "c1_plus_from_minus");
  check_controls(Bminus, N, P.cols(), "Bminus", "c1_plus_from_minus");
  Eigen::MatrixXd Bplus(N - 1, P.cols());
  for (int j = 1; j <= N - 1; ++j) Bplus.row(j - 1) = tie(P, N, j, Bminus.row(j - 1));
  return Bplus;
}

Eigen::MatrixXd msa_matrix_A(int N) {
  require_N(N, "msa_matrix_A");
  return tri_dense(msa_bands_A(N));
}

Eigen::MatrixXd msa_matrix_C(int N) {
  require_N(N, "msa_matrix_C");
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(N - 1, N + 1);
  for (int r = 1; r <= N - 1; ++r) {
    const CRow c = msa_C_row(N, r);
    C(r - 1, r - 1) = c.prev;
    C(r - 1, r) = c.self;
    C(r - 1, r + 1) = c.next;
  }
  return C;
}

Eigen::MatrixXd c1_msa_controls(const Eigen::MatrixXd& P) {
  const int N = check_P(P, "c1_msa_controls");
  const TriBands a = msa_bands_A(N);
  return thomas(a.sub, a.diag, a.sup, msa_rhs(P));
}

Eigen::VectorXd msa_weights_row(int N, int i) {
  require_N(N, "msa_weights_row");
  if (i < 1 || i > N - 1) {
    throw MethodError("riembez::flat::msa_weights_row: row i must be in 1..N-1 = 1.." + std::to_string(N - 1) +
                                ", got " + std::to_string(i));
  }
  const TriBands a = msa_bands_A(N);
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(N - 1, 1);
  e(i - 1, 0) = 1.0;
  // A symmetric: row i of A^{-1} = (A^{-1} e_i)^T.
  const Eigen::VectorXd z = thomas(a.sub, a.diag, a.sup, e).col(0);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(N + 1);
  for (int r = 1; r <= N - 1; ++r) {
    const CRow c = msa_C_row(N, r);
    w(r - 1) += z(r - 1) * c.prev;
    w(r) += z(r - 1) * c.self;
    w(r + 1) += z(r - 1) * c.next;
  }
  return w;
}

namespace {
void check_window_args(int N, int i, int half_width) {
  if (i < 1 || i > N - 1)
    throw MethodError("riembez::flat::msa_weights_window: row i must be in 1..N-1 = 1.." + std::to_string(N - 1) +
                      ", got " + std::to_string(i));
  if (half_width < 1)
    throw MethodError("riembez::flat::msa_weights_window: half_width must be >= 1, got " + std::to_string(half_width));
}

/// Row i of the windowed A^{-1} C: A's bands and C's three weights per row
/// (columns p_{r-1}, p_r, p_{r+1}) for rows lo..hi.
WeightWindow window_weights(const Eigen::VectorXd& sub, const Eigen::VectorXd& diag, const Eigen::VectorXd& sup,
                            const Eigen::MatrixXd& c_rows, int lo, int i) {
  const int n = static_cast<int>(diag.size());
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(n, 1);
  e(i - lo, 0) = 1.0;
  const Eigen::VectorXd z = thomas(sub, diag, sup, e).col(0);
  WeightWindow out;
  out.k_begin = lo - 1;
  out.weights = Eigen::VectorXd::Zero(n + 2);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < 3; ++c) out.weights(r + c) += z(r) * c_rows(r, c);
  return out;
}
}  // namespace

WeightWindow msa_weights_window(int N, int i, int half_width) {
  require_N(N, "msa_weights_window");
  check_window_args(N, i, half_width);
  const int lo = std::max(1, i - half_width), hi = std::min(N - 1, i + half_width);
  const int n = hi - lo + 1;
  // The bands of A for rows lo..hi (msa_bands_A's rules, without building all N - 1).
  Eigen::VectorXd sub = Eigen::VectorXd::Zero(n), diag(n), sup = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd c_rows(n, 3);
  for (int r = lo; r <= hi; ++r) {
    diag(r - lo) = (r == 1) ? 16.0 : 36.0;
    if (r < hi) sup(r - lo) = (r == 1) ? 6.0 : 9.0;
    if (r > lo) sub(r - lo) = (r == 2) ? 6.0 : 9.0;
    const CRow c = msa_C_row(N, r);
    c_rows.row(r - lo) << c.prev, c.self, c.next;
  }
  return window_weights(sub, diag, sup, c_rows, lo, i);
}

const WeightWindow& WeightWindows::operator()(int i) {
  if (!steps_.empty()) {
    edge_ = msa_weights_window(steps_, i, h_);
    return edge_;
  }
  // Interior as msa_bands_A and msa_C_row define it: rows 1 and 2 differ in
  // A's bands and C's p_{r-1} entry, row N-1 in C's p_r and p_{r+1} entries.
  if (i - h_ >= 3 && i + h_ <= N_ - 2) {
    if (!have_interior_) {
      interior_ = msa_weights_window(N_, i, h_);
      have_interior_ = true;
    }
    interior_.k_begin = i - h_ - 1;
    return interior_;
  }
  edge_ = msa_weights_window(N_, i, h_);
  return edge_;
}

double composite_energy(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus, const Eigen::MatrixXd& Bplus) {
  const int N = check_P(P, "composite_energy");
  check_controls(Bminus, N, P.cols(), "Bminus", "composite_energy");
  check_controls(Bplus, N, P.cols(), "Bplus", "composite_energy");
  // ERRATA 2: the cubic from p_i uses b_i^+ and the last quadratic uses b_{N-1}^+.
  double e = quad_energy(P.row(0), Bminus.row(0), P.row(1));
  for (int i = 1; i <= N - 2; ++i) e += cubic_energy(P.row(i), Bplus.row(i - 1), Bminus.row(i), P.row(i + 1));
  e += quad_energy(P.row(N - 1), Bplus.row(N - 2), P.row(N));
  return e;
}

double composite_energy(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus) {
  return composite_energy(P, Bminus, c1_plus_from_minus(P, Bminus));
}

FlatJet evaluate(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus, const Eigen::MatrixXd& Bplus, double t,
                 bool right) {
  const int N = check_P(P, "evaluate");
  check_controls(Bminus, N, P.cols(), "Bminus", "evaluate");
  check_controls(Bplus, N, P.cols(), "Bplus", "evaluate");
  if (!std::isfinite(t) || t < 0.0 || t > static_cast<double>(N)) {
    throw MethodError("riembez::flat::evaluate: t must be a finite number in [0, N] = [0, " +
                                std::to_string(N) + "], got " + std::to_string(t));
  }
  // Segment s covers [s, s+1]. At a knot, `right` picks [k, k+1].
  const auto [s, u] = knots::locate_uniform(0.0, 1.0, N, t, right ? Side::Right : Side::Left, "riembez::flat::evaluate");
  const double v = 1.0 - u;
  FlatJet j;
  if (s == 0 || s == N - 1) {
    const Eigen::RowVectorXd b0 = P.row(s), b2 = P.row(s + 1);
    const Eigen::RowVectorXd b1 = (s == 0) ? Eigen::RowVectorXd(Bminus.row(0)) : Eigen::RowVectorXd(Bplus.row(N - 2));
    j.value = v * v * b0 + 2.0 * u * v * b1 + u * u * b2;
    j.d1 = 2.0 * (v * (b1 - b0) + u * (b2 - b1));
    j.d2 = 2.0 * (b0 - 2.0 * b1 + b2);
  } else {
    const Eigen::RowVectorXd b0 = P.row(s), b1 = Bplus.row(s - 1), b2 = Bminus.row(s), b3 = P.row(s + 1);
    j.value = v * v * v * b0 + 3.0 * u * v * v * b1 + 3.0 * u * u * v * b2 + u * u * u * b3;
    j.d1 = 3.0 * (v * v * (b1 - b0) + 2.0 * u * v * (b2 - b1) + u * u * (b3 - b2));
    j.d2 = 6.0 * (v * (b0 - 2.0 * b1 + b2) + u * (b1 - 2.0 * b2 + b3));
  }
  return j;
}

KnotAccelerations knot_accelerations(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus,
                                     const Eigen::MatrixXd& Bplus) {
  const int N = check_P(P, "knot_accelerations");
  check_controls(Bminus, N, P.cols(), "Bminus", "knot_accelerations");
  check_controls(Bplus, N, P.cols(), "Bplus", "knot_accelerations");
  KnotAccelerations acc{Eigen::MatrixXd(N - 1, P.cols()), Eigen::MatrixXd(N - 1, P.cols())};
  for (int k = 1; k <= N - 1; ++k) {
    // Left: end of segment [k-1, k].
    if (k == 1)
      acc.left.row(0) = 2.0 * (P.row(0) - 2.0 * Bminus.row(0) + P.row(1));
    else
      acc.left.row(k - 1) = 6.0 * (Bplus.row(k - 2) - 2.0 * Bminus.row(k - 1) + P.row(k));
    // Right: start of segment [k, k+1].
    if (k == N - 1)
      acc.right.row(k - 1) = 2.0 * (P.row(N - 1) - 2.0 * Bplus.row(N - 2) + P.row(N));
    else
      acc.right.row(k - 1) = 6.0 * (P.row(k) - 2.0 * Bplus.row(k - 1) + Bminus.row(k));
  }
  return acc;
}

PaperC2 c2_paper(const Eigen::MatrixXd& P, bool printed_15a) {
  check_P(P, "c2_paper");
  // The paper keeps b_1^- of the C1 MSA optimum (first row of Y in (6)).
  const Eigen::MatrixXd Y = c1_msa_controls(P);
  return forward_recursion(P, Y.row(0), printed_15a);
}

PaperC2 c2_forward_from(const Eigen::MatrixXd& P, const Eigen::RowVectorXd& b1minus) {
  check_P(P, "c2_forward_from");
  if (b1minus.size() != P.cols()) {
    throw MethodError("riembez::flat::c2_forward_from: b1minus must have m = " + std::to_string(P.cols()) +
                                " entries, got " + std::to_string(b1minus.size()));
  }
  if (!b1minus.allFinite()) throw MethodError("riembez::flat::c2_forward_from: non-finite entry in b1minus");
  return forward_recursion(P, b1minus, false);
}

Eigen::MatrixXd c2_exact_matrix(int N) {
  require_N(N, "c2_exact_matrix");
  return tri_dense(c2_bands(N));
}

Eigen::MatrixXd c2_exact_rhs(const Eigen::MatrixXd& P) {
  check_P(P, "c2_exact_rhs");
  return c2_rhs_impl(P);
}

Eigen::MatrixXd c2_exact_controls(const Eigen::MatrixXd& P) {
  const int N = check_P(P, "c2_exact_controls");
  const TriBands b = c2_bands(N);
  return thomas(b.sub, b.diag, b.sup, c2_rhs_impl(P));
}

// ---------------------------------------------------------------------------
// Non-uniform times (the header derives the rules)
// ---------------------------------------------------------------------------

namespace {

int check_steps(const std::vector<double>& steps, const char* fn) {
  const int N = static_cast<int>(steps.size());
  if (N < kMinSegments)
    throw MethodError(std::string("riembez::flat::") + fn + ": need N >= 3 steps, got " + std::to_string(N));
  for (int s = 0; s < N; ++s)
    if (!(std::isfinite(steps[static_cast<std::size_t>(s)]) && steps[static_cast<std::size_t>(s)] > 0.0))
      throw MethodError(std::string("riembez::flat::") + fn + ": step " + std::to_string(s) +
                        " must be finite and > 0, got " + std::to_string(steps[static_cast<std::size_t>(s)]));
  return N;
}

int degree_of(int s, int N) { return (s == 0 || s == N - 1) ? 2 : 3; }

/// Segment s's control points b_0..b_k as rows over the local variables
/// v = (x_s, x_{s+1}, p_s, p_{s+1}); an x that does not exist (x_0, x_N)
/// keeps a zero column.
struct SegmentMap {
  int k = 0;
  Eigen::Matrix<double, 4, 4> L = Eigen::Matrix<double, 4, 4>::Zero();  ///< rows 0..k used
};

SegmentMap segment_map(const std::vector<double>& steps, int s) {
  const int N = static_cast<int>(steps.size());
  SegmentMap m;
  m.k = degree_of(s, N);
  m.L(0, 2) = 1.0;      // b_0 = p_s
  m.L(m.k, 3) = 1.0;    // b_k = p_{s+1}
  if (s == 0) {
    m.L(1, 1) = 1.0;    // b_1 = x_1
    return m;
  }
  const double c = c1_tie_ratio(steps, s);
  m.L(1, 0) = -c;       // b_1 = y_s = (1 + c_s) p_s - c_s x_s
  m.L(1, 2) = 1.0 + c;
  if (m.k == 3) m.L(2, 1) = 1.0;  // b_2 = x_{s+1}
  return m;
}

/// Gram matrix of int_0^1 beta''(u) . beta''(u) du over the Bernstein
/// coefficients (quad_energy and cubic_energy as quadratic forms).
Eigen::Matrix<double, 4, 4> energy_gram(int k) {
  Eigen::Matrix<double, 4, 4> G = Eigen::Matrix<double, 4, 4>::Zero();
  if (k == 2) {
    const Eigen::Vector3d d(1.0, -2.0, 1.0);
    G.topLeftCorner<3, 3>() = 4.0 * d * d.transpose();
    return G;
  }
  const Eigen::Vector4d a(1.0, -2.0, 1.0, 0.0), b(0.0, 1.0, -2.0, 1.0);
  G = 12.0 * (a * a.transpose() + 0.5 * (a * b.transpose() + b * a.transpose()) + b * b.transpose());
  return G;
}

/// The energy term h_s^-3 b^T G b of segment s as a form over v.
Eigen::Matrix<double, 4, 4> segment_hessian(const std::vector<double>& steps, int s) {
  const SegmentMap m = segment_map(steps, s);
  const double h = steps[static_cast<std::size_t>(s)];
  return (m.L.transpose() * energy_gram(m.k) * m.L) / (h * h * h);
}

/// beta''(0) / h^2 (at_end false) or beta''(1) / h^2 of segment s over v.
Eigen::RowVector4d segment_acceleration(const std::vector<double>& steps, int s, bool at_end) {
  const SegmentMap m = segment_map(steps, s);
  const double h = steps[static_cast<std::size_t>(s)];
  const int r0 = at_end ? m.k - 2 : 0;
  const double scale = m.k * (m.k - 1) / (h * h);
  return scale * (m.L.row(r0) - 2.0 * m.L.row(r0 + 1) + m.L.row(r0 + 2));
}

/// Row j of the MSA normal equations: x_j is v_1 of segment j - 1 and v_0 of
/// segment j.
void msa_step_row(const std::vector<double>& steps, int j, double* a, double* rhs) {
  const Eigen::Matrix<double, 4, 4> Hl = segment_hessian(steps, j - 1), Hr = segment_hessian(steps, j);
  a[0] = Hl(1, 0);
  a[1] = Hl(1, 1) + Hr(0, 0);
  a[2] = Hr(0, 1);
  rhs[0] = -Hl(1, 2);
  rhs[1] = -(Hl(1, 3) + Hr(0, 2));
  rhs[2] = -Hr(0, 3);
}

/// Tridiagonal solve with partial pivoting (LAPACK's dgtsv scheme): the C2
/// rows are not diagonally dominant for every step ratio.
Eigen::MatrixXd tridiagonal_pivoted(Eigen::VectorXd sub, Eigen::VectorXd diag, Eigen::VectorXd sup,
                                    Eigen::MatrixXd rhs) {
  const Eigen::Index n = diag.size();
  // dl(r) = M(r + 1, r), d(r) = M(r, r), du(r) = M(r, r + 1); du2 the fill-in.
  Eigen::VectorXd dl = Eigen::VectorXd::Zero(n), du = Eigen::VectorXd::Zero(n), du2 = Eigen::VectorXd::Zero(n);
  for (Eigen::Index r = 0; r + 1 < n; ++r) {
    dl(r) = sub(r + 1);
    du(r) = sup(r);
  }
  for (Eigen::Index r = 0; r + 1 < n; ++r) {
    if (std::abs(diag(r)) >= std::abs(dl(r))) {
      if (diag(r) == 0.0) throw MethodError("riembez::flat: singular tridiagonal system");
      const double f = dl(r) / diag(r);
      diag(r + 1) -= f * du(r);
      rhs.row(r + 1) -= f * rhs.row(r);
    } else {
      const double f = diag(r) / dl(r);
      diag(r) = dl(r);
      const double t = diag(r + 1);
      diag(r + 1) = du(r) - f * t;
      if (r + 2 < n) {
        du2(r) = du(r + 1);
        du(r + 1) = -f * du2(r);
      }
      du(r) = t;
      rhs.row(r).swap(rhs.row(r + 1));
      rhs.row(r + 1) -= f * rhs.row(r);
    }
  }
  if (diag(n - 1) == 0.0) throw MethodError("riembez::flat: singular tridiagonal system");
  rhs.row(n - 1) /= diag(n - 1);
  if (n > 1) rhs.row(n - 2) = (rhs.row(n - 2) - du(n - 2) * rhs.row(n - 1)) / diag(n - 2);
  for (Eigen::Index r = n - 3; r >= 0; --r)
    rhs.row(r) = (rhs.row(r) - du(r) * rhs.row(r + 1) - du2(r) * rhs.row(r + 2)) / diag(r);
  return rhs;
}

Eigen::MatrixXd step_rhs(const StepBands& b, const Eigen::MatrixXd& P) {
  const int N = static_cast<int>(P.rows()) - 1;
  Eigen::MatrixXd rhs(N - 1, P.cols());
  for (int j = 1; j <= N - 1; ++j)
    rhs.row(j - 1) = b.rhs(j - 1, 0) * P.row(j - 1) + b.rhs(j - 1, 1) * P.row(j) + b.rhs(j - 1, 2) * P.row(j + 1);
  return rhs;
}

void check_P_steps(const Eigen::MatrixXd& P, const std::vector<double>& steps, const char* fn) {
  const int N = check_P(P, fn);
  check_steps(steps, fn);
  if (static_cast<int>(steps.size()) != N)
    throw MethodError(std::string("riembez::flat::") + fn + ": " + std::to_string(steps.size()) + " steps for " +
                      std::to_string(N + 1) + " data points");
}

}  // namespace

double c1_tie_ratio(const std::vector<double>& steps, int j) {
  const int N = check_steps(steps, "c1_tie_ratio");
  if (j < 1 || j > N - 1)
    throw MethodError("riembez::flat::c1_tie_ratio: knot j must be in 1..N-1, got " + std::to_string(j));
  const double kl = degree_of(j - 1, N), kr = degree_of(j, N);
  return (kl * steps[static_cast<std::size_t>(j)]) / (kr * steps[static_cast<std::size_t>(j) - 1]);
}

StepBands msa_step_bands(const std::vector<double>& steps) {
  const int N = check_steps(steps, "msa_step_bands");
  StepBands b{Eigen::VectorXd::Zero(N - 1), Eigen::VectorXd::Zero(N - 1), Eigen::VectorXd::Zero(N - 1),
              Eigen::MatrixXd::Zero(N - 1, 3)};
  for (int j = 1; j <= N - 1; ++j) {
    double a[3], r[3];
    msa_step_row(steps, j, a, r);
    b.sub(j - 1) = j > 1 ? a[0] : 0.0;
    b.diag(j - 1) = a[1];
    b.sup(j - 1) = j < N - 1 ? a[2] : 0.0;
    for (int c = 0; c < 3; ++c) b.rhs(j - 1, c) = r[c];
  }
  return b;
}

StepBands c2_step_bands(const std::vector<double>& steps) {
  const int N = check_steps(steps, "c2_step_bands");
  StepBands b{Eigen::VectorXd::Zero(N - 1), Eigen::VectorXd::Zero(N - 1), Eigen::VectorXd::Zero(N - 1),
              Eigen::MatrixXd::Zero(N - 1, 3)};
  for (int j = 1; j <= N - 1; ++j) {
    // end of segment j - 1 (x_{j-1}, x_j, p_{j-1}, p_j) minus the start of
    // segment j (x_j, x_{j+1}, p_j, p_{j+1}) = 0.
    const Eigen::RowVector4d l = segment_acceleration(steps, j - 1, true), r = segment_acceleration(steps, j, false);
    b.sub(j - 1) = j > 1 ? l(0) : 0.0;
    b.diag(j - 1) = l(1) - r(0);
    b.sup(j - 1) = j < N - 1 ? -r(1) : 0.0;
    b.rhs(j - 1, 0) = -l(2);
    b.rhs(j - 1, 1) = -(l(3) - r(2));
    b.rhs(j - 1, 2) = r(3);
  }
  return b;
}

Eigen::MatrixXd c1_plus_from_minus(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus,
                                   const std::vector<double>& steps) {
  check_P_steps(P, steps, "c1_plus_from_minus");
  const int N = static_cast<int>(steps.size());
  check_controls(Bminus, N, P.cols(), "Bminus", "c1_plus_from_minus");
  Eigen::MatrixXd Bplus(N - 1, P.cols());
  for (int j = 1; j <= N - 1; ++j) {
    const double c = c1_tie_ratio(steps, j);
    Bplus.row(j - 1) = (1.0 + c) * P.row(j) - c * Bminus.row(j - 1);
  }
  return Bplus;
}

Eigen::MatrixXd c1_msa_controls(const Eigen::MatrixXd& P, const std::vector<double>& steps) {
  check_P_steps(P, steps, "c1_msa_controls");
  const StepBands b = msa_step_bands(steps);
  return thomas(b.sub, b.diag, b.sup, step_rhs(b, P));  // A is SPD: no pivoting needed
}

Eigen::VectorXd msa_weights_row(const std::vector<double>& steps, int i) {
  const int N = check_steps(steps, "msa_weights_row");
  if (i < 1 || i > N - 1)
    throw MethodError("riembez::flat::msa_weights_row: row i must be in 1..N-1 = 1.." + std::to_string(N - 1) +
                      ", got " + std::to_string(i));
  const StepBands b = msa_step_bands(steps);
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(N - 1, 1);
  e(i - 1, 0) = 1.0;
  const Eigen::VectorXd z = thomas(b.sub, b.diag, b.sup, e).col(0);  // A symmetric: row i of A^{-1}
  Eigen::VectorXd w = Eigen::VectorXd::Zero(N + 1);
  for (int r = 1; r <= N - 1; ++r)
    for (int c = 0; c < 3; ++c) w(r - 1 + c) += z(r - 1) * b.rhs(r - 1, c);
  return w;
}

WeightWindow msa_weights_window(const std::vector<double>& steps, int i, int half_width) {
  const int N = check_steps(steps, "msa_weights_window");
  check_window_args(N, i, half_width);
  for (int h = half_width;; h *= 2) {
    const int lo = std::max(1, i - h), hi = std::min(N - 1, i + h);
    const int n = hi - lo + 1;
    Eigen::VectorXd sub = Eigen::VectorXd::Zero(n), diag(n), sup = Eigen::VectorXd::Zero(n);
    Eigen::MatrixXd c_rows(n, 3);
    for (int r = lo; r <= hi; ++r) {
      double a[3], w3[3];
      msa_step_row(steps, r, a, w3);
      if (r > lo) sub(r - lo) = a[0];
      diag(r - lo) = a[1];
      if (r < hi) sup(r - lo) = a[2];
      c_rows.row(r - lo) << w3[0], w3[1], w3[2];
    }
    WeightWindow out = window_weights(sub, diag, sup, c_rows, lo, i);
    // The weights decay away from i; the first two and last two of a cut
    // window stand for the ones beyond it. (Not the solved row of A^{-1}:
    // with steps spread over decades its entries scale like h^-3.)
    const double wmax = out.weights.cwiseAbs().maxCoeff();
    const Eigen::Index m = out.weights.size();
    const bool lo_cut = lo > 1, hi_cut = hi < N - 1;
    const bool enough =
        (!lo_cut || std::max(std::abs(out.weights(0)), std::abs(out.weights(1))) <= 1e-17 * wmax) &&
        (!hi_cut || std::max(std::abs(out.weights(m - 1)), std::abs(out.weights(m - 2))) <= 1e-17 * wmax);
    if (!enough && (lo_cut || hi_cut)) continue;
    return out;
  }
}

Eigen::MatrixXd c2_exact_controls(const Eigen::MatrixXd& P, const std::vector<double>& steps) {
  check_P_steps(P, steps, "c2_exact_controls");
  const StepBands b = c2_step_bands(steps);
  return tridiagonal_pivoted(b.sub, b.diag, b.sup, step_rhs(b, P));
}

Eigen::VectorXd natural_velocity_weights(const std::vector<double>& steps, int i) {
  const int N = check_steps(steps, "natural_velocity_weights");
  if (i < 0 || i > N)
    throw MethodError("riembez::flat::natural_velocity_weights: knot i must be in 0..N = 0.." + std::to_string(N) +
                      ", got " + std::to_string(i));
  // Row r: the C2 condition at knot r divided by h_{r-1} h_r (ends: zero
  // acceleration), symmetric in the m's:
  //   m_{r-1}/h_{r-1} + 2 (1/h_{r-1} + 1/h_r) m_r + m_{r+1}/h_r
  //     = 3 ((p_r - p_{r-1})/h_{r-1}^2 + (p_{r+1} - p_r)/h_r^2),
  // the missing neighbour dropped at r = 0 and r = N.
  const auto h = [&](int s) { return steps[static_cast<std::size_t>(s)]; };
  Eigen::VectorXd sub = Eigen::VectorXd::Zero(N + 1), diag = Eigen::VectorXd::Zero(N + 1),
                  sup = Eigen::VectorXd::Zero(N + 1);
  for (int r = 0; r <= N; ++r) {
    if (r > 0) sub(r) = 1.0 / h(r - 1), diag(r) += 2.0 / h(r - 1);
    if (r < N) sup(r) = 1.0 / h(r), diag(r) += 2.0 / h(r);
  }
  Eigen::MatrixXd e = Eigen::MatrixXd::Zero(N + 1, 1);
  e(i, 0) = 1.0;
  const Eigen::VectorXd z = thomas(sub, diag, sup, e).col(0);  // symmetric, diagonally dominant: row i of A^{-1}
  Eigen::VectorXd w = Eigen::VectorXd::Zero(N + 1);
  for (int r = 0; r <= N; ++r) {
    if (r > 0) {
      const double c = 3.0 / (h(r - 1) * h(r - 1));
      w(r) += z(r) * c, w(r - 1) -= z(r) * c;
    }
    if (r < N) {
      const double c = 3.0 / (h(r) * h(r));
      w(r + 1) += z(r) * c, w(r) -= z(r) * c;
    }
  }
  return w;
}

double composite_energy(const Eigen::MatrixXd& P, const Eigen::MatrixXd& Bminus, const Eigen::MatrixXd& Bplus,
                        const std::vector<double>& steps) {
  check_P_steps(P, steps, "composite_energy");
  const int N = static_cast<int>(steps.size());
  check_controls(Bminus, N, P.cols(), "Bminus", "composite_energy");
  check_controls(Bplus, N, P.cols(), "Bplus", "composite_energy");
  const auto h3 = [&](int s) { return std::pow(steps[static_cast<std::size_t>(s)], 3); };
  double e = quad_energy(P.row(0), Bminus.row(0), P.row(1)) / h3(0);
  for (int i = 1; i <= N - 2; ++i)
    e += cubic_energy(P.row(i), Bplus.row(i - 1), Bminus.row(i), P.row(i + 1)) / h3(i);
  e += quad_energy(P.row(N - 1), Bplus.row(N - 2), P.row(N)) / h3(N - 1);
  return e;
}

}  // namespace riembez::flat
