// Exact jets of geodesic de Casteljau segments on SO(n), 4 <= n <= 8
// (bezier_so_n.hpp).
//
// Representation. Every de Casteljau point P(u) is carried with its body
// velocity and acceleration: P(u + h) = P exp(h w1 + h^2/2 w2 + O(h^3)),
// w1, w2 skew. This is what the jet asks for: with c = P(u) the final point,
// c log(c^T P(u + h)) = c (h w1 + h^2/2 w2) + O(h^3), so velocity = c w1 dudt
// and acceleration = c w2 dudt^2 with no further log. The first level is
// b_j exp(u X_j), X_j = log(b_j^T b_{j+1}), with w1 = X_j, w2 = 0 exactly;
// the X_j are computed once per segment, in their Schur bases. Bodies are
// kept in the basis of the step that made them (Point).
//
// One geodesic step G(u) = A exp(u L), L = log(A^T B), for points A, B with
// body jets (a1, a2), (b1, b2):
//  1. R0 = A^T B and its real Schur form R0 = Q exp(Theta) Q^T: Theta has
//     2 x 2 blocks [[0, -t], [t, 0]] (decompose: from the skew Cayley
//     transform of R0, see there); a block within kCutLocusMargin of pi
//     returns false.
//  2. In the basis Q, A^T B (u + h) = exp(Theta) exp(rho(h)) with
//     rho1 = b1 - Ad a1, rho2 = b2 - Ad a2 + [-Ad a1, b1] (second-order BCH,
//     Ad = conjugation by exp(-Theta), block-diagonal: O(n^2)).
//  3. The log L(h) = Theta + h L1 + h^2/2 L2 by implicit differentiation of
//     exp(L(h)) = exp(Theta) exp(rho(h)): with the body expansion of exp,
//        exp(X0)^{-1} exp(X0 + h X1 + h^2/2 X2) = exp(h Psi(X1) + h^2/2 (Psi(X2) + quad(X1))),
//     L1 = Psi^{-1}(rho1) and L2 = Psi^{-1}(rho2 - quad(L1)).
//  4. M(h) = (u + h) L(h) and exp(M(h)) by the same expansion at X0 = u Theta;
//     finally G = A Q exp(u Theta) Q^T and its body jet by BCH again.
// Psi and quad are the first and second Frechet derivatives of exp
// (Daleckii-Krein) in the complex eigenbasis F of Theta (per 2 x 2 block the
// columns (1, -i)/sqrt 2, (1, i)/sqrt 2, eigenvalues mu = +-i t), which is
// known in closed form once Q is: Psi(X)_ij = phi(mu_j - mu_i) X_ij with
// phi(z) = (e^z - 1)/z, and
//     quad(X)_ij = 2 e^{-mu_i} sum_k exp[mu_i, mu_k, mu_j] X_ik X_kj - (Psi(X)^2)_ij
// with the second divided differences of exp. Why this method: the Schur
// form of R0 is needed anyway for the log, and the same basis diagonalises
// both log R0 and u log R0, so one decomposition per geodesic serves the log,
// the exp and all their derivatives; every first-order operator is then an
// entrywise product, and the eigenvalues lie on the imaginary axis, where
// the divided differences of exp have simple, bounded closed forms (no
// inverse scaling and squaring, no Newton iterations, no Pade). Divided
// differences of log come for free as reciprocals (step 3), so only exp's
// are ever evaluated. Complex matrices of real ones are conjugate-symmetric
// in F, so only half their rows are formed (Layout).
//
// The sum over k is n^3 per matrix; it is reduced to one real matrix
// product by the identity (mu_i - mu_j) sum_k exp[mu_i, mu_k, mu_j] X_ik X_kj
// = (E Psi(X) X - X E Psi(X))_ij, E = exp(X0) (since exp[mu_i, mu_k] X_ik =
// (E Psi(X))_ik), computed in the real basis Q where E is a block rotation.
// It divides by mu_i - mu_j, so it is used only for pairs more than
// kConfluent min(1, |X|^2) apart, which bounds the cancellation by
// n eps / kConfluent max(1, |X|^2). Pairs closer than that (always i = j)
// sum over k explicitly: exp[mu_i, mu_k, mu_j] is formed from the first
// divided differences divided by mu_i - mu_k where k is far enough away,
// else from the Taylor series of exp[0, a, b].
//
// Accuracy: agreement with the generic path (Taylor2) to ~1e-13 relative for
// leg angles up to pi - 0.35 (tests/test_so_n_jets.cpp). Near the cut locus
// the jets themselves are ill-conditioned: Psi^{-1} has norm ~ kappa =
// pi / (pi - t) for a block of angle t and the second derivative of the log
// ~kappa^2, so rounding of the data moves the jets at the segment ends by
// ~1e-16 kappa^2; this path stays within that (its reversal symmetry holds
// to ~5e-17 kappa^2), while the generic path's Taylor2 log loses more there.
//
// Speed (no heap allocation per call): besides one decomposition per
// geodesic instead of a Taylor2 log and exp, every product is a fixed-size
// lazy product, the complex scratch is not zero-filled (Cx), and the small
// dense solve and SVD are written out (Eigen's are slower at these sizes).
#include "bezier_so_n.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include <Eigen/Core>

#include "riembez/geometry/numerics.hpp"
#include "riembez/geometry/so_n.hpp"

namespace riembez::detail {
namespace {

template <int N>
using MatN = Eigen::Matrix<double, N, N>;

/// A complex number with trivial default construction: std::complex (and
/// Eigen matrices of it) zero-fill on construction, which at a dozen
/// matrices and four tables per geodesic step cost more than the
/// arithmetic; only elementwise arithmetic is needed here.
struct Cx {
  double re, im;
  Cx() = default;
  constexpr Cx(double r, double i = 0.0) : re(r), im(i) {}  // NOLINT: implicit from a real
};
inline Cx operator+(Cx a, Cx b) { return {a.re + b.re, a.im + b.im}; }
inline Cx operator-(Cx a, Cx b) { return {a.re - b.re, a.im - b.im}; }
inline Cx operator*(Cx a, Cx b) { return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; }
inline Cx operator*(double s, Cx a) { return {s * a.re, s * a.im}; }
inline Cx operator*(Cx a, double s) { return {s * a.re, s * a.im}; }
inline Cx operator/(Cx a, double s) { return {a.re / s, a.im / s}; }
inline Cx& operator+=(Cx& a, Cx b) { return a = a + b; }
inline Cx conj(Cx a) { return {a.re, -a.im}; }
/// i x z.
inline Cx times_i(double x, Cx z) { return {-x * z.im, x * z.re}; }

/// An n x n complex matrix, uninitialised on construction (see Cx).
template <int N>
struct CMatN {
  Cx v[N][N];
  Cx& operator()(int i, int j) { return v[i][j]; }
  const Cx& operator()(int i, int j) const { return v[i][j]; }
};

constexpr double kInvSqrt2 = 0.70710678118654752440084436210484903928;
/// Eigenvalue pairs closer than kConfluent min(1, |X|^2) (in angle) are
/// confluent (see the file comment): the commutator identity would divide
/// by less than that.
constexpr double kConfluent = 0.02;

/// 1/m!, m = 0..kFactorials - 1, for the two series below.
constexpr int kFactorials = 2 * numerics::kSeriesTerms + 2;
struct InvFactorials {
  double v[kFactorials];
  constexpr InvFactorials() : v() {
    double f = 1.0;
    for (int m = 0; m < kFactorials; ++m) {
      v[m] = 1.0 / f;
      f *= m + 1;
    }
  }
};
constexpr InvFactorials kInvFact{};

/// sin(x)/x as a function of x2 = x^2 < numerics::kSeriesThresholdSq: the
/// series of numerics::sinc_sq (same branch point and number of terms) with
/// its coefficients from the table. numerics::sinc_sq itself is generic over
/// Taylor2 and forms 1/(2k+1)! at run time, too slow for n^2 entries per
/// geodesic.
double sinc_series(double x2) {
  return numerics::horner_series(x2, [](int k) { return (k % 2 ? -1.0 : 1.0) * kInvFact.v[2 * k + 1]; });
}

/// The Taylor series of the second divided difference
/// exp[0, i a, i b] = sum_r i^r h_r(a, b) / (r+2)!, h_r the complete
/// homogeneous polynomial of degree r (h_r = b h_{r-1} + a^r). For
/// |a|, |b| <= m, |h_r| <= (r+1) m^r; the loop stops when that bound is below
/// 2^-60 (the sum is ~1/2), after at most kSeriesMax terms (more than enough
/// for m <= kConfluent: (r+1) m^r/(r+2)! < 1e-19 at r = 8).
constexpr int kSeriesMax = 12;
static_assert(kSeriesMax + 2 < kFactorials);
Cx exp_dd2_series(double a, double b) {
  const double m = std::max(std::abs(a), std::abs(b));
  double re = kInvFact.v[2], im = 0.0, h = 1.0, ar = 1.0, mr = 1.0;
  for (int r = 1; r <= kSeriesMax; ++r) {
    ar *= a;
    mr *= m;
    h = b * h + ar;
    const double term = h * kInvFact.v[r + 2];
    switch (r % 4) {
      case 1: im += term; break;
      case 2: re -= term; break;
      case 3: im -= term; break;
      default: re += term; break;
    }
    if ((r + 1) * mr * kInvFact.v[r + 2] < 0x1p-60) break;
  }
  return {re, im};
}

/// The real Schur basis of a rotation R = Q exp(Theta) Q^T: plane k of
/// angle theta[k] in columns (2k, 2k + 1) of Q (Theta has the block
/// [[0, -theta], [theta, 0]] there), for odd n the rotation axis in the last
/// column.
template <int N>
struct Basis {
  static constexpr int m = N / 2;
  MatN<N> Q;
  double theta[m > 0 ? m : 1];
  /// cos and sin of theta, normalised, as read off the blocks
  double cos_theta[m > 0 ? m : 1], sin_theta[m > 0 ? m : 1];
};

/// The SVD B = U diag(d) V^T of the small upper bidiagonal B (diagonal d,
/// superdiagonal e; both overwritten), by Golub-Kahan steps (implicit QR on
/// B^T B with the Wilkinson shift, rotations applied to the two bands
/// directly) with the usual deflation and, for a zero diagonal entry, its
/// row (or, at the end, its column) chased out by rotations. Backward stable,
/// as the decomposition below needs; the singular values come unsorted and
/// may be negative. Eigen's JacobiSVD does the same job ~2.5x slower at
/// these sizes. False if it has not converged after 40 m steps.
template <int m>
bool bidiagonal_svd(double* d, double* e, Eigen::Matrix<double, m, m>& U, Eigen::Matrix<double, m, m>& V) {
  U.setIdentity();
  V.setIdentity();
  if constexpr (m == 1) {
    return true;
  } else {
    // W(:, j) <- c W(:, j) - s W(:, k), W(:, k) <- s W(:, j) + c W(:, k)
    auto rotate_columns = [](Eigen::Matrix<double, m, m>& W, int j, int k, double c, double s) {
      for (int r = 0; r < m; ++r) {
        const double a = W(r, j), b = W(r, k);
        W(r, j) = c * a - s * b;
        W(r, k) = s * a + c * b;
      }
    };
    // (c, s) with c y - s z = r, s y + c z = 0 (magnitudes here are far from
    // over- and underflow, so no hypot).
    auto givens = [](double y, double z, double& c, double& s) {
      const double r2 = y * y + z * z;
      if (r2 == 0.0) {
        c = 1.0, s = 0.0;
      } else {
        const double inv = 1.0 / std::sqrt(r2);
        c = y * inv, s = -z * inv;
      }
    };
    constexpr double eps = std::numeric_limits<double>::epsilon();
    double norm = 0.0;
    for (int i = 0; i < m; ++i) norm = std::max(norm, std::abs(d[i]) + (i + 1 < m ? std::abs(e[i]) : 0.0));
    const double tiny = eps * norm;
    for (int iter = 0; iter < 40 * m; ++iter) {
      for (int i = 0; i + 1 < m; ++i)
        if (std::abs(e[i]) <= eps * (std::abs(d[i]) + std::abs(d[i + 1])) || std::abs(e[i]) <= tiny * eps) e[i] = 0.0;
      int hi = m - 1;
      while (hi > 0 && e[hi - 1] == 0.0) --hi;
      if (hi == 0) return true;
      int lo = hi - 1;
      while (lo > 0 && e[lo - 1] != 0.0) --lo;
      int zero = -1;
      for (int k = lo; k <= hi && zero < 0; ++k)
        if (std::abs(d[k]) <= tiny) zero = k;
      if (zero >= 0 && zero < hi) {
        // rotations of rows (j, zero), j = zero+1..hi, each killing B(zero, j) = x with d_j
        const int k = zero;
        double x = e[k];
        d[k] = e[k] = 0.0;
        for (int j = k + 1; j <= hi; ++j) {
          const double r = std::sqrt(d[j] * d[j] + x * x), c = d[j] / r, s = x / r;
          d[j] = r;
          if (j < hi) x = -s * e[j], e[j] *= c;
          rotate_columns(U, j, k, c, -s);
        }
        continue;
      }
      if (zero == hi) {
        // rotations of columns (j, hi), j = hi-1..lo, each killing B(j, hi) = x with d_j
        double x = e[hi - 1];
        d[hi] = e[hi - 1] = 0.0;
        for (int j = hi - 1; j >= lo; --j) {
          const double r = std::sqrt(d[j] * d[j] + x * x), c = d[j] / r, s = x / r;
          d[j] = r;
          if (j > lo) x = -s * e[j - 1], e[j - 1] *= c;
          rotate_columns(V, j, hi, c, -s);
        }
        continue;
      }
      const double t11 = d[hi - 1] * d[hi - 1] + (hi - 1 > lo ? e[hi - 2] * e[hi - 2] : 0.0);
      const double t12 = d[hi - 1] * e[hi - 1], t22 = d[hi] * d[hi] + e[hi - 1] * e[hi - 1];
      const double h = 0.5 * (t11 - t22);
      const double mu = t22 - t12 * t12 / (h + (h >= 0.0 ? 1.0 : -1.0) * std::sqrt(h * h + t12 * t12));
      double y = d[lo] * d[lo] - mu, z = d[lo] * e[lo], c, s;
      for (int k = lo; k < hi; ++k) {
        // columns (k, k+1): [y z] -> [r 0]; then rows (k, k+1) kill the bulge below d_k
        givens(y, z, c, s);
        if (k > lo) e[k - 1] = c * y - s * z;
        const double dk = d[k], ek = e[k];
        d[k] = c * dk - s * ek;
        e[k] = s * dk + c * ek;
        const double below = -s * d[k + 1];
        d[k + 1] *= c;
        rotate_columns(V, k, k + 1, c, s);
        givens(d[k], below, c, s);
        d[k] = c * d[k] - s * below;
        const double ek2 = e[k], dk1 = d[k + 1];
        e[k] = c * ek2 - s * dk1;
        d[k + 1] = s * ek2 + c * dk1;
        if (k + 1 < hi) {
          z = -s * e[k + 1];
          e[k + 1] *= c;
          y = e[k];
        }
        rotate_columns(U, k, k + 1, c, s);
      }
    }
    return false;
  }
}

/// The real Schur basis of the rotation R, without a nonsymmetric QR
/// iteration (which costs more than the rest of a geodesic step):
///  1. K = (R - I)(R + I)^{-1}, skew with eigenvalues i tan(theta/2), a
///     function of the angle that is injective on (-pi, pi) and resolves
///     small angles as well as R does (sin or cos of the angle would merge
///     theta with pi - theta, or lose the small angles);
///  2. Householder reduction of K to skew tridiagonal form (subdiagonal e_k);
///     a skew tridiagonal matrix is, with the even and odd indices grouped,
///     [[0, M], [-M^T, 0]] with M lower bidiagonal (M(a, a) = -e_{2a},
///     M(a, a - 1) = e_{2a - 1});
///  3. the SVD of M (bidiagonal_svd): for M v = s u, y = (v on the odd
///     indices) and x = (u on the even indices) have K y = s x, K x = -s y,
///     so (y, x) spans a plane of R, of angle 2 atan(s);
///  4. the angles from atan2 of the 2 x 2 blocks of Q^T R Q, accurate at
///     every angle (the off-block residual is rounding).
/// Every step is backward stable, so Q^T R Q is block diagonal to rounding
/// for clustered and repeated angles too; near the cut locus the solve with
/// R + I (condition ~ 2 / (pi - theta)) adds error of the same order as the
/// log's own sensitivity there. False within kCutLocusMargin of pi.
template <int N>
bool decompose(const MatN<N>& R, Basis<N>& b) {
  constexpr int m = N / 2, me = (N + 1) / 2;
  const MatN<N> I = MatN<N>::Identity();
  // K = (R - I)(R + I)^{-1}, from K (R + I) = R - I by Gaussian elimination
  // with partial pivoting on columns (column operations are contiguous in
  // Eigen's storage; its own solvers go through blocked kernels, slow at
  // these sizes): A = R + I is made lower triangular by column operations,
  // applied to B = R - I as well, then K A = B is solved column by column.
  MatN<N> A = R + I, K = R - I;
  for (int c = 0; c < N; ++c) {
    int p = c;
    for (int j = c + 1; j < N; ++j)
      if (std::abs(A(c, j)) > std::abs(A(c, p))) p = j;
    if (A(c, p) == 0.0) return false;  // R + I singular: an angle pi
    if (p != c) {
      A.col(p).swap(A.col(c));
      K.col(p).swap(K.col(c));
    }
    const double inv = 1.0 / A(c, c);
    for (int j = c + 1; j < N; ++j) {
      const double f = A(c, j) * inv;
      if (f == 0.0) continue;
      A.col(j) -= f * A.col(c);
      K.col(j) -= f * K.col(c);
    }
  }
  // every column operation (swaps included) right-multiplied A and B by the
  // same matrix E, so K still solves K (A E) = B E, now with A E lower
  // triangular
  for (int c = N - 1; c >= 0; --c) {
    for (int j = c + 1; j < N; ++j) K.col(c) -= A(j, c) * K.col(j);
    K.col(c) /= A(c, c);
  }
  K = (0.5 * (K - K.transpose())).eval();
  if (!K.allFinite()) return false;
  MatN<N> Q = I;
  using VecN = Eigen::Matrix<double, N, 1>;
  for (int k = 0; k + 2 < N; ++k) {
    double tail = 0.0;
    for (int i = k + 2; i < N; ++i) tail += K(i, k) * K(i, k);
    if (tail == 0.0) continue;
    const double x0 = K(k + 1, k), norm = std::sqrt(tail + x0 * x0);
    const double alpha = x0 >= 0.0 ? -norm : norm;
    VecN v = VecN::Zero();
    for (int i = k + 2; i < N; ++i) v(i) = K(i, k);
    v(k + 1) = x0 - alpha;
    const double beta = 2.0 / (tail + v(k + 1) * v(k + 1));
    // H K H for skew K and H = I - beta v v^T: K + v p^T - p v^T, p = beta K v.
    const VecN p = beta * K.lazyProduct(v);
    K += v * p.transpose() - p * v.transpose();
    const VecN qv = Q.lazyProduct(v);
    Q -= (beta * qv) * v.transpose();
  }
  // The SVD of M through that of the upper bidiagonal B = M^T (m x me):
  // B = U diag(d) W^T gives M U(:, k) = d_k W(:, k). For odd n, B has one
  // more column than rows, holding only its last superdiagonal entry;
  // rotations of columns (j, m), j = m-1..0, each killing B(j, m) with d_j,
  // move it out first, so the rest is a square SVD and W's last column is
  // M's left null vector (the rotation axis).
  double d[me], e[me];
  for (int a = 0; a < me; ++a) {
    d[a] = a < m ? -K(2 * a + 1, 2 * a) : 0.0;
    e[a] = a + 1 < me ? K(2 * a + 2, 2 * a + 1) : 0.0;
  }
  Eigen::Matrix<double, me, me> W = Eigen::Matrix<double, me, me>::Identity();
  if constexpr (N % 2 == 1) {
    double x = e[m - 1];
    e[m - 1] = 0.0;
    for (int j = m - 1; j >= 0 && x != 0.0; --j) {
      const double r = std::sqrt(d[j] * d[j] + x * x), c = d[j] / r, s = x / r;
      d[j] = r;
      for (int i = 0; i < me; ++i) {
        const double wj = W(i, j), wm = W(i, m);
        W(i, j) = c * wj + s * wm;
        W(i, m) = -s * wj + c * wm;
      }
      x = j > 0 ? -s * e[j - 1] : 0.0;
      if (j > 0) e[j - 1] *= c;
    }
  }
  Eigen::Matrix<double, m, m> U, V;
  if (!bidiagonal_svd<m>(d, e, U, V)) return false;
  for (int k = 0; k < m; ++k) {
    VecN y = VecN::Zero(), x = VecN::Zero();
    for (int c = 0; c < m; ++c) y += U(c, k) * Q.col(2 * c + 1);
    for (int a = 0; a < me; ++a) {
      double w = 0.0;
      for (int c = 0; c < m; ++c) w += W(a, c) * V(c, k);
      x += w * Q.col(2 * a);
    }
    b.Q.col(2 * k) = y;
    b.Q.col(2 * k + 1) = x;
  }
  if constexpr (N % 2 == 1) {
    VecN x = VecN::Zero();
    for (int a = 0; a < me; ++a) x += W(a, m) * Q.col(2 * a);
    b.Q.col(N - 1) = x;
  }
  const MatN<N> RQ = R.lazyProduct(b.Q);
  for (int k = 0; k < m; ++k) {
    const auto q0 = b.Q.col(2 * k), q1 = b.Q.col(2 * k + 1);
    const double c = 0.5 * (q0.dot(RQ.col(2 * k)) + q1.dot(RQ.col(2 * k + 1)));
    const double s = 0.5 * (q1.dot(RQ.col(2 * k)) - q0.dot(RQ.col(2 * k + 1)));
    const double t = std::atan2(s, c), r = 1.0 / std::sqrt(c * c + s * s);
    if (so::kPi - std::abs(t) < SoNBezierJets::kCutLocusMargin) return false;
    b.theta[k] = t;
    b.cos_theta[k] = c * r;
    b.sin_theta[k] = s * r;
  }
  return true;
}

/// Complex eigenbasis indices: i < m is the eigenvalue e^{+i theta} of plane
/// i, m <= i < 2m the eigenvalue e^{-i theta} of plane i - m, 2m the axis
/// (odd n). The complex matrices of a real matrix X here, F^H X F, satisfy
/// Z(p(i), p(j)) = conj(Z(i, j)) for the partner p (the other sign of the
/// same plane; the axis is its own partner), so only the rows i < m and the
/// axis row are stored and computed ("upper rows"); the others are read
/// through `at`.
template <int N>
struct Layout {
  static constexpr int m = N / 2;
  static constexpr bool odd = N % 2 == 1;
  static constexpr int axis = 2 * m;
  static constexpr bool upper(int i) { return i < m || i == axis; }
  static constexpr int partner(int i) { return i < m ? i + m : i < 2 * m ? i - m : i; }
  template <class F>
  static void for_upper(F f) {
    for (int i = 0; i < m; ++i) f(i);
    if constexpr (odd) f(axis);
  }
  static Cx at(const CMatN<N>& Z, int i, int j) {
    return upper(i) ? Z(i, j) : conj(Z(partner(i), partner(j)));
  }
};

/// F^H X F (upper rows) and back, for real X in the basis Q: with F per
/// plane the columns (1, -i)/sqrt 2, (1, i)/sqrt 2, the 2 x 2 block
/// [[x11, x12], [x21, x22]] of planes (P, R) gives
/// Z(P+, R+) = ((x11 + x22) + i (x21 - x12))/2, Z(P+, R-) = ((x11 - x22) + i (x21 + x12))/2.
template <int N>
void to_complex(const MatN<N>& X, CMatN<N>& Z) {
  using L = Layout<N>;
  constexpr int m = L::m, a = L::axis;
  for (int P = 0; P < m; ++P) {
    for (int R = 0; R < m; ++R) {
      const double x11 = X(2 * P, 2 * R), x12 = X(2 * P, 2 * R + 1);
      const double x21 = X(2 * P + 1, 2 * R), x22 = X(2 * P + 1, 2 * R + 1);
      Z(P, R) = Cx(0.5 * (x11 + x22), 0.5 * (x21 - x12));
      Z(P, R + m) = Cx(0.5 * (x11 - x22), 0.5 * (x21 + x12));
    }
    if constexpr (L::odd) Z(P, a) = Cx(X(2 * P, a), X(2 * P + 1, a)) * kInvSqrt2;
  }
  if constexpr (L::odd) {
    for (int R = 0; R < m; ++R) {
      Z(a, R) = Cx(X(a, 2 * R), -X(a, 2 * R + 1)) * kInvSqrt2;
      Z(a, R + m) = conj(Z(a, R));
    }
    Z(a, a) = X(a, a);
  }
}

template <int N>
void to_real(const CMatN<N>& Z, MatN<N>& X) {
  using L = Layout<N>;
  constexpr int m = L::m, a = L::axis;
  constexpr double r2 = 1.41421356237309504880168872420969808;
  for (int P = 0; P < m; ++P) {
    for (int R = 0; R < m; ++R) {
      const Cx p = Z(P, R) + Z(P, R + m), q = Z(P, R) - Z(P, R + m);
      X(2 * P, 2 * R) = p.re;
      X(2 * P + 1, 2 * R) = p.im;
      X(2 * P + 1, 2 * R + 1) = q.re;
      X(2 * P, 2 * R + 1) = -q.im;
    }
    if constexpr (L::odd) {
      X(2 * P, a) = r2 * Z(P, a).re;
      X(2 * P + 1, a) = r2 * Z(P, a).im;
    }
  }
  if constexpr (L::odd) {
    for (int R = 0; R < m; ++R) {
      X(a, 2 * R) = r2 * Z(a, R).re;
      X(a, 2 * R + 1) = -r2 * Z(a, R).im;
    }
    X(a, a) = Z(a, a).re;
  }
}

/// The block rotation exp(s Theta) and, with tables, the eigenvalue angles
/// psi = s theta per complex index and the table phi(i (psi_j - psi_i)) of
/// Psi (upper rows), with its inverse for the log.
template <int N>
struct Spectrum {
  static constexpr int m = N / 2;
  double psi[N];
  Cx half[N];  ///< e^{i psi / 2}
  double cs[m > 0 ? m : 1], sn[m > 0 ? m : 1];
  Cx phi[N][N];
  Cx inv_phi[N][N];

  enum Tables { kRotationOnly, kPsi, kPsiAndInverse };

  Spectrum(const Basis<N>& b, double s, Tables tables) {
    for (int k = 0; k < m; ++k) {
      double c, d;  // cos and sin of s theta / 2
      if (s == 1.0) {
        // from the block's cos and sin: t = tan(theta/2) = sin/(1 + cos) or
        // (1 - cos)/sin, whichever has no cancellation; e^{i theta/2} then has
        // absolute error ~eps at every angle (no sine or cosine call)
        const double cb = b.cos_theta[k], sb = b.sin_theta[k];
        const double t = cb >= 0.0 ? sb / (1.0 + cb) : (1.0 - cb) / sb;
        c = 1.0 / std::sqrt(1.0 + t * t);
        d = t * c;
      } else {
        c = std::cos(0.5 * s * b.theta[k]);
        d = std::sin(0.5 * s * b.theta[k]);
      }
      cs[k] = (c - d) * (c + d);
      sn[k] = 2.0 * c * d;
      psi[k] = s * b.theta[k];
      psi[k + m] = -psi[k];
      half[k] = {c, d};
      half[k + m] = {c, -d};
    }
    if constexpr (N % 2 == 1) {
      psi[N - 1] = 0.0;
      half[N - 1] = 1.0;
    }
    if (tables == kRotationOnly) return;
    // phi(iz) = e^{iz/2} sin(z/2)/(z/2), z = psi_j - psi_i: the phase from the
    // half angles (absolute error ~eps), sin(x)/x from its series below
    // |x| = 1, else from the phase (no small divisor). phi(-iz) = conj(phi(iz))
    // fills half of the upper rows from the other half.
    auto set = [&](int i, int j) {
      const double x = 0.5 * (psi[j] - psi[i]);
      const Cx ph = half[j] * conj(half[i]);
      const double sinc = x * x < numerics::kSeriesThresholdSq ? sinc_series(x * x) : ph.im / x;
      phi[i][j] = ph * sinc;
      if (tables == kPsiAndInverse) inv_phi[i][j] = conj(ph) / sinc;
    };
    auto mirror = [&](int i, int j, int i0, int j0, bool conjugate) {
      phi[i][j] = conjugate ? conj(phi[i0][j0]) : phi[i0][j0];
      if (tables == kPsiAndInverse) inv_phi[i][j] = conjugate ? conj(inv_phi[i0][j0]) : inv_phi[i0][j0];
    };
    for (int P = 0; P < m; ++P)
      for (int R = P; R < m; ++R) {
        set(P, R);          // psi_R - psi_P
        set(P, R + m);      // -psi_R - psi_P
        if (R == P) continue;
        mirror(R, P, P, R, true);
        mirror(R, P + m, P, R + m, false);
      }
    if constexpr (N % 2 == 1) {
      constexpr int a = N - 1;
      for (int P = 0; P < m; ++P) {
        set(P, a);                   // -psi_P
        mirror(a, P, P, a, true);    // psi_P
        mirror(a, P + m, P, a, false);
      }
      phi[a][a] = 1.0;
      inv_phi[a][a] = 1.0;
    }
  }
  /// e^{-mu_i} = e^{-i psi_i}.
  Cx inv_eig(int i) const { return conj(half[i] * half[i]); }

  /// X <- E X, X <- E^T X, X <- X E, X <- E^T X E for E = exp(s Theta).
  void rotate_left(MatN<N>& X, double sign = 1.0) const {
    for (int k = 0; k < m; ++k) {
      const double c = cs[k], s = sign * sn[k];
      const Eigen::Matrix<double, 1, N> r0 = X.row(2 * k), r1 = X.row(2 * k + 1);
      X.row(2 * k) = c * r0 - s * r1;
      X.row(2 * k + 1) = s * r0 + c * r1;
    }
  }
  void rotate_right(MatN<N>& X) const {
    for (int k = 0; k < m; ++k) {
      const Eigen::Matrix<double, N, 1> c0 = X.col(2 * k), c1 = X.col(2 * k + 1);
      X.col(2 * k) = cs[k] * c0 + sn[k] * c1;
      X.col(2 * k + 1) = -sn[k] * c0 + cs[k] * c1;
    }
  }
  void conjugate(MatN<N>& X) const {
    rotate_left(X, -1.0);
    rotate_right(X);
  }
};

/// quad(X) of the file comment at X0 = s Theta (upper rows of the complex
/// basis), given X (real basis and complex) and Y = Psi(X) (real basis).
template <int N>
void quad(const Spectrum<N>& sp, const MatN<N>& Y, const MatN<N>& X, const CMatN<N>& Xc, CMatN<N>& out) {
  using L = Layout<N>;
  // C = EY X - X EY as one n x 2n by 2n x n product
  Eigen::Matrix<double, N, 2 * N> left;
  Eigen::Matrix<double, 2 * N, N> right;
  MatN<N> EY = Y;
  sp.rotate_left(EY);
  left << EY, X;
  right << X, -EY;
  MatN<N> C;
  C.noalias() = left.lazyProduct(right);
  MatN<N> Y2;
  Y2.noalias() = Y.lazyProduct(Y);
  CMatN<N> Cc, Y2c;
  to_complex(C, Cc);
  to_complex(Y2, Y2c);
  // The commutator identity and the first-difference formula below have
  // absolute error ~ n eps |X|^2 / |d|, which kConfluent min(1, |X|^2) <= |d|
  // keeps below ~n eps / kConfluent max(1, |X|^2): relative for large
  // arguments, absolute (to the tolerance of a jet) for small ones, where
  // almost no pair is confluent then.
  const double confluent = kConfluent * std::min(1.0, std::max(X.squaredNorm(), Y.squaredNorm()));
  // All rows of X and phi for the explicit sums (the diagonal pairs always
  // need them), the lower ones by conjugation.
  CMatN<N> Xf, Pf;
  for (int k = 0; k < N; ++k)
    for (int j = 0; j < N; ++j) {
      Xf(k, j) = L::at(Xc, k, j);
      Pf(k, j) = L::upper(k) ? sp.phi[k][j] : conj(sp.phi[L::partner(k)][L::partner(j)]);
    }
  L::for_upper([&](int i) {
    const Cx inv_eig = sp.inv_eig(i);
    double inv_dk[N];
    bool near[N];
    for (int k = 0; k < N; ++k) {
      const double dk = sp.psi[k] - sp.psi[i];
      near[k] = std::abs(dk) <= confluent;
      inv_dk[k] = near[k] ? 0.0 : 1.0 / dk;
    }
    for (int j = 0; j < N; ++j) {
      const double d = sp.psi[i] - sp.psi[j];
      if (std::abs(d) > confluent) {
        // 2 e^{-mu_i} C_ij / (mu_i - mu_j), mu_i - mu_j = i d
        out(i, j) = times_i(-2.0 / d, inv_eig * Cc(i, j)) - Y2c(i, j);
        continue;
      }
      // e^{-mu_i} exp[mu_i, mu_k, mu_j] = exp[0, mu_k - mu_i, mu_j - mu_i]: for
      // mu_k away from mu_i (and so from mu_j) by the first differences,
      // exp[mu_i, mu_j, mu_k] = (exp[mu_i, mu_j] - exp[mu_j, mu_k]) / (mu_i - mu_k),
      // else by the series.
      const double dj = -d;
      const Cx hj = sp.half[j] * conj(sp.half[i]);
      const Cx wj = hj * hj;  // e^{mu_j - mu_i}
      Cx sum(0.0);
      for (int k = 0; k < N; ++k) {
        const Cx c = near[k] ? exp_dd2_series(sp.psi[k] - sp.psi[i], dj)
                             : times_i(inv_dk[k], sp.phi[i][j] - wj * Pf(j, k));
        sum += c * (Xc(i, k) * Xf(k, j));
      }
      out(i, j) = 2.0 * sum - Y2c(i, j);
    }
  });
}

/// A de Casteljau point with its body jet, kept in the basis Q of the step
/// that made it (the next step changes basis with one product per point
/// instead of going to the ambient basis and back):
/// P(u + h) = g exp(Q (h w1 + h^2/2 w2) Q^T + O(h^3)), and gq = g Q.
/// w1_block: w1 is block diagonal (a first-level leg's Theta); w2_zero: w2 = 0.
template <int N>
struct Point {
  MatN<N> g, gq, Q, w1, w2;
  bool w1_block = false;
  bool w2_zero = true;
};

/// W w W^T for the change of basis W (w block diagonal if `block`: then W w
/// is two column scalings per plane). Every product here is a
/// coefficient-based (lazy) product: for n >= 7 Eigen would otherwise use its
/// packed GEMM kernel, several times slower at these sizes.
template <int N>
void change_basis(const MatN<N>& W, const MatN<N>& w, bool block, MatN<N>& out) {
  MatN<N> t;
  if (block) {
    t.setZero();
    for (int k = 0; k < N / 2; ++k) {
      const double theta = w(2 * k + 1, 2 * k);
      t.col(2 * k) = theta * W.col(2 * k + 1);
      t.col(2 * k + 1) = -theta * W.col(2 * k);
    }
  } else {
    t.noalias() = W.lazyProduct(w);
  }
  out.noalias() = t.lazyProduct(W.transpose());
}

/// [X, Y] for skew X, Y: XY - (XY)^T.
template <int N>
MatN<N> commutator(const MatN<N>& X, const MatN<N>& Y) {
  MatN<N> P;
  P.noalias() = X.lazyProduct(Y);
  return P - P.transpose();
}

/// G = A exp(u log(A^T B)) with its body jet up to `order`; false near the
/// cut locus.
template <int N>
bool geodesic_step(const Point<N>& A, const Point<N>& B, double u, int order, Point<N>& G) {
  using L = Layout<N>;
  constexpr int m = L::m;
  Basis<N> b;
  const MatN<N> R0 = A.g.transpose().lazyProduct(B.g);
  if (!decompose(R0, b)) return false;
  const MatN<N>& Q = b.Q;
  const Spectrum<N> ex(b, u, order == 0 ? Spectrum<N>::kRotationOnly : Spectrum<N>::kPsi);
  G.gq.noalias() = A.g.lazyProduct(Q);
  ex.rotate_right(G.gq);
  G.g.noalias() = G.gq.lazyProduct(Q.transpose());
  G.Q = Q;
  G.w1_block = false;
  G.w2_zero = true;
  if (order == 0) return true;

  const Spectrum<N> lg(b, 1.0, Spectrum<N>::kPsiAndInverse);
  MatN<N> WA, WB, a1, b1;
  WA.noalias() = Q.transpose().lazyProduct(A.Q);
  WB.noalias() = Q.transpose().lazyProduct(B.Q);
  change_basis(WA, A.w1, A.w1_block, a1);
  change_basis(WB, B.w1, B.w1_block, b1);
  MatN<N> x1 = a1;
  lg.conjugate(x1);
  x1 = -x1;
  const MatN<N> rho1 = x1 + b1;
  CMatN<N> rho1c, L1c, M1c, nu1c;
  to_complex(rho1, rho1c);
  L::for_upper([&](int i) {
    for (int j = 0; j < N; ++j) {
      L1c(i, j) = rho1c(i, j) * lg.inv_phi[i][j];
      M1c(i, j) = u * L1c(i, j);
    }
  });
  for (int k = 0; k < m; ++k) M1c(k, k) += Cx(0.0, b.theta[k]);
  L::for_upper([&](int i) {
    for (int j = 0; j < N; ++j) nu1c(i, j) = ex.phi[i][j] * M1c(i, j);
  });
  MatN<N> L1, M1, nu1;
  to_real(L1c, L1);
  to_real(nu1c, nu1);
  M1 = u * L1;
  for (int k = 0; k < m; ++k) {
    M1(2 * k + 1, 2 * k) += b.theta[k];
    M1(2 * k, 2 * k + 1) -= b.theta[k];
  }
  MatN<N> y1 = a1;
  ex.conjugate(y1);
  G.w1 = y1 + nu1;
  if (order == 1) return true;

  MatN<N> rho2 = commutator(x1, b1), a2, t;
  if (!A.w2_zero) {
    change_basis(WA, A.w2, false, a2);
    t = a2;
    lg.conjugate(t);
    rho2 -= t;
  }
  if (!B.w2_zero) {
    change_basis(WB, B.w2, false, t);
    rho2 += t;
  }
  CMatN<N> q, rho2c, M2c;
  quad(lg, rho1, L1, L1c, q);
  to_complex(rho2, rho2c);
  L::for_upper([&](int i) {
    for (int j = 0; j < N; ++j) M2c(i, j) = 2.0 * L1c(i, j) + u * ((rho2c(i, j) - q(i, j)) * lg.inv_phi[i][j]);
  });
  quad(ex, nu1, M1, M1c, q);
  L::for_upper([&](int i) {
    for (int j = 0; j < N; ++j) q(i, j) += ex.phi[i][j] * M2c(i, j);
  });
  MatN<N> nu2;
  to_real(q, nu2);
  if (!A.w2_zero) {
    ex.conjugate(a2);
    nu2 += a2;
  }
  nu2 += commutator(y1, nu1);
  G.w2 = nu2;
  G.w2_zero = false;
  return true;
}

template <int N>
class SoNJets final : public SoNBezierJets {
 public:
  SoNJets(const std::vector<double>& points, const std::vector<std::size_t>& offset) {
    const std::size_t S = offset.size() - 1;
    segments_.resize(S);
    for (std::size_t i = 0; i < S; ++i) {
      Segment& seg = segments_[i];
      seg.degree = static_cast<int>(offset[i + 1] - offset[i]);
      seg.first_leg = legs_.size();
      seg.ok = seg.degree >= 1 && seg.degree <= kMaxDegree;
      for (int j = 0; seg.ok && j < seg.degree; ++j) {
        const Eigen::Map<const MatN<N>> b0(points.data() + (offset[i] + j) * N * N);
        const Eigen::Map<const MatN<N>> b1(points.data() + (offset[i] + j + 1) * N * N);
        Leg leg;
        if (!decompose(MatN<N>(b0.transpose() * b1), leg.basis)) {
          seg.ok = false;
          break;
        }
        leg.theta.setZero();
        for (int k = 0; k < N / 2; ++k) {
          leg.theta(2 * k + 1, 2 * k) = leg.basis.theta[k];
          leg.theta(2 * k, 2 * k + 1) = -leg.basis.theta[k];
        }
        leg.C = b0 * leg.basis.Q;
        legs_.push_back(leg);
      }
      if (!seg.ok) legs_.resize(seg.first_leg);
    }
  }

  bool jet(int i, double u, double dudt, int order, double* value, double* velocity,
           double* acceleration) const override {
    const Segment& seg = segments_[static_cast<std::size_t>(i)];
    if (!seg.ok) return false;
    // Two buffers of de Casteljau points, swapped per level (no copies).
    Point<N> buffers[2][kMaxDegree];
    Point<N>* level = buffers[0];
    Point<N>* next = buffers[1];
    for (int j = 0; j < seg.degree; ++j) {
      const Leg& leg = legs_[seg.first_leg + static_cast<std::size_t>(j)];
      const Spectrum<N> ex(leg.basis, u, Spectrum<N>::kRotationOnly);
      level[j].gq = leg.C;
      ex.rotate_right(level[j].gq);
      level[j].g.noalias() = level[j].gq.lazyProduct(leg.basis.Q.transpose());
      level[j].Q = leg.basis.Q;
      level[j].w1 = leg.theta;
      level[j].w1_block = true;
      level[j].w2_zero = true;
    }
    for (int m = seg.degree - 1; m >= 1; --m) {
      for (int j = 0; j < m; ++j)
        if (!geodesic_step(level[j], level[j + 1], u, order, next[j])) return false;
      std::swap(level, next);
    }
    const Point<N>& p = level[0];
    Eigen::Map<MatN<N>> out_value(value);
    out_value = p.g;
    // c Q w Q^T = (g Q) w Q^T
    if (order >= 1) {
      Eigen::Map<MatN<N>> out_velocity(velocity);
      const MatN<N> t = p.gq.lazyProduct(p.w1);
      out_velocity.noalias() = t.lazyProduct(p.Q.transpose()) * dudt;
    }
    if (order >= 2) {
      Eigen::Map<MatN<N>> out_acceleration(acceleration);
      if (p.w2_zero) {
        out_acceleration.setZero();
      } else {
        const MatN<N> t = p.gq.lazyProduct(p.w2);
        out_acceleration.noalias() = t.lazyProduct(p.Q.transpose()) * (dudt * dudt);
      }
    }
    return true;
  }

 private:
  /// A first-level leg: b_j exp(u X_j) = C exp(u Theta) Q^T, C = b_j Q,
  /// X_j = Q Theta Q^T (theta: Theta as a matrix).
  struct Leg {
    Basis<N> basis;
    MatN<N> theta, C;
  };
  struct Segment {
    int degree = 0;
    std::size_t first_leg = 0;
    bool ok = false;
  };
  std::vector<Leg> legs_;
  std::vector<Segment> segments_;
};

}  // namespace

std::unique_ptr<SoNBezierJets> SoNBezierJets::make(int n, const std::vector<double>& points,
                                                   const std::vector<std::size_t>& offset) {
  switch (n) {
    case 4: return std::make_unique<SoNJets<4>>(points, offset);
    case 5: return std::make_unique<SoNJets<5>>(points, offset);
    case 6: return std::make_unique<SoNJets<6>>(points, offset);
    case 7: return std::make_unique<SoNJets<7>>(points, offset);
    case 8: return std::make_unique<SoNJets<8>>(points, offset);
    default: return nullptr;
  }
}

}  // namespace riembez::detail
