// The compiled half of the Python package: riembez._riembez (pybind11).
// python/riembez/__init__.py shapes the public API around it; this file
// holds what must be C++: the conversions between numpy arrays and the
// library's point matrices, the mapping of riembez's typed errors to Python
// exceptions, and the GIL policy.
//
// Layouts. A point is the manifold's rows x cols matrix (Eigen, column-major
// in the library). numpy sees it as the CLI's CSV does, row-major: (rows,
// cols) for matrix spaces (SO(n), SPD(n), Gr(n,k)), (rows,) for the vector
// spaces (R^m, S^d, H^d). A batch of m points is (m, rows, cols) or (m, rows),
// C order.
//
// The GIL. Method::solve, the batch evaluation, the metrics and sweeps run
// with the GIL released (py::gil_scoped_release), so other Python threads
// run meanwhile and several constructions proceed in parallel. Inside a
// released region only C++ objects are touched: the input arrays are
// converted (or their buffers pinned by an owning py::array held outside
// the region) and the output arrays allocated before it, and only raw
// pointers cross into it. Exceptions thrown inside unwind through the
// release guard, which takes the GIL back before the translator below
// builds the Python exception.
//
// Ctrl-C. Python's SIGINT handler only sets a flag, which the interpreter
// reads between bytecodes, never while C++ runs. So a long call from the
// main thread installs an interrupt hook (riembez/core/interrupt.hpp) that
// takes the GIL at most every 20 ms and runs the pending signal handlers
// (PyErr_CheckSignals): when one raises (KeyboardInterrupt), the library
// stops at its next interruption point, and the call raises that exception
// once the GIL is back. A construction's interruption points are listed in
// interrupt.hpp; a sweep's are between cells and between the methods of a
// cell. A call from another thread is not interrupted (Python delivers
// signals to the main thread only).
//
// No Ceres header is included here (compile time; the library hides Ceres
// behind its Method interface).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "riembez/core/logging.hpp"
#include "riembez/core/error.hpp"
#include "riembez/core/interrupt.hpp"
#include "riembez/core/random.hpp"
#include "riembez/curves/curve.hpp"
#include "riembez/curves/extrapolation.hpp"
#include "riembez/experiments/io.hpp"
#include "riembez/experiments/sweep.hpp"
#include "riembez/geometry/manifold.hpp"
#include "riembez/methods/method.hpp"

#ifndef RIEMBEZ_VERSION
#define RIEMBEZ_VERSION "unknown"
#endif

namespace py = pybind11;

namespace {

using riembez::Mat;
/// Any array-like input, converted to contiguous float64 (a copy only when
/// the input is not already one).
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// ------------------------------------------------------------ exceptions --

/// The Python exception types. Module init keeps one reference to each that
/// is never dropped, so plain handles stay valid as long as the interpreter.
py::handle g_cut_locus_error;
py::handle g_out_of_range_error;

// ------------------------------------------------------------- Ctrl-C --

/// threading.main_thread().ident, read at import.
unsigned long g_main_thread = 0;

/// The pending signals of the main thread, checked from C++ that runs with
/// the GIL released. Made and consumed with the GIL held.
class SignalWatch {
 public:
  SignalWatch() : active_(PyThread_get_thread_ident() == g_main_thread) {}
  ~SignalWatch() {
    Py_XDECREF(type_);
    Py_XDECREF(value_);
    Py_XDECREF(traceback_);
  }
  SignalWatch(const SignalWatch&) = delete;
  SignalWatch& operator=(const SignalWatch&) = delete;

  bool active() const { return active_; }

  /// Called without the GIL, as often as the library asks: true once a
  /// signal handler has raised (the exception is kept for raise_if_caught).
  bool poll() noexcept {
    if (!active_ || type_) return type_ != nullptr;
    const auto now = std::chrono::steady_clock::now();
    if (now < next_) return false;
    next_ = now + std::chrono::milliseconds(20);
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return false;
    PyErr_Fetch(&type_, &value_, &traceback_);
    return true;
  }
  static bool hook(void* self) { return static_cast<SignalWatch*>(self)->poll(); }

  /// With the GIL: raises the exception a handler raised during the call
  /// (kept by poll, or pending now), if any.
  void raise_if_caught() {
    if (!active_) return;
    if (type_) {
      PyErr_Restore(type_, value_, traceback_);
      type_ = value_ = traceback_ = nullptr;
      throw py::error_already_set();
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }

 private:
  bool active_;
  std::chrono::steady_clock::time_point next_ = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
  PyObject* type_ = nullptr;
  PyObject* value_ = nullptr;
  PyObject* traceback_ = nullptr;
};

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// ----------------------------------------------------------- conversions --

/// A point matrix as numpy, in the layout above.
py::array point_to_numpy(const Eigen::MatrixXd& m) {
  if (m.cols() == 1) {
    py::array_t<double> a(m.rows());
    std::copy(m.data(), m.data() + m.rows(), a.mutable_data());
    return std::move(a);
  }
  py::array_t<double> a({m.rows(), m.cols()});
  double* out = a.mutable_data();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) out[i * m.cols() + j] = m(i, j);
  return std::move(a);
}

/// Points (m, rows, cols) or (m, rows) from the library's column-major
/// blocks, in place: each block of P = rows * cols doubles is transposed to
/// row-major (nothing to do for vectors). Square blocks swap their entries
/// in place (3 x 3 unrolled: SO(3)'s fast kernels run at ~20 ns a point, so
/// this pass must stay well below that); others go through one block of
/// scratch.
void column_blocks_to_row_major(double* data, std::size_t m, int rows, int cols) {
  if (cols == 1 || rows == 1) return;
  const std::size_t P = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  if (rows == 3 && cols == 3) {
    for (std::size_t k = 0; k < m; ++k) {
      double* b = data + 9 * k;
      std::swap(b[1], b[3]);
      std::swap(b[2], b[6]);
      std::swap(b[5], b[7]);
    }
    return;
  }
  if (rows == cols) {
    for (std::size_t k = 0; k < m; ++k) {
      double* b = data + k * P;
      for (int i = 0; i < rows; ++i)
        for (int j = i + 1; j < cols; ++j) std::swap(b[i * cols + j], b[j * rows + i]);
    }
    return;
  }
  std::vector<double> block(P);
  for (std::size_t k = 0; k < m; ++k) {
    double* b = data + k * P;
    std::copy(b, b + P, block.begin());
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) b[i * cols + j] = block[static_cast<std::size_t>(i + j * rows)];
  }
}

/// A point or tangent vector of M from numpy: shape (rows, cols), or (rows,)
/// on the vector spaces. ValueError naming `what` otherwise.
Mat point_from_numpy(const py::handle& obj, const riembez::Manifold& M, const char* what) {
  DoubleArray a = DoubleArray::ensure(obj);
  if (!a) throw py::value_error(std::string(what) + ": expected an array of numbers");
  const int r = M.rows(), c = M.cols();
  const bool matrix_shape = a.ndim() == 2 && a.shape(0) == r && a.shape(1) == c;
  const bool vector_shape = c == 1 && a.ndim() == 1 && a.shape(0) == r;
  if (!matrix_shape && !vector_shape)
    throw py::value_error(
        std::string(what) + ": expected shape " +
        (c == 1 ? "(" + std::to_string(r) + ",)" : "(" + std::to_string(r) + ", " + std::to_string(c) + ")") +
        " for a point of " + M.name() + ", got " + shape_text(a));
  Mat m(r, c);
  const double* p = a.data();
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = p[i * c + j];
  return m;
}

/// The times of an evaluation: a scalar, or an array of any shape (its
/// shape leads the output's).
struct Times {
  DoubleArray array;  ///< owns the buffer (empty for a Python float)
  double scalar_value = 0.0;
  bool from_float = false;
  std::size_t size = 0;
  bool scalar = false;
  std::vector<py::ssize_t> shape;
  const double* data() const { return from_float ? &scalar_value : array.data(); }
};

Times times_from_python(const py::handle& t) {
  Times T;
  if (PyFloat_Check(t.ptr())) {  // the common scalar call, without an array
    T.from_float = T.scalar = true;
    T.scalar_value = PyFloat_AS_DOUBLE(t.ptr());
    T.size = 1;
    return T;
  }
  T.array = DoubleArray::ensure(t);
  if (!T.array) throw py::value_error("t: expected a number or an array of numbers");
  T.scalar = T.array.ndim() == 0;
  T.size = static_cast<std::size_t>(T.array.size());
  for (py::ssize_t d = 0; d < T.array.ndim(); ++d) T.shape.push_back(T.array.shape(d));
  return T;
}

/// An output array for `times`, each entry `tail` (the point's shape or (3,)).
py::array_t<double> output_for(const Times& T, const std::vector<py::ssize_t>& tail) {
  std::vector<py::ssize_t> shape = T.scalar ? std::vector<py::ssize_t>{} : T.shape;
  shape.insert(shape.end(), tail.begin(), tail.end());
  return py::array_t<double>(shape);
}

std::vector<py::ssize_t> point_shape(const riembez::Manifold& M) {
  if (M.cols() == 1) return {M.rows()};
  return {M.rows(), M.cols()};
}

riembez::Side parse_side(const std::string& side) {
  if (side == "right") return riembez::Side::Right;
  if (side == "left") return riembez::Side::Left;
  throw py::value_error("side: expected 'right' or 'left', got '" + side + "'");
}

// -------------------------------------------------------------- Manifold --

/// riembez.Manifold: one space of the library, by its spec.
struct PyManifold {
  riembez::ManifoldPtr M;
};

PyManifold make_py_manifold(const std::string& spec) { return {riembez::make_manifold(spec)}; }

/// Runs one operation of riembez.Manifold. Its arguments are the caller's
/// own points, so a point the geometry finds invalid (InvalidPointError: an
/// SPD matrix that is not positive definite) is bad input here.
template <typename F>
auto on_user_points(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const riembez::InvalidPointError& e) {
    throw riembez::InputError("", e.what());
  }
}

// ----------------------------------------------------------------- Curve --

/// riembez.Curve: an interpolant with its method's account and the problem
/// it solved (for the metrics). The curve is immutable, so concurrent
/// evaluations from several threads are safe.
struct PyCurve {
  std::string method;
  riembez::InterpolationProblem problem;
  std::shared_ptr<const riembez::Solution> solution;
  /// The curve with each extrapolation policy (index: Extrapolation). The
  /// error policy is made with the curve; clamp and geodesic on first use,
  /// with the GIL held (which serialises their creation), since they
  /// evaluate the end jets.
  std::array<std::shared_ptr<const riembez::ExtrapolatedCurve>, 3> policies;

  std::shared_ptr<const riembez::ExtrapolatedCurve> with_policy(const std::string& text) {
    const riembez::Extrapolation e = riembez::parse_extrapolation(text, "extrapolate");
    auto& slot = policies[static_cast<std::size_t>(e)];
    if (!slot) slot = std::make_shared<const riembez::ExtrapolatedCurve>(solution->curve, e);
    return slot;
  }
  const riembez::Manifold& manifold() const { return *problem.manifold; }
};

/// An output array the caller passed (out=): float64, C-contiguous,
/// writeable, of the output's shape. Anything else is a ValueError, since
/// writing through a strided or converted copy would leave the caller's
/// array unchanged.
py::array_t<double> caller_output(const py::handle& o, const std::vector<py::ssize_t>& shape, const std::string& what) {
  std::string expected = "(";
  for (std::size_t d = 0; d < shape.size(); ++d) expected += (d ? ", " : "") + std::to_string(shape[d]);
  expected += shape.size() == 1 ? ",)" : ")";
  if (!py::isinstance<py::array>(o)) throw py::value_error(what + ": expected a numpy array of shape " + expected);
  const py::array a = py::reinterpret_borrow<py::array>(o);
  if (!a.dtype().is(py::dtype::of<double>()) || !(a.flags() & py::array::c_style) || !a.writeable())
    throw py::value_error(what + ": expected a writeable C-contiguous float64 array");
  const bool same =
      static_cast<std::size_t>(a.ndim()) == shape.size() && std::equal(shape.begin(), shape.end(), a.shape());
  if (!same) throw py::value_error(what + ": expected shape " + expected + ", got " + shape_text(a));
  return py::reinterpret_borrow<py::array_t<double>>(o);
}

/// curve(t, order, side, extrapolate, out): the values (and velocities, and
/// covariant accelerations) at every t, in one batch call of the library
/// (Curve::jet_batch, the array form of evaluate_batch(times, order, side)),
/// written straight into the numpy buffers: new arrays, or the caller's
/// (out=), so that repeated evaluation allocates nothing. Fresh arrays of
/// many megabytes cost page faults on every call once the allocator returns
/// freed memory to the system, which for three 7 MB outputs is as much as
/// the evaluation itself.
py::object evaluate(PyCurve& c, const py::handle& t, int order, const std::string& side, const std::string& extrapolate,
                    const py::object& out) {
  if (order < 0 || order > 2) throw py::value_error("order: must be 0, 1 or 2, got " + std::to_string(order));
  const riembez::Side s = parse_side(side);
  const auto curve = c.with_policy(extrapolate);
  const Times T = times_from_python(t);
  const riembez::Manifold& M = c.manifold();
  const std::vector<py::ssize_t> tail = point_shape(M);
  std::array<py::array_t<double>, 3> arrays;
  if (out.is_none()) {
    for (int k = 0; k <= order; ++k) arrays[static_cast<std::size_t>(k)] = output_for(T, tail);
  } else {
    std::vector<py::ssize_t> shape = T.scalar ? std::vector<py::ssize_t>{} : T.shape;
    shape.insert(shape.end(), tail.begin(), tail.end());
    if (order == 0 && !py::isinstance<py::tuple>(out)) {
      arrays[0] = caller_output(out, shape, "out");
    } else {
      if (!py::isinstance<py::tuple>(out) || py::len(out) != static_cast<std::size_t>(order) + 1)
        throw py::value_error("out: expected a tuple of " + std::to_string(order + 1) + " arrays for order " +
                              std::to_string(order));
      const py::tuple tuple = out.cast<py::tuple>();
      for (int k = 0; k <= order; ++k)
        arrays[static_cast<std::size_t>(k)] =
            caller_output(tuple[static_cast<std::size_t>(k)], shape, "out[" + std::to_string(k) + "]");
    }
    // Disjoint buffers: the kernels write values and derivatives together.
    const std::size_t count = T.size * static_cast<std::size_t>(M.rows() * M.cols());
    for (int a = 0; a <= order; ++a)
      for (int b = a + 1; b <= order; ++b) {
        const double* pa = arrays[static_cast<std::size_t>(a)].data();
        const double* pb = arrays[static_cast<std::size_t>(b)].data();
        if (count > 0 && pa < pb + count && pb < pa + count) throw py::value_error("out: the arrays must not overlap");
      }
  }
  double* v = arrays[0].mutable_data();
  double* d1 = order >= 1 ? arrays[1].mutable_data() : nullptr;
  double* d2 = order >= 2 ? arrays[2].mutable_data() : nullptr;
  const int rows = M.rows(), cols = M.cols();
  {
    py::gil_scoped_release release;
    curve->jet_batch(T.data(), T.size, order, s, v, d1, d2);
    column_blocks_to_row_major(v, T.size, rows, cols);
    if (d1) column_blocks_to_row_major(d1, T.size, rows, cols);
    if (d2) column_blocks_to_row_major(d2, T.size, rows, cols);
  }
  if (order == 0) return std::move(arrays[0]);
  if (order == 1) return py::make_tuple(arrays[0], arrays[1]);
  return py::make_tuple(arrays[0], arrays[1], arrays[2]);
}

/// SO(3): the body angular rate (order 1) or acceleration (order 2) at every
/// t, scipy's RotationSpline(t, 1) and (t, 2), through so3_body_rates.
py::array angular(PyCurve& c, const py::handle& t, int order, const std::string& side, const std::string& extrapolate) {
  const riembez::Manifold& M = c.manifold();
  if (M.name() != "SO(3)")
    throw py::value_error(std::string(order == 1 ? "angular_rate" : "angular_acceleration") +
                          ": defined on SO(3) only; this curve is on " + M.name());
  const riembez::Side s = parse_side(side);
  const auto curve = c.with_policy(extrapolate);
  const Times T = times_from_python(t);
  py::array_t<double> out = output_for(T, {3});
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    const std::vector<double> ts(T.data(), T.data() + T.size);
    const riembez::CurveSamples samples = curve->evaluate_batch(ts, order, s);
    riembez::so3_body_rates(samples, order == 1 ? o : nullptr, order == 2 ? o : nullptr);
  }
  return std::move(out);
}

/// The problem of interpolate(): the manifold (given, or SO(n) from square
/// points as the CLI infers it), the points from numpy and the times.
riembez::ManifoldPtr resolve_manifold(const py::object& manifold, const py::array& points) {
  if (py::isinstance<PyManifold>(manifold)) return manifold.cast<const PyManifold&>().M;
  if (py::isinstance<py::str>(manifold)) return riembez::make_manifold(manifold.cast<std::string>());
  if (!manifold.is_none()) throw py::type_error("manifold: expected None, a spec such as 'S^2', or a riembez.Manifold");
  // As the CLI reads data without --manifold: square matrices (N+1, n, n),
  // or rows of n*n numbers, are rotations.
  if (points.ndim() == 3 && points.shape(1) == points.shape(2) && points.shape(1) >= 2)
    return riembez::make_special_orthogonal(static_cast<int>(points.shape(1)));
  if (points.ndim() == 2) {
    const auto D = points.shape(1);
    const auto n = static_cast<py::ssize_t>(std::lround(std::sqrt(static_cast<double>(D))));
    if (n >= 2 && n * n == D) return riembez::make_special_orthogonal(static_cast<int>(n));
  }
  std::string forms;
  for (const std::string& f : riembez::manifold_spec_forms()) forms += (forms.empty() ? "" : ", ") + f;
  throw py::value_error("points of shape " + shape_text(points) +
                        ": without manifold= only rotations are inferred (N+1, n, n), or (N+1, n*n) row-major, "
                        "as the CLI reads them; give manifold= (one of " +
                        forms + ", e.g. 'S^2', 'R^3')");
}

std::vector<Mat> points_from_numpy(const py::array& any, const riembez::Manifold& M) {
  DoubleArray a = DoubleArray::ensure(any);
  if (!a) throw py::value_error("points: expected an array of numbers");
  const int r = M.rows(), c = M.cols();
  const py::ssize_t P = static_cast<py::ssize_t>(r) * c;
  const bool stacked = a.ndim() == 3 && a.shape(1) == r && a.shape(2) == c;
  const bool flat = a.ndim() == 2 && a.shape(1) == P;
  if (!stacked && !flat)
    throw py::value_error("points: expected shape (N+1, " +
                          (c == 1 ? std::to_string(r)
                                  : std::to_string(r) + ", " + std::to_string(c) + ") or (N+1, " + std::to_string(P)) +
                          ") for points of " + M.name() + ", got " + shape_text(a));
  const std::size_t count = static_cast<std::size_t>(a.shape(0));
  std::vector<Mat> out;
  out.reserve(count);
  const double* p = a.data();
  for (std::size_t k = 0; k < count; ++k, p += P) {
    Mat m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = p[i * c + j];
    out.push_back(std::move(m));
  }
  return out;
}

PyCurve construct(const riembez::Method& method, riembez::InterpolationProblem problem,
                  std::optional<double> construct_s = std::nullopt);

PyCurve interpolate(const py::array& points, const py::object& manifold, const py::object& times, double t0, double dt,
                    const std::string& method_name, const std::map<std::string, std::string>& options,
                    const std::string& ends, const std::vector<double>& end_velocities, double max_step_ratio) {
  const riembez::Method& method = riembez::MethodRegistry::builtin().get(method_name);
  riembez::InterpolationProblem problem;
  problem.options = riembez::Options(options);
  riembez::check_option_keys(method, problem.options);
  problem.manifold = resolve_manifold(manifold, points);
  problem.points = points_from_numpy(points, *problem.manifold);
  problem.ends.kind = riembez::parse_end_kind(ends, "ends");
  if (!end_velocities.empty()) {
    // The 2D numbers of --end-velocities: the start velocity, then the end's, each row-major.
    if (problem.ends.kind != riembez::EndKind::Clamped)
      throw riembez::InputError("end_velocities", "needs ends='clamped'");
    std::string text;
    for (double v : end_velocities) text += (text.empty() ? "" : ",") + riembez::io::format_double(v);
    riembez::io::parse_end_velocities(text, *problem.manifold, problem.ends);
  } else if (problem.ends.kind == riembez::EndKind::Clamped) {
    throw riembez::InputError("ends", "'clamped' needs end_velocities (the start velocity, then the end's)");
  }
  problem.t0 = t0;
  problem.dt = dt;
  if (!times.is_none()) {
    DoubleArray ta = DoubleArray::ensure(times);
    if (!ta || ta.ndim() != 1)
      throw py::value_error("times: expected a 1-D array of N+1 numbers" + (ta ? ", got shape " + shape_text(ta) : ""));
    if (static_cast<std::size_t>(ta.shape(0)) != problem.points.size())
      throw py::value_error("times: " + std::to_string(ta.shape(0)) + " times for " +
                            std::to_string(problem.points.size()) + " points");
    const std::vector<double> ts(ta.data(), ta.data() + ta.shape(0));
    // The CLI reader's rule: times uniform to its tolerance become the
    // knots t0 + i dt, which every method takes; others are kept as given.
    const riembez::io::TimeGrid grid = riembez::io::time_grid(ts);
    bool increasing = true;
    for (std::size_t k = 1; k < ts.size(); ++k) increasing = increasing && ts[k] > ts[k - 1];
    if (grid.uniform && increasing && std::isfinite(grid.t0) && std::isfinite(grid.dt)) {
      problem.t0 = grid.t0;
      problem.dt = grid.dt;
    } else {
      problem.times = ts;  // validate_problem names what is wrong with them
    }
  }
  // The CLI reader's data rules, from the same code and in its order
  // (consecutive points on each other's cut locus, the step-ratio cap),
  // named by index; before the method's checks, as the reader runs first.
  riembez::io::check_problem_data(problem, !manifold.is_none(), max_step_ratio, "max_step_ratio");
  // Bad input is a ValueError with the library's message: a MethodError of
  // the validation (too few points, a point off the manifold, non-uniform
  // times for a method without that form) becomes an InputError here. A
  // MethodError from the construction itself stays a method failure.
  try {
    riembez::validate_problem(method, problem);
  } catch (const riembez::MethodError& e) {
    throw riembez::InputError("", e.what());
  }
  return construct(method, std::move(problem));
}

/// Runs the method on a validated problem: the construction of interpolate()
/// and of an unpickled Curve. construct_s, when given, replaces the
/// construction's own timing (an unpickled curve keeps its original's).
PyCurve construct(const riembez::Method& method, riembez::InterpolationProblem problem,
                  std::optional<double> construct_s) {
  PyCurve c;
  c.method = method.name();
  // Ctrl-C during the construction raises KeyboardInterrupt and returns no
  // curve: at the method's next interruption point, or when it returns.
  SignalWatch signals;
  try {
    py::gil_scoped_release release;
    std::optional<riembez::ScopedInterruptHook> hook;
    if (signals.active()) hook.emplace(&SignalWatch::hook, &signals);
    auto solution = std::make_shared<riembez::Solution>(method.solve(problem));
    if (!solution->curve) throw riembez::Error(method.name() + " returned no curve");
    if (construct_s) solution->construct_s = *construct_s;
    c.solution = std::move(solution);
  } catch (...) {
    signals.raise_if_caught();  // the interrupt, rather than what it caused
    throw;
  }
  signals.raise_if_caught();
  c.problem = std::move(problem);
  c.policies[static_cast<std::size_t>(riembez::Extrapolation::Error)] =
      std::make_shared<const riembez::ExtrapolatedCurve>(c.solution->curve, riembez::Extrapolation::Error);
  return c;
}

// -------------------------------------------------------------- pickling --
//
// A Curve pickles as the problem and the method that built it, not as its
// pieces (each method has its own curve class): unpickling runs the same
// construction again, which for one riembez build on one machine gives the
// same doubles. The state also holds a fingerprint of the curve, its values
// and velocities at every breakpoint and segment midpoint, and unpickling
// holds the rebuilt curve to it bit for bit: a pickle read by a different
// riembez, or a construction that does not repeat itself (Ceres with the
// option num_threads > 1 may sum in another order), raises
// pickle.UnpicklingError instead of giving a different curve.

constexpr int kPickleFormat = 1;

/// The fingerprint's times (each breakpoint and each segment's midpoint),
/// then the values and the velocities there (right limits), column-major.
std::vector<double> fingerprint(const PyCurve& c) {
  const std::vector<double> b = c.solution->curve->breakpoints();
  std::vector<double> t;
  for (std::size_t i = 0; i < b.size(); ++i) {
    t.push_back(b[i]);
    if (i + 1 < b.size()) t.push_back(0.5 * (b[i] + b[i + 1]));
  }
  const std::size_t P = static_cast<std::size_t>(c.manifold().rows()) * static_cast<std::size_t>(c.manifold().cols());
  std::vector<double> out(t.size() * (1 + 2 * P));
  std::copy(t.begin(), t.end(), out.begin());
  double* v = out.data() + t.size();
  c.policies[static_cast<std::size_t>(riembez::Extrapolation::Error)]->jet_batch(
      t.data(), t.size(), 1, riembez::Side::Right, v, v + t.size() * P, nullptr);
  return out;
}

py::array_t<double> to_array(const std::vector<double>& x) {
  py::array_t<double> a(static_cast<py::ssize_t>(x.size()));
  std::copy(x.begin(), x.end(), a.mutable_data());
  return a;
}

py::dict curve_state(const PyCurve& c) {
  const riembez::InterpolationProblem& p = c.problem;
  py::dict d;
  d["format"] = kPickleFormat;
  d["version"] = RIEMBEZ_VERSION;
  d["method"] = c.method;
  d["manifold"] = p.manifold->name();
  py::list points;
  for (const Mat& x : p.points) points.append(point_to_numpy(x));
  d["points"] = points;
  d["t0"] = p.t0;
  d["dt"] = p.dt;
  d["times"] = p.times.empty() ? py::object(py::none()) : py::object(to_array(p.times));
  d["options"] = p.options.values();
  d["ends"] = riembez::to_string(p.ends.kind);
  d["start_velocity"] = p.ends.start_velocity.size() ? py::object(point_to_numpy(p.ends.start_velocity)) : py::none();
  d["end_velocity"] = p.ends.end_velocity.size() ? py::object(point_to_numpy(p.ends.end_velocity)) : py::none();
  d["construct_s"] = c.solution->construct_s;
  d["fingerprint"] = to_array(fingerprint(c));
  return d;
}

[[noreturn]] void unpickling_error(const std::string& message) {
  const py::object type = py::module_::import("pickle").attr("UnpicklingError");
  PyErr_SetString(type.ptr(), ("riembez.Curve: " + message).c_str());
  throw py::error_already_set();
}

PyCurve curve_from_state(const py::dict& d) {
  if (!d.contains("format") || d["format"].cast<int>() != kPickleFormat)
    unpickling_error("not a state this riembez writes (format " + std::to_string(kPickleFormat) + ")");
  const std::string version = d["version"].cast<std::string>();
  if (version != RIEMBEZ_VERSION)
    unpickling_error("pickled by riembez " + version + ", and this is riembez " + RIEMBEZ_VERSION +
                     ", whose construction may differ");
  const riembez::Method& method = riembez::MethodRegistry::builtin().get(d["method"].cast<std::string>());
  riembez::InterpolationProblem p;
  p.manifold = riembez::make_manifold(d["manifold"].cast<std::string>());
  for (const py::handle x : d["points"].cast<py::list>()) p.points.push_back(point_from_numpy(x, *p.manifold, "points"));
  p.t0 = d["t0"].cast<double>();
  p.dt = d["dt"].cast<double>();
  if (!d["times"].is_none()) p.times = d["times"].cast<std::vector<double>>();
  p.options = riembez::Options(d["options"].cast<std::map<std::string, std::string>>());
  p.ends.kind = riembez::parse_end_kind(d["ends"].cast<std::string>(), "ends");
  if (!d["start_velocity"].is_none()) p.ends.start_velocity = point_from_numpy(d["start_velocity"], *p.manifold, "v0");
  if (!d["end_velocity"].is_none()) p.ends.end_velocity = point_from_numpy(d["end_velocity"], *p.manifold, "vN");
  PyCurve c = construct(method, std::move(p), d["construct_s"].cast<double>());
  const std::vector<double> expected = d["fingerprint"].cast<std::vector<double>>();
  const std::vector<double> got = fingerprint(c);
  // Bit for bit: memcmp, since == would take -0.0 for 0.0 and fail on NaN.
  if (got.size() != expected.size() || std::memcmp(got.data(), expected.data(), got.size() * sizeof(double)) != 0) {
    double worst = got.size() == expected.size() ? 0.0 : INFINITY;
    for (std::size_t k = 0; k < std::min(got.size(), expected.size()); ++k)
      worst = std::max(worst, std::abs(got[k] - expected[k]));
    unpickling_error("the rebuilt " + c.method + " curve differs from the pickled one (by up to " +
                     riembez::io::format_double(worst) +
                     "): the construction did not repeat itself here (another build or machine)");
  }
  return c;
}

/// The library's batch evaluation of `curve` at `t` timed in C++ alone (no
/// Python in the loop): `calls` calls per measurement, the best mean of
/// `repeats` measurements, in seconds per call. api "jet_batch": into
/// buffers allocated once (the floor: no allocation in the loop);
/// "evaluate_batch": Curve::evaluate_batch(times, order, side), which returns
/// a new CurveSamples each call (its arrays allocated and zeroed), as a C++
/// caller of that API pays. The baselines scripts/bench_python.py holds
/// curve(t) against, on the same curve and times in the same process.
double time_batch(PyCurve& c, const DoubleArray& t, int order, int calls, int repeats, const std::string& api,
                  const std::string& extrapolate) {
  if (order < 0 || order > 2) throw py::value_error("order: must be 0, 1 or 2, got " + std::to_string(order));
  if (api != "jet_batch" && api != "evaluate_batch")
    throw py::value_error("api: expected 'jet_batch' or 'evaluate_batch', got '" + api + "'");
  const auto curve = c.with_policy(extrapolate);
  const riembez::Manifold& M = c.manifold();
  const std::size_t m = static_cast<std::size_t>(t.size());
  const std::size_t P = static_cast<std::size_t>(M.rows()) * static_cast<std::size_t>(M.cols());
  const double* ts = t.data();
  py::gil_scoped_release release;
  const std::vector<double> times(ts, ts + m);
  std::vector<double> v, d1, d2;
  if (api == "jet_batch") {
    v.resize(m * P);
    d1.resize(order >= 1 ? m * P : 0);
    d2.resize(order >= 2 ? m * P : 0);
  }
  double best = INFINITY;
  for (int r = 0; r < std::max(1, repeats); ++r) {
    const auto a = std::chrono::steady_clock::now();
    for (int k = 0; k < std::max(1, calls); ++k) {
      if (api == "jet_batch") {
        curve->jet_batch(ts, m, order, riembez::Side::Right, v.data(), order >= 1 ? d1.data() : nullptr,
                         order >= 2 ? d2.data() : nullptr);
      } else {
        // A virtual call into the library that allocates: not elided.
        const riembez::CurveSamples samples = curve->evaluate_batch(times, order, riembez::Side::Right);
      }
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count();
    best = std::min(best, s / std::max(1, calls));
  }
  return best;
}

py::dict method_info(const riembez::Method& m) {
  py::dict d;
  d["description"] = m.description();
  d["spaces"] = riembez::supported_spaces(m);
  d["nonuniform_times"] = m.nonuniform_times();
  d["min_N"] = m.min_N();
  d["options"] = m.option_keys();
  return d;
}

void translate_errors(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const riembez::CutLocusError& e) {
    py::object err = py::reinterpret_borrow<py::object>(g_cut_locus_error)(e.what());
    err.attr("a") = point_to_numpy(e.a());
    err.attr("b") = point_to_numpy(e.b());
    PyErr_SetObject(g_cut_locus_error.ptr(), err.ptr());
  } catch (const riembez::OutOfRangeError& e) {
    py::object err = py::reinterpret_borrow<py::object>(g_out_of_range_error)(e.what());
    err.attr("t") = e.t();
    err.attr("t_begin") = e.t_begin();
    err.attr("t_end") = e.t_end();
    PyErr_SetObject(g_out_of_range_error.ptr(), err.ptr());
  } catch (const riembez::InputError& e) {
    PyErr_SetString(PyExc_ValueError, e.what());
  } catch (const riembez::Interrupted&) {
    // Only a hook stops the library, and the hooks here keep the exception
    // that asked; this is the fallback should none be kept.
    PyErr_SetNone(PyExc_KeyboardInterrupt);
  } catch (const riembez::Error& e) {
    // MethodError from a construction or an evaluation, InvalidPointError
    // from a method's own intermediate points (an SPD recursion that loses
    // definiteness), and every other failure on valid input, as the CLI
    // counts them (exit 1). The data themselves were checked before.
    PyErr_SetString(PyExc_RuntimeError, e.what());
  }
}

}  // namespace

PYBIND11_MODULE(_riembez, m) {
  m.doc() = "riembez's compiled core; use the package riembez (its __init__ wraps this module).";
  m.attr("__version__") = RIEMBEZ_VERSION;
  riembez::quiet_solver_logging();  // failures are in the statuses and exceptions, not in glog lines
  m.attr("_DEFAULT_MAX_STEP_RATIO") = riembez::io::kDefaultMaxStepRatio;
  g_main_thread = py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();

  // Exception types: CutLocusError(RuntimeError) with the two points as .a
  // and .b; OutOfRangeError(ValueError) with .t, .t_begin, .t_end.
  py::object cut = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "riembez.CutLocusError",
      "A logarithm on the cut locus: the geodesic between the two points (.a, .b) is not unique.", PyExc_RuntimeError,
      nullptr));
  py::object oor = py::reinterpret_steal<py::object>(PyErr_NewExceptionWithDoc(
      "riembez.OutOfRangeError",
      "A curve evaluated outside its span [t_begin, t_end] with extrapolate='error' (.t, .t_begin, .t_end).",
      PyExc_ValueError, nullptr));
  m.attr("CutLocusError") = cut;
  m.attr("OutOfRangeError") = oor;
  g_cut_locus_error = cut.release();  // the module holds a reference too; this one is never dropped
  g_out_of_range_error = oor.release();
  py::register_exception_translator(&translate_errors);

  py::class_<PyManifold>(m, "Manifold",
                         "A Riemannian symmetric space by its spec: 'SO(3)', 'R^2', 'S^2', 'SPD(3)', 'Gr(4,2)', "
                         "'H^2'. Points are arrays of shape .shape: (n, n), (n, k) or (D,) for vector spaces.")
      .def(py::init(&make_py_manifold), py::arg("spec"))
      .def_property_readonly("name", [](const PyManifold& s) { return s.M->name(); })
      .def_property_readonly(
          "dim", [](const PyManifold& s) { return s.M->dim(); }, "intrinsic dimension")
      .def_property_readonly(
          "shape", [](const PyManifold& s) { return py::tuple(py::cast(point_shape(*s.M))); },
          "the numpy shape of a point")
      .def_property_readonly("injectivity_radius", [](const PyManifold& s) { return s.M->injectivity_radius(); })
      .def(
          "identity", [](const PyManifold& s) { return point_to_numpy(s.M->identity()); }, "the base point")
      .def(
          "exp",
          [](const PyManifold& s, const py::object& p, const py::object& v) {
            return on_user_points([&] {
              return point_to_numpy(s.M->exp(point_from_numpy(p, *s.M, "p"), point_from_numpy(v, *s.M, "v")));
            });
          },
          py::arg("p"), py::arg("v"), "Exp_p(v)")
      .def(
          "log",
          [](const PyManifold& s, const py::object& p, const py::object& q) {
            return on_user_points([&] {
              return point_to_numpy(s.M->log(point_from_numpy(p, *s.M, "p"), point_from_numpy(q, *s.M, "q")));
            });
          },
          py::arg("p"), py::arg("q"), "Log_p(q); CutLocusError when q is on the cut locus of p")
      .def(
          "distance",
          [](const PyManifold& s, const py::object& p, const py::object& q) {
            return on_user_points(
                [&] { return s.M->distance(point_from_numpy(p, *s.M, "p"), point_from_numpy(q, *s.M, "q")); });
          },
          py::arg("p"), py::arg("q"))
      .def(
          "inner",
          [](const PyManifold& s, const py::object& p, const py::object& u, const py::object& v) {
            return on_user_points([&] {
              return s.M->inner(point_from_numpy(p, *s.M, "p"), point_from_numpy(u, *s.M, "u"),
                                point_from_numpy(v, *s.M, "v"));
            });
          },
          py::arg("p"), py::arg("u"), py::arg("v"), "the metric at p")
      .def(
          "norm",
          [](const PyManifold& s, const py::object& p, const py::object& v) {
            return on_user_points(
                [&] { return s.M->norm(point_from_numpy(p, *s.M, "p"), point_from_numpy(v, *s.M, "v")); });
          },
          py::arg("p"), py::arg("v"))
      .def(
          "symmetry",
          [](const PyManifold& s, const py::object& p, const py::object& q) {
            return on_user_points([&] {
              return point_to_numpy(s.M->symmetry(point_from_numpy(p, *s.M, "p"), point_from_numpy(q, *s.M, "q")));
            });
          },
          py::arg("p"), py::arg("q"), "the geodesic symmetry s_p(q)")
      .def(
          "transport",
          [](const PyManifold& s, const py::object& p, const py::object& q, const py::object& v) {
            return on_user_points([&] {
              return point_to_numpy(s.M->transport(point_from_numpy(p, *s.M, "p"), point_from_numpy(q, *s.M, "q"),
                                                   point_from_numpy(v, *s.M, "v")));
            });
          },
          py::arg("p"), py::arg("q"), py::arg("v"), "parallel transport of v in T_p to T_q along the geodesic")
      .def(
          "project_tangent",
          [](const PyManifold& s, const py::object& p, const py::object& x) {
            return on_user_points([&] {
              return point_to_numpy(
                  s.M->project_tangent(point_from_numpy(p, *s.M, "p"), point_from_numpy(x, *s.M, "x")));
            });
          },
          py::arg("p"), py::arg("x"))
      .def(
          "project_point",
          [](const PyManifold& s, const py::object& x) {
            return on_user_points([&] { return point_to_numpy(s.M->project_point(point_from_numpy(x, *s.M, "x"))); });
          },
          py::arg("x"), "the nearest point of the manifold")
      .def(
          "geodesic",
          [](const PyManifold& s, const py::object& p, const py::object& q, const py::object& t) -> py::object {
            return on_user_points([&]() -> py::object {
              const Mat P = point_from_numpy(p, *s.M, "p"), Q = point_from_numpy(q, *s.M, "q");
              const Times T = times_from_python(t);
              if (T.scalar) return point_to_numpy(s.M->geodesic(P, Q, T.data()[0]));
              py::array_t<double> out = output_for(T, point_shape(*s.M));
              double* o = out.mutable_data();
              const std::size_t size = static_cast<std::size_t>(P.size());
              for (std::size_t k = 0; k < T.size; ++k) {
                const Mat g = s.M->geodesic(P, Q, T.data()[k]);
                std::copy(g.data(), g.data() + size, o + k * size);
              }
              column_blocks_to_row_major(o, T.size, s.M->rows(), s.M->cols());
              return std::move(out);
            });
          },
          py::arg("p"), py::arg("q"), py::arg("t"), "the geodesic from p (t = 0) to q (t = 1), at t (scalar or array)")
      .def(
          "check_point",
          [](const PyManifold& s, const py::object& p, double tol) {
            return s.M->check_point(point_from_numpy(p, *s.M, "p"), tol);
          },
          py::arg("p"), py::arg("tol") = riembez::io::kPointTol,
          "'' if p is a point of the manifold to tol, else the reason")
      .def(
          "random_point",
          [](const PyManifold& s, std::uint64_t seed, const py::object& size) -> py::object {
            riembez::Rng rng(seed);
            if (size.is_none()) return point_to_numpy(s.M->random_point(rng));
            const py::ssize_t count = size.cast<py::ssize_t>();
            if (count < 0) throw py::value_error("size: must be >= 0");
            std::vector<py::ssize_t> shape{count};
            for (auto d : point_shape(*s.M)) shape.push_back(d);
            py::array_t<double> out(shape);
            double* o = out.mutable_data();
            const std::size_t P = static_cast<std::size_t>(s.M->rows()) * static_cast<std::size_t>(s.M->cols());
            for (py::ssize_t k = 0; k < count; ++k) {
              const Mat x = s.M->random_point(rng);
              std::copy(x.data(), x.data() + P, o + static_cast<std::size_t>(k) * P);
            }
            column_blocks_to_row_major(o, static_cast<std::size_t>(count), s.M->rows(), s.M->cols());
            return std::move(out);
          },
          py::arg("seed"), py::arg("size") = py::none(),
          "a random point (Haar on SO(n), uniform on S^d and Gr); size=K: K points from one seeded stream")
      .def(
          "random_tangent",
          [](const PyManifold& s, const py::object& p, std::uint64_t seed) {
            riembez::Rng rng(seed);
            return on_user_points(
                [&] { return point_to_numpy(s.M->random_unit_tangent(point_from_numpy(p, *s.M, "p"), rng)); });
          },
          py::arg("p"), py::arg("seed"), "a random unit tangent vector at p")
      .def(
          "__reduce__",
          [](const py::object& self) {
            return py::make_tuple(py::type::handle_of(self),
                                  py::make_tuple(self.cast<const PyManifold&>().M->name()));
          },
          "pickled as its spec")
      .def("__eq__", [](const PyManifold& a, const PyManifold& b) { return a.M->name() == b.M->name(); })
      .def("__hash__", [](const PyManifold& s) { return py::hash(py::str(s.M->name())); })
      .def("__repr__", [](const PyManifold& s) { return "riembez.Manifold('" + s.M->name() + "')"; });

  py::class_<PyCurve>(m, "Curve",
                      "An interpolating curve (riembez.interpolate). Call it: curve(t, order=0, side='right', "
                      "extrapolate='error').\n\n"
                      "Pickling stores the problem (points, times, ends, options) and the method, not the curve's "
                      "pieces: unpickling runs the construction again (deterministic for one riembez build on one "
                      "machine, so the curve evaluates to the same doubles) and checks the rebuilt curve bit for "
                      "bit against a fingerprint stored with it, its values and velocities at every breakpoint "
                      "and segment midpoint; a mismatch (another riembez, or Ceres with num_threads > 1) raises "
                      "pickle.UnpicklingError. construct_s is the original construction's.")
      // __reduce__ rather than py::pickle's __getstate__/__setstate__: those
      // make pickle's protocols 0 and 1 construct the pybind11 base type,
      // which aborts the interpreter.
      .def(
          "__reduce__",
          [](const PyCurve& c) {
            // A function of the package, pickled by name (a pybind11
            // function itself cannot be: its self is a capsule).
            return py::make_tuple(py::module_::import("riembez").attr("_curve_from_state"),
                                  py::make_tuple(curve_state(c)));
          },
          "(riembez._curve_from_state, (state,)): the state is the problem, the method and a fingerprint")
      .def("__call__", &evaluate, py::arg("t"), py::arg("order") = 0, py::arg("side") = "right",
           py::arg("extrapolate") = "error", py::arg("out") = py::none(),
           "Values at t (scalar or array); order 1 adds the velocities, order 2 the covariant accelerations, "
           "as a tuple. side picks the one-sided limit at a knot; extrapolate ('error', 'clamp', 'geodesic') "
           "what happens outside [t_begin, t_end]; out: arrays to write into (float64, C-contiguous, the "
           "output's shape; a tuple of order + 1 for order >= 1), returned instead of new ones.")
      .def(
          "angular_rate",
          [](PyCurve& c, const py::handle& t, const std::string& side, const std::string& extrapolate) {
            return angular(c, t, 1, side, extrapolate);
          },
          py::arg("t"), py::arg("side") = "right", py::arg("extrapolate") = "error",
          "SO(3): the body angular rate w (R^T R' = hat(w)), scipy's RotationSpline(t, 1)")
      .def(
          "angular_acceleration",
          [](PyCurve& c, const py::handle& t, const std::string& side, const std::string& extrapolate) {
            return angular(c, t, 2, side, extrapolate);
          },
          py::arg("t"), py::arg("side") = "right", py::arg("extrapolate") = "error",
          "SO(3): the body angular acceleration w', scipy's RotationSpline(t, 2)")
      .def(
          "metrics",
          [](PyCurve& c) {
            std::map<std::string, double> out;
            {
              py::gil_scoped_release release;
              out = riembez::io::solution_metrics(*c.solution, c.problem);
            }
            return out;
          },
          "The metrics the CLI's --json reports (interp_err_max, c1_defect_max, c2_defect_max, msa, ...)")
      .def_property_readonly("t_begin", [](const PyCurve& c) { return c.solution->curve->t_begin(); })
      .def_property_readonly("t_end", [](const PyCurve& c) { return c.solution->curve->t_end(); })
      .def_property_readonly("breakpoints",
                             [](const PyCurve& c) {
                               const std::vector<double> b = c.solution->curve->breakpoints();
                               py::array_t<double> a(static_cast<py::ssize_t>(b.size()));
                               std::copy(b.begin(), b.end(), a.mutable_data());
                               return a;
                             })
      .def_property_readonly(
          "times",
          [](const PyCurve& c) {
            const std::vector<double> b = c.problem.knot_times();
            py::array_t<double> a(static_cast<py::ssize_t>(b.size()));
            std::copy(b.begin(), b.end(), a.mutable_data());
            return a;
          },
          "the data's times t_0..t_N")
      .def_property_readonly(
          "points",
          [](const PyCurve& c) {
            py::list l;
            for (const Mat& p : c.problem.points) l.append(point_to_numpy(p));
            return l;
          },
          "the data points R_0..R_N, as given")
      .def_property_readonly(
          "control_points",
          [](const PyCurve& c) {
            py::list l;
            for (const auto& [label, mat] : c.solution->control_points)
              l.append(py::make_tuple(label, point_to_numpy(mat)));
            return l;
          },
          "the method's control points, [(label, point)] in order")
      .def_property_readonly(
          "moved_points",
          [](const PyCurve& c) {
            py::list l;
            for (const riembez::MovedPoint& mp : c.solution->moved_points) {
              py::dict d;
              d["index"] = mp.index;
              d["original"] = point_to_numpy(mp.original);
              d["moved"] = point_to_numpy(mp.moved);
              l.append(d);
            }
            return l;
          },
          "data points the curve does not pass through: [{index, original, moved}]")
      .def_property_readonly(
          "status", [](const PyCurve& c) { return c.solution->status; },
          "'ok', or 'not_converged' (an iterative method stopped short of its tolerance)")
      .def_property_readonly("notes", [](const PyCurve& c) { return c.solution->notes; })
      .def_property_readonly("method", [](const PyCurve& c) { return c.method; })
      .def_property_readonly("manifold", [](const PyCurve& c) { return c.problem.manifold->name(); })
      .def_property_readonly("construct_s", [](const PyCurve& c) { return c.solution->construct_s; })
      .def_property_readonly(
          "extra", [](const PyCurve& c) { return c.solution->extra; },
          "method-reported quantities by name (e.g. iterations)")
      .def_property_readonly(
          "trace",
          [](const PyCurve& c) {
            py::list l;
            for (const riembez::IterationRecord& r : c.solution->trace) {
              py::dict d;
              d["iteration"] = r.iteration;
              d["cost"] = r.cost;
              d["gradient_norm"] = r.gradient_norm;
              d["step_norm"] = r.step_norm;
              d["elapsed_s"] = r.elapsed_s;
              l.append(d);
            }
            return l;
          },
          "the iterations of an iterative method")
      .def("__repr__", [](const PyCurve& c) {
        return "<riembez.Curve " + c.method + " on " + c.problem.manifold->name() +
               ", N = " + std::to_string(c.problem.N()) + ", t in [" +
               riembez::io::format_double(c.solution->curve->t_begin()) + ", " +
               riembez::io::format_double(c.solution->curve->t_end()) + "], status " + c.solution->status + ">";
      });

  m.def("_curve_from_state", &curve_from_state, py::arg("state"),
        "A riembez.Curve rebuilt from the state of its __reduce__ (what unpickling calls)");

  m.def("_interpolate", &interpolate, py::arg("points"), py::arg("manifold"), py::arg("times"), py::arg("t0"),
        py::arg("dt"), py::arg("method"), py::arg("options"), py::arg("ends"), py::arg("end_velocities"),
        py::arg("max_step_ratio"));

  m.def(
      "methods",
      [] {
        py::dict out;
        const riembez::MethodRegistry& registry = riembez::MethodRegistry::builtin();
        for (const std::string& name : registry.names()) out[py::str(name)] = method_info(registry.get(name));
        return out;
      },
      "Every method: {name: {description, spaces, nonuniform_times, min_N, options}}, as `riembez methods`");

  m.def(
      "_run_config",
      [](const std::string& config, const std::string& out, int jobs, const std::string& shard, bool resume, bool smoke,
         bool overwrite, bool quiet, double max_cells) {
        riembez::experiments::SweepArgs a;
        a.config = config;
        a.out = out;
        a.jobs = jobs;
        a.shard = shard;
        a.resume = resume;
        a.smoke = smoke;
        a.overwrite = overwrite;
        a.quiet = quiet;
        a.max_cells = max_cells;
        // Ctrl-C stops the sweep (RunOptions::interrupted): the finished
        // cells stay, and resume=True finishes the run.
        SignalWatch signals;
        if (signals.active()) a.interrupted = [&signals] { return signals.poll(); };
        std::string out_dir;
        try {
          py::gil_scoped_release release;
          out_dir = riembez::experiments::run_sweep_from_args(a).out_dir;
        } catch (...) {
          signals.raise_if_caught();
          throw;
        }
        signals.raise_if_caught();
        return out_dir;
      },
      py::arg("config"), py::arg("out"), py::arg("jobs"), py::arg("shard"), py::arg("resume"), py::arg("smoke"),
      py::arg("overwrite"), py::arg("quiet"), py::arg("max_cells"));

  m.def("_time_batch", &time_batch, py::arg("curve"), py::arg("t"), py::arg("order") = 0, py::arg("calls") = 1,
        py::arg("repeats") = 5, py::arg("api") = "jet_batch", py::arg("extrapolate") = "error");
}
