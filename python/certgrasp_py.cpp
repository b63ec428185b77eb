// The extension certgrasp._certgrasp of the Python package `certgrasp`: thin pybind11 bindings over the
// C++ library (python/README.md; python/certgrasp/__init__.py re-exports every name).
//
// No logic of its own: arguments are converted to the library's types, the library computes, and
// results are converted back (numpy arrays for point and index data, fractions.Fraction for every
// exact rational, float for doubles). Numbers given as str are parsed exactly by the library
// ("0.3" is 3/10, "1/3" is 1/3); int and fractions.Fraction are exact; a Python float is the
// double it is, exactly (0.5 is 1/2, 0.3 is 5404319552844595/18014398509481984).
// Library errors become Python exceptions (certgrasp.InputError is a ValueError, FileError an
// OSError and a ValueError, GeometryError / HullError / InternalError RuntimeErrors), with the
// library's message. The GIL is released while the library computes.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <climits>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <thread>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "certgrasp/arithmetic.hpp"
#include "certgrasp/quality/closure.hpp"
#include "certgrasp/contact/contact_model.hpp"
#include "certgrasp/contact/primitive_wrenches.hpp"
#include "certgrasp/quality/cross_check.hpp"
#include "certgrasp/quality/quality_batch.hpp"
#include "certgrasp/mesh/nearest_point.hpp"
#include "certgrasp/errors.hpp"
#include "certgrasp/grasp_object.hpp"
#include "certgrasp/hull/convex_hull.hpp"
#include "certgrasp/quality/task_wrench_space.hpp"
#include "certgrasp/icr/independent_contact_regions.hpp"
#include "certgrasp/io/atomic_file.hpp"
#include "certgrasp/io/output_path.hpp"
#include "certgrasp/io/wrench_file.hpp"
#include "certgrasp/mesh/mesh.hpp"
#include "certgrasp/mesh/mesh_io.hpp"
#include "certgrasp/mesh/point_cloud.hpp"
#include "certgrasp/report/json.hpp"
#include "certgrasp/report/region_ply.hpp"
#include "certgrasp/report/result_file.hpp"
#include "certgrasp/run_control.hpp"
#include "certgrasp/quality/grasp_quality.hpp"
#include "certgrasp/synthesis/grasp_search.hpp"
#include "certgrasp/wrench.hpp"

#ifndef CERTGRASP_VERSION_STRING
#define CERTGRASP_VERSION_STRING "unknown"
#endif

namespace py = pybind11;
namespace cg = certgrasp;
using cg::Exact;
using cg::Float;

namespace pybind11::detail {

/// Exact rationals are fractions.Fraction in Python. Accepted on input: int, any
/// numbers.Rational (Fraction) and a str of a rational ("1/3", "0.3"), each exactly; a malformed
/// str raises certgrasp.InputError.
template <>
struct type_caster<Exact> {
  PYBIND11_TYPE_CASTER(Exact, const_name("fractions.Fraction"));

  bool load(handle src, bool) {
    if (!src || PyBool_Check(src.ptr())) return false;
    if (py::isinstance<py::str>(src)) {
      value = cg::parse_rational(src.cast<std::string>(), "number");
      return true;
    }
    if (PyLong_Check(src.ptr())) {
      value = cg::parse_rational(py::str(src).cast<std::string>(), "number");
      return true;
    }
    if (py::isinstance(src, py::module_::import("numbers").attr("Rational"))) {
      value = cg::parse_rational(py::str(src.attr("numerator")).cast<std::string>() + "/" +
                                     py::str(src.attr("denominator")).cast<std::string>(),
                                 "number");
      return true;
    }
    return false;
  }

  static handle cast(const Exact& q, return_value_policy, handle) {
    return py::module_::import("fractions").attr("Fraction")(cg::to_string(q)).release();
  }
};

}  // namespace pybind11::detail

namespace {

// ---------------------------------------------------------------------------------------------
// Conversions

/// Runs f() with the GIL released (the library never touches Python objects).
template <class F>
auto without_gil(F&& f) {
  py::gil_scoped_release release;
  return f();
}

/// A Python callable(stage, done, total) as the library's progress callback (None: none); the
/// library calls it on its threads, one call at a time, and the call takes the GIL.
cg::ProgressCallback progress_callback(const py::object& progress) {
  if (progress.is_none()) return {};
  return [&progress](std::string_view stage, std::size_t done, std::size_t total) {
    py::gil_scoped_acquire gil;
    progress(py::str(stage.data(), stage.size()), done, total);
  };
}

/// Runs f(control) on a worker thread with the GIL released, `progress` as its progress callback,
/// so that Ctrl-C stops it: the calling thread wakes every 50 ms, runs Python's signal handlers
/// (PyErr_CheckSignals, with the GIL) and, when one raises (KeyboardInterrupt), requests the stop
/// on control's token, waits for the worker to end (the library polls the token; Cancelled) and
/// raises the handler's exception. Otherwise returns f's result or rethrows its exception.
template <class F>
auto interruptible(F&& f, const py::object& progress = py::none()) {
  using Result = decltype(f(std::declval<const cg::RunControl&>()));
  cg::RunControl control;
  control.token = cg::CancellationToken();
  control.progress = progress_callback(progress);
  std::optional<Result> result;
  std::exception_ptr error;
  bool interrupted = false;
  {
    py::gil_scoped_release release;
    std::mutex mutex;
    std::condition_variable finished;
    bool done = false;
    std::thread worker([&] {
      try {
        result.emplace(f(static_cast<const cg::RunControl&>(control)));
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard lock(mutex);
      done = true;
      finished.notify_one();
    });
    std::unique_lock lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      if (interrupted) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        interrupted = PyErr_CheckSignals() != 0;  // the handler's exception stays set
      }
      if (interrupted) control.token->request_stop();
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (interrupted) throw py::error_already_set();
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

py::object fraction(const Exact& q) { return py::cast(q); }
py::object number(const Exact& q) { return py::cast(q); }
py::object number(double x) { return py::float_(x); }
py::object optional_fraction(const std::optional<Exact>& q) { return py::cast(q); }

py::tuple fraction_vec3(const cg::Vec3<Exact>& v) {
  return py::make_tuple(fraction(v[0]), fraction(v[1]), fraction(v[2]));
}

/// A Python number as an exact rational: str parsed exactly, int and numbers.Rational exactly,
/// a float (or numpy floating) as the exact value of the double.
Exact to_exact(py::handle h, const std::string& field) {
  if (py::isinstance<py::str>(h)) return cg::parse_rational(h.cast<std::string>(), field);
  if (PyBool_Check(h.ptr())) throw py::type_error(field + ": expected a number, got a bool");
  if (PyIndex_Check(h.ptr()))
    return cg::parse_rational(py::str(py::int_(py::reinterpret_borrow<py::object>(h))).cast<std::string>(),
                              field);
  const py::module_ numbers = py::module_::import("numbers");
  if (py::isinstance(h, numbers.attr("Rational"))) {
    const std::string num = py::str(h.attr("numerator")).cast<std::string>();
    const std::string den = py::str(h.attr("denominator")).cast<std::string>();
    return cg::parse_rational(num + "/" + den, field);
  }
  if (PyFloat_Check(h.ptr()) || py::isinstance(h, numbers.attr("Real")))
    return cg::exact_from_double(py::float_(py::reinterpret_borrow<py::object>(h)).cast<double>(), field);
  throw py::type_error(field + ": expected a number (int, fractions.Fraction, float or a string such as "
                       "'1/2' or '0.3'), got " + py::str(py::type::of(h)).cast<std::string>());
}

std::optional<Exact> optional_exact(py::handle h, const std::string& field) {
  if (h.is_none()) return std::nullopt;
  return to_exact(h, field);
}

cg::Vec3<Exact> to_exact_vec3(py::handle h, const std::string& field) {
  if (py::isinstance<py::str>(h) || !py::isinstance<py::sequence>(h))
    throw cg::InputError(field, "", "expected three numbers x, y, z");
  const auto seq = py::reinterpret_borrow<py::sequence>(h);
  if (seq.size() != 3) throw cg::InputError(field, "", "expected three numbers x, y, z");
  return {to_exact(seq[0], field), to_exact(seq[1], field), to_exact(seq[2], field)};
}

/// An n x 3 float64 array (copied).
py::array_t<double> vec3_array(const std::vector<cg::Vec3<double>>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t(3)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) m(i, k) = v[i][k];
  return a;
}

py::array_t<std::int64_t> index_array(const std::vector<int>& v) {
  py::array_t<std::int64_t> a(static_cast<py::ssize_t>(v.size()));
  auto m = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < v.size(); ++i) m(i) = v[i];
  return a;
}

py::list index_arrays(const std::vector<std::vector<int>>& regions) {
  py::list out;
  for (const auto& r : regions) out.append(index_array(r));
  return out;
}

/// An n x 3 array of doubles from any array-like (numpy array, list of lists).
std::vector<cg::Vec3<double>> to_vec3_list(py::handle h, const std::string& field) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  if (!a || a.ndim() != 2 || a.shape(1) != 3)
    throw cg::InputError(field, "", "expected an n x 3 array of numbers (float64)");
  auto r = a.unchecked<2>();
  std::vector<cg::Vec3<double>> out(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) out[i] = {r(i, 0), r(i, 1), r(i, 2)};
  return out;
}

cg::Mesh mesh_from_arrays(py::handle vertices, py::handle faces) {
  cg::Mesh mesh;
  mesh.vertices = to_vec3_list(vertices, "vertices");
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    for (double x : mesh.vertices[i])
      if (!std::isfinite(x))
        throw cg::InputError("vertices", cg::format_double(x),
                             "vertex " + std::to_string(i) + " has a non-finite coordinate");
  py::array f = py::array::ensure(faces);
  if (!f || f.ndim() != 2 || f.shape(1) != 3 || (f.size() > 0 && f.dtype().kind() != 'i' && f.dtype().kind() != 'u'))
    throw cg::InputError("faces", "", "expected an n x 3 array of integer vertex indices");
  auto fi = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(f);
  auto r = fi.unchecked<2>();
  const long long n = static_cast<long long>(mesh.vertices.size());
  mesh.faces.resize(static_cast<std::size_t>(fi.shape(0)));
  for (py::ssize_t i = 0; i < fi.shape(0); ++i)
    for (int k = 0; k < 3; ++k) {
      const long long v = r(i, k);
      if (v < 0 || v >= n)
        throw cg::InputError("faces", std::to_string(v),
                             "face " + std::to_string(i) + " has a vertex index out of range [0, " +
                                 std::to_string(n) + ")");
      mesh.faces[i][k] = static_cast<int>(v);
    }
  return mesh;
}

cg::ObjectOptions object_options(const std::string& points, py::handle center, py::handle rho) {
  cg::ObjectOptions o;
  o.points = cg::parse_point_kind(points);
  if (!center.is_none()) o.center = to_exact_vec3(center, "center");
  if (py::isinstance<py::str>(rho) && rho.cast<std::string>() == "auto") {
    o.rho_auto = true;
  } else {
    o.rho = to_exact(rho, "rho");
  }
  return o;
}

using ObjectPtr = std::shared_ptr<cg::GraspObject>;

ObjectPtr make_object(cg::Mesh mesh, const cg::ObjectOptions& o) {
  return without_gil([&] { return std::make_shared<cg::GraspObject>(cg::GraspObject::from_mesh(std::move(mesh), o)); });
}

ObjectPtr make_cloud_object(const cg::PointCloud& cloud, int neighbours, const std::string& normals,
                            py::handle center, py::handle rho) {
  cg::CloudOptions co;
  co.neighbours = neighbours;
  co.given = cg::parse_cloud_normals(normals);
  const cg::ObjectOptions o = object_options("faces", center, rho);  // points is ignored for clouds
  return without_gil([&] { return std::make_shared<cg::GraspObject>(cg::GraspObject::from_cloud(cloud, co, o)); });
}

cg::Linearisation linearisation(const std::string& s) { return cg::parse_linearisation(s); }

// ---------------------------------------------------------------------------------------------
// Wrench sets

/// A wrench set in exact or float arithmetic (k x 6), grouped by contact.
struct Wrenches {
  cg::Arithmetic arith = cg::Arithmetic::filtered;
  cg::WrenchSet<Exact> exact;     // arith == exact
  cg::WrenchSet<Float> floating;  // arith == floating
  std::optional<Exact> mu_effective;

  std::size_t size() const { return cg::is_certified(arith) ? exact.size() : floating.size(); }
  const std::vector<int>& contact_of() const {
    return cg::is_certified(arith) ? exact.contact_of : floating.contact_of;
  }
  int num_contacts() const { return cg::is_certified(arith) ? exact.num_contacts : floating.num_contacts; }
  cg::WrenchSet<Exact> as_exact() const {
    if (cg::is_certified(arith)) return exact;
    cg::WrenchSet<Exact> out;
    for (std::size_t k = 0; k < floating.size(); ++k) {
      cg::Wrench<Exact> w;
      for (int i = 0; i < 6; ++i) w[i] = cg::exact_from_double(floating.wrenches[k][i], "wrenches");
      out.add(w, floating.contact_of[k]);
    }
    return out;
  }
};

/// Wrenches from a Wrenches object, a k x 6 numeric array (each double exactly), or a list of
/// rows of numbers (str, int, Fraction, float as in to_exact).
cg::WrenchSet<Exact> to_exact_wrenches(py::handle h, py::handle contact_of = py::none()) {
  if (py::isinstance<Wrenches>(h)) return h.cast<const Wrenches&>().as_exact();
  std::vector<int> contacts;
  if (!contact_of.is_none()) {
    if (py::isinstance<py::str>(contact_of) || !py::isinstance<py::sequence>(contact_of))
      throw cg::InputError("contact_of", "", "expected one contact index per wrench");
    for (py::handle c : py::reinterpret_borrow<py::sequence>(contact_of)) {
      if (PyBool_Check(c.ptr()) || !PyIndex_Check(c.ptr()))
        throw cg::InputError("contact_of", py::str(c).cast<std::string>(), "contact indices are integers");
      const py::int_ i(py::reinterpret_borrow<py::object>(c));
      int overflow = 0;
      const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
      if (overflow != 0 || v < INT_MIN || v > INT_MAX)
        throw cg::InputError("contact_of", py::str(c).cast<std::string>(), "contact index out of range");
      contacts.push_back(static_cast<int>(v));
    }
  }
  cg::WrenchSet<Exact> out;
  auto add = [&](const cg::Wrench<Exact>& w) {
    const std::size_t k = out.size();
    if (!contacts.empty() && k >= contacts.size())
      throw cg::InputError("contact_of", "", "has fewer entries than there are wrenches");
    const int c = contacts.empty() ? 0 : contacts[k];
    if (c < 0) throw cg::InputError("contact_of", std::to_string(c), "contact indices must be >= 0");
    out.add(w, c);
  };
  const bool numeric_array =
      py::isinstance<py::array>(h) && std::string("fiub").find(py::array::ensure(h).dtype().kind()) != std::string::npos;
  if (numeric_array) {
    auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
    if (!a || a.ndim() != 2 || a.shape(1) != 6)
      throw cg::InputError("wrenches", "", "expected a k x 6 array");
    auto r = a.unchecked<2>();
    for (py::ssize_t k = 0; k < a.shape(0); ++k) {
      cg::Wrench<Exact> w;
      for (int i = 0; i < 6; ++i) w[i] = cg::exact_from_double(r(k, i), "wrenches");
      add(w);
    }
  } else {
    if (py::isinstance<py::str>(h) || !py::isinstance<py::sequence>(h))
      throw cg::InputError("wrenches", "", "expected a k x 6 array or a list of rows of six numbers");
    for (py::handle row : py::reinterpret_borrow<py::sequence>(h)) {
      if (py::isinstance<py::str>(row) || !py::isinstance<py::sequence>(row))
        throw cg::InputError("wrenches", "", "each wrench must be a row of six numbers");
      const auto seq = py::reinterpret_borrow<py::sequence>(row);
      if (seq.size() != 6)
        throw cg::InputError("wrenches", std::to_string(seq.size()) + " numbers", "each wrench must have six numbers");
      cg::Wrench<Exact> w;
      for (int i = 0; i < 6; ++i) w[i] = to_exact(seq[i], "wrenches");
      add(w);
    }
  }
  if (!contacts.empty() && contacts.size() != out.size())
    throw cg::InputError("contact_of", "", "must have one entry per wrench");
  return out;
}

py::array_t<double> wrench_array(const Wrenches& w) {
  const std::size_t n = w.size();
  py::array_t<double> a({static_cast<py::ssize_t>(n), py::ssize_t(6)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < n; ++k)
    for (int i = 0; i < 6; ++i)
      m(k, i) = cg::is_certified(w.arith) ? cg::to_double(w.exact.wrenches[k][i]) : w.floating.wrenches[k][i];
  return a;
}

// ---------------------------------------------------------------------------------------------
// Results

/// The Python Quality: holds the library's result it came from (a grasp's GraspQuality, a wrench
/// set's WrenchSetQuality, or the closure of a start grasp, a cross check or a synthesized grasp)
/// and reads every attribute from it.
class Quality {
 public:
  /// A bare closure with what it does not hold itself: its number of wrenches and (synthesized
  /// grasps) the generator's effective friction.
  template <class T>
  struct Closure {
    cg::ClosureResult<T> result;
    std::size_t wrenches = 0;
    cg::Arithmetic arithmetic = cg::Arithmetic::floating;  ///< the mode that computed it
    std::optional<Exact> mu_effective;
  };
  /// A grasp's quality with whether it was computed under uncertainty (the settings' flag).
  struct Grasp {
    cg::GraspQuality result;
    bool uncertain = false;
  };
  using Source = std::variant<Grasp, cg::WrenchSetQuality, Closure<Exact>, Closure<Float>>;

  explicit Quality(Source source) : source_(std::move(source)) {}

  /// Calls f on the closure result this quality reports (a grasp's: its inner side, else outer).
  template <class F>
  auto with_closure(F&& f) const {
    return std::visit(
        [&](const auto& s) {
          using S = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<S, Grasp>) {
            const cg::QualitySide& m = main_side(s.result);
            return cg::is_certified(s.result.arithmetic) ? f(m.exact) : f(m.floating);
          } else if constexpr (std::is_same_v<S, cg::WrenchSetQuality>) {
            return cg::is_certified(s.arithmetic) ? f(s.exact) : f(s.floating);
          } else {
            return f(s.result);
          }
        },
        source_);
  }

  std::string arithmetic() const {
    if (const auto* g = std::get_if<Grasp>(&source_)) return cg::to_string(g->result.arithmetic);
    if (const auto* w = std::get_if<cg::WrenchSetQuality>(&source_)) return cg::to_string(w->arithmetic);
    if (const auto* c = std::get_if<Closure<Exact>>(&source_)) return cg::to_string(c->arithmetic);
    return "float";
  }
  std::string status() const { return with_closure([](const auto& r) { return cg::to_string(r.status); }); }
  /// True only when proven: a grasp follows the CLI's force_closure field (the library's report
  /// rule), a wrench set or a bare closure its own interior status.
  /// The CLI's three-valued force_closure: True (proven), False (proven not), None (neither:
  /// an inner hull without the origin inside, an outer hull with it).
  py::object force_closure() const {
    if (const auto* g = std::get_if<Grasp>(&source_)) {
      const cg::GraspQuality& q = g->result;
      if (q.linearisation == cg::QualityLinearisation::sandwich) {
        if (q.certifies == cg::Certifies::force_closure) return py::bool_(true);
        if (q.certifies == cg::Certifies::not_force_closure) return py::bool_(false);
        return py::none();
      }
      const auto lin = q.inner ? cg::Linearisation::inner : cg::Linearisation::outer;
      const cg::report::Json j = cg::report::force_closure_json(main_side(q).status(), lin);
      return j.is_null() ? py::object(py::none()) : py::object(py::bool_(j.get<bool>()));
    }
    return py::bool_(with_closure([](const auto& r) { return r.force_closure(); }));
  }
  /// True only when force closure is proven (what `if quality:` asks).
  bool proven_force_closure() const {
    const py::object f = force_closure();
    return !f.is_none() && f.cast<bool>();
  }
  int rank() const { return with_closure([](const auto& r) { return r.rank; }); }
  double quality() const { return with_closure([](const auto& r) { return r.quality; }); }
  py::object quality_squared() const { return with_closure([](const auto& r) { return number(r.quality_squared); }); }
  int closest_facet() const { return with_closure([](const auto& r) { return r.closest_facet; }); }
  py::object closest_plane() const {
    return with_closure([](const auto& r) -> py::object {
      if (!r.force_closure()) return py::none();
      py::tuple normal(6);
      for (int i = 0; i < 6; ++i) normal[i] = number(r.closest_plane.normal[i]);
      return py::make_tuple(normal, number(r.closest_plane.offset));
    });
  }
  std::size_t facets() const { return with_closure([](const auto& r) { return r.num_facets; }); }
  std::size_t wrenches() const {
    if (const auto* g = std::get_if<Grasp>(&source_)) {
      const cg::QualitySide& m = main_side(g->result);
      return cg::is_certified(g->result.arithmetic) ? m.exact_wrenches.size() : m.float_wrenches.size();
    }
    if (const auto* w = std::get_if<cg::WrenchSetQuality>(&source_)) return w->wrenches;
    return std::visit([](const auto& s) -> std::size_t {
      if constexpr (requires { s.mu_effective; }) return s.wrenches; else return 0;
    }, source_);
  }
  py::object mu_effective() const {
    if (const auto* g = std::get_if<Grasp>(&source_)) {
      const cg::QualitySide& m = main_side(g->result);
      return fraction(cg::is_certified(g->result.arithmetic) ? m.generator.mu_effective : m.model.mu());
    }
    return std::visit([](const auto& s) -> py::object {
      if constexpr (requires { s.mu_effective; }) return optional_fraction(s.mu_effective); else return py::none();
    }, source_);
  }
  std::string certifies() const {
    if (const auto* g = std::get_if<Grasp>(&source_)) return cg::to_string(g->result.certifies);
    if (const auto* w = std::get_if<cg::WrenchSetQuality>(&source_)) return cg::to_string(w->certifies);
    return cg::to_string(cg::Certifies::nothing);
  }
  std::string linearisation() const {
    const auto* g = std::get_if<Grasp>(&source_);
    return g ? cg::to_string(g->result.linearisation) : "";
  }
  /// The sandwich bracket (None unless linearisation is sandwich): Q_inner, Q_outer and their squares.
  py::object quality_lower() const { return sandwich([](const cg::GraspQuality& q) { return number(q.quality_lower); }); }
  py::object quality_upper() const { return sandwich([](const cg::GraspQuality& q) { return number(q.quality_upper); }); }
  py::object quality_lower_squared() const {
    return sandwich([](const cg::GraspQuality& q) { return optional_fraction(q.quality_lower_squared); });
  }
  py::object quality_upper_squared() const {
    return sandwich([](const cg::GraspQuality& q) { return optional_fraction(q.quality_upper_squared); });
  }
  /// Under uncertainty: the certified minimal model's scale and whether its torsion was dropped.
  py::object force_scale() const {
    const auto* g = std::get_if<Grasp>(&source_);
    if (!g || !g->uncertain) return py::none();
    return fraction(main_side(g->result).model.force_scale());
  }
  bool torsion_dropped() const {
    const auto* g = std::get_if<Grasp>(&source_);
    return g && g->uncertain && main_side(g->result).model.torsion_dropped();
  }

 private:
  static const cg::QualitySide& main_side(const cg::GraspQuality& q) { return q.inner ? *q.inner : *q.outer; }
  template <class F>
  py::object sandwich(F&& f) const {
    const auto* g = std::get_if<Grasp>(&source_);
    if (!g || g->result.linearisation != cg::QualityLinearisation::sandwich) return py::none();
    return f(g->result);
  }

  Source source_;
};

template <class T>
Quality make_quality(const cg::ClosureResult<T>& r, std::size_t wrenches, cg::Arithmetic arithmetic,
                     std::optional<Exact> mu_effective = std::nullopt) {
  return Quality(Quality::Closure<T>{r, wrenches, arithmetic, std::move(mu_effective)});
}

Quality wrench_set_quality(const Wrenches& w, const py::object& progress = py::none()) {
  return Quality(interruptible(
      [&](const cg::RunControl& control) { return cg::wrench_set_quality(w.as_exact(), w.arith, control); },
      progress));
}

/// The library's grasp_quality as a Quality.
Quality grasp_quality_object(const cg::GraspObject& object, const std::vector<int>& contacts,
                             const cg::GraspQualitySettings& settings, const py::object& progress = py::none()) {
  return Quality(Quality::Grasp{
      interruptible([&](const cg::RunControl& control) { return cg::grasp_quality(object, contacts, settings, control); },
                    progress),
      settings.uncertainty.friction_changes()});
}

/// The settings of grasp_quality(_batch) from the Python arguments ('' linearisation: the model's).
cg::GraspQualitySettings quality_settings(const cg::ContactModel& model, const std::string& arith,
                                          const std::string& linearisation, const py::object& kappa,
                                          const py::object& normal_uncertainty) {
  cg::GraspQualitySettings settings{model,
                                    cg::parse_quality_linearisation(
                                        linearisation.empty() ? cg::to_string(model.linearisation()) : linearisation),
                                    {},
                                    cg::parse_arithmetic(arith)};
  settings.uncertainty.kappa = to_exact(kappa, "kappa");
  settings.uncertainty.theta_degrees = to_exact(normal_uncertainty, "normal_uncertainty");
  return settings;
}

/// An (n, 3) numeric array as exact rationals: floats read exactly as the doubles they hold,
/// integers exactly; anything else (objects, complex) is refused.
std::vector<cg::Vec3<Exact>> exact_rows3(const py::object& values, const std::string& field) {
  const py::array a = py::module_::import("numpy").attr("asarray")(values);
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw cg::InputError(field, std::to_string(a.ndim()) + " dimensions", "expected an (n, 3) array");
  const char kind = a.dtype().kind();
  std::vector<cg::Vec3<Exact>> out(static_cast<std::size_t>(a.shape(0)));
  if (kind == 'f') {
    const auto v = py::array_t<double, py::array::c_style | py::array::forcecast>(a).unchecked<2>();
    for (py::ssize_t r = 0; r < v.shape(0); ++r)
      for (int k = 0; k < 3; ++k) {
        if (!std::isfinite(v(r, k)))
          throw cg::InputError(field, std::to_string(v(r, k)), "row " + std::to_string(r) + ": not a finite number");
        out[static_cast<std::size_t>(r)][k] = Exact(v(r, k));
      }
  } else if (kind == 'i' || kind == 'u') {
    const auto v = py::array_t<long long, py::array::c_style | py::array::forcecast>(a).unchecked<2>();
    for (py::ssize_t r = 0; r < v.shape(0); ++r)
      for (int k = 0; k < 3; ++k) out[static_cast<std::size_t>(r)][k] = Exact(mpz_class(std::to_string(v(r, k))));
  } else {
    throw cg::InputError(field, std::string("dtype kind '") + kind + "'", "expected numbers (float or int)");
  }
  return out;
}

/// The rows of a batch call, handed to Python as numpy arrays.
struct QualityBatch {
  std::vector<cg::QualityRow> rows;
  cg::Arithmetic arith = cg::Arithmetic::filtered;
  bool exact_values = false;

  template <class T, class F>
  py::array_t<T> column(F&& f) const {
    py::array_t<T> out(static_cast<py::ssize_t>(rows.size()));
    auto v = out.template mutable_unchecked<1>();
    for (std::size_t i = 0; i < rows.size(); ++i) v(static_cast<py::ssize_t>(i)) = f(rows[i]);
    return out;
  }
  /// Status codes: the index in status_names, -1 for a row with an error.
  py::array_t<std::int8_t> status() const {
    return column<std::int8_t>([](const cg::QualityRow& r) {
      return r.decided() ? static_cast<std::int8_t>(r.status) : std::int8_t{-1};
    });
  }
  py::array_t<bool> force_closure() const {
    return column<bool>([](const cg::QualityRow& r) { return r.decided() && r.status == cg::ClosureStatus::interior; });
  }
  py::array_t<bool> by_intervals() const {
    return column<bool>([](const cg::QualityRow& r) { return r.by_intervals; });
  }
  py::array_t<std::int8_t> certifies() const {
    return column<std::int8_t>([](const cg::QualityRow& r) {
      return r.decided() ? static_cast<std::int8_t>(r.certifies) : static_cast<std::int8_t>(cg::Certifies::nothing);
    });
  }
  py::object quality_squared() const {
    if (!exact_values || !cg::is_certified(arith)) return py::none();
    py::list out;
    for (const auto& r : rows) out.append(r.quality_squared ? fraction(*r.quality_squared) : py::none());
    return out;
  }
  py::dict errors() const {
    py::dict out;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (!rows[i].decided()) out[py::int_(i)] = rows[i].error;
    return out;
  }
};

template <class E>
py::tuple enum_names() {
  py::list out;
  for (const auto& n : cg::EnumNames<E>::names) out.append(std::string(n.name));
  return py::tuple(out);
}

/// Rows of point indices from a 2D integer array (or anything numpy.asarray makes one of).
std::vector<std::vector<int>> grasp_rows(const py::object& contacts) {
  const py::array a = py::module_::import("numpy").attr("asarray")(contacts);
  if (a.ndim() != 2)
    throw cg::InputError("contacts", std::to_string(a.ndim()) + " dimensions",
                         "expected a (grasps, fingers) array of point indices");
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw cg::InputError("contacts", std::string("dtype kind '") + kind + "'",
                         "point indices must be integers (no rounding of floats is done)");
  const auto idx = py::array_t<long long, py::array::c_style | py::array::forcecast>(a).unchecked<2>();
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(idx.shape(0)));
  for (py::ssize_t r = 0; r < idx.shape(0); ++r)
    for (py::ssize_t c = 0; c < idx.shape(1); ++c) {
      const long long v = idx(r, c);
      if (v < INT_MIN || v > INT_MAX)
        throw cg::InputError("contacts", std::to_string(v), "row " + std::to_string(r) + ": index out of range");
      rows[static_cast<std::size_t>(r)].push_back(static_cast<int>(v));
    }
  return rows;
}

Wrenches grasp_wrench_set(const cg::GraspObject& object, const std::vector<int>& contacts,
                          const cg::ContactModel& model, cg::Arithmetic arith) {
  Wrenches w;
  w.arith = arith;
  without_gil([&] {
    if (cg::is_certified(arith)) {
      cg::GeneratorReport report;
      w.exact = cg::primitive_wrenches(object.contacts<Exact>(contacts), model, object.torque_frame<Exact>(), &report);
      w.mu_effective = report.mu_effective;
    } else {
      w.floating = cg::primitive_wrenches(object.contacts<Float>(contacts), model, object.torque_frame<Float>());
      w.mu_effective = model.mu();  // the float generator uses mu as given (as the CLI reports)
    }
    return 0;
  });
  return w;
}

/// The Python RegionSet: the library's RegionSet (either arithmetic) with the number of wrenches
/// of its start grasp, which the set does not hold.
struct RegionFamily {
  std::variant<cg::RegionSet<Exact>, cg::RegionSet<Float>> set;
  std::size_t start_wrenches = 0;
  cg::Arithmetic arithmetic = cg::Arithmetic::filtered;
  template <class F>
  auto visit(F&& f) const {
    return std::visit(std::forward<F>(f), set);
  }
};

template <class T>
py::object zones_object(const cg::SearchZones<T>& z) {
  py::list all;
  for (const auto& cz : z.contacts) {
    py::list facets;
    for (int k : cz.facets) {
      const auto& f = z.facets[k];
      py::list normal;
      for (int i = 0; i < 6; ++i) normal.append(number(f.normal[i]));
      py::dict d;
      d["index"] = k;
      d["normal"] = normal;
      d["offset"] = number(f.offset);
      if (z.rule == cg::InclusionRule::lp) d["lp_threshold"] = number(f.lp_threshold);
      facets.append(d);
    }
    py::dict c;
    c["facets"] = facets;
    c["primitive_zones"] = cz.primitive_zones;
    c["zone_primitive"] = cz.zone_primitive;
    c["threshold_squared"] = fraction(z.qr_squared);
    c["rule"] = cg::to_string(z.rule);
    all.append(c);
  }
  return all;
}

/// One counter of the region growing summed over the contacts of a family.
template <std::size_t cg::GrowthStats::*Counter>
std::size_t growth_total(const RegionFamily& f) {
  return f.visit([](const auto& r) {
    std::size_t n = 0;
    for (const auto& s : r.stats) n += s.*Counter;
    return n;
  });
}

/// The Python IcrResult: the library's IcrResult (either arithmetic) with the settings it does
/// not hold (threads, the start contacts and the start grasp's number of wrenches).
struct Icr {
  std::variant<cg::IcrResult<Exact>, cg::IcrResult<Float>> result;
  int threads = 0;
  std::vector<int> contacts;
  std::size_t start_wrenches = 0;
  cg::Arithmetic arithmetic = cg::Arithmetic::filtered;
  template <class F>
  auto visit(F&& f) const {
    return std::visit(std::forward<F>(f), result);
  }
  /// Q_s^2 (start) or Q_r^2: a Fraction in certified modes, a float in float mode (as the JSON).
  py::object squared(bool start) const {
    return visit([&](const auto& x) -> py::object {
      const Exact& q2 = start ? x.qs_squared : x.qr_squared;
      if (cg::is_certified(arithmetic)) return fraction(q2);
      return py::float_(cg::to_double(q2));
    });
  }
  template <class T>
  py::object family(const std::optional<cg::RegionSet<T>>& rs) const {
    if (!rs) return py::none();
    return py::cast(RegionFamily{*rs, start_wrenches, arithmetic});
  }
};

/// The Python CrossCheck: the library's CrossCheck with the number of wrenches it was run on.
struct CrossCheckResult {
  cg::CrossCheck check;
  std::size_t wrenches = 0;
};

/// The Python SynthesizedGrasp: the library's SynthesizedGrasp with the primitives per contact
/// of the model (for the number of wrenches of its exact Quality).
struct SynthGrasp {
  cg::SynthesizedGrasp grasp;
  int primitives_per_contact = 0;
  cg::Arithmetic arithmetic = cg::Arithmetic::filtered;
  /// The grasp's answer in the search's arithmetic (certified, or float).
  Quality quality() const {
    const std::size_t wrenches = grasp.contacts.size() * static_cast<std::size_t>(primitives_per_contact);
    return cg::is_certified(arithmetic) ? make_quality(grasp.exact, wrenches, arithmetic, grasp.mu_effective)
                                        : make_quality(grasp.floating, wrenches, arithmetic, grasp.mu_effective);
  }
  std::optional<Quality> exact() const {
    if (!cg::is_certified(arithmetic)) return std::nullopt;
    return quality();
  }
};

/// The Python SynthesisResult: the library's SynthesisResult with the settings it does not hold
/// (the arithmetic and the primitives per contact).
struct Synthesis {
  cg::SynthesisResult result;
  cg::Arithmetic arithmetic = cg::Arithmetic::filtered;
  int primitives_per_contact = 0;
};

// ---------------------------------------------------------------------------------------------
// Exceptions

PyObject* g_error = nullptr;
PyObject* g_input_error = nullptr;
PyObject* g_file_error = nullptr;
PyObject* g_geometry_error = nullptr;
PyObject* g_hull_error = nullptr;
PyObject* g_internal_error = nullptr;

PyObject* new_exception(py::module_& m, const char* name, std::initializer_list<PyObject*> bases, const char* doc) {
  py::tuple b(bases.size());
  std::size_t i = 0;
  for (PyObject* base : bases) b[i++] = py::reinterpret_borrow<py::object>(base);
  PyObject* e = PyErr_NewExceptionWithDoc((std::string("certgrasp.") + name).c_str(), doc, b.ptr(), nullptr);
  if (!e) throw py::error_already_set();
  m.add_object(name, py::handle(e));  // the module holds a reference; ours is kept for the process
  return e;
}

/// Raises `type(message)` with extra attributes.
void raise_python(PyObject* type, const std::string& message, std::initializer_list<std::pair<const char*, py::object>> attrs) {
  PyObject* msg = PyUnicode_DecodeUTF8(message.data(), static_cast<Py_ssize_t>(message.size()), "replace");
  if (!msg) return;
  PyObject* inst = PyObject_CallOneArg(type, msg);
  Py_DECREF(msg);
  if (!inst) return;
  for (const auto& [name, value] : attrs)
    if (PyObject_SetAttrString(inst, name, value.ptr()) != 0) PyErr_Clear();
  PyErr_SetObject(type, inst);
  Py_DECREF(inst);
}

void translate(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const cg::InputError& e) {
    raise_python(g_input_error, e.what(), {{"field", py::str(e.field())}, {"value", py::str(e.value())}});
  } catch (const cg::FileError& e) {
    raise_python(g_file_error, e.what(), {{"path", py::str(e.path())}, {"line", py::int_(e.line())}});
  } catch (const cg::GeometryError& e) {
    raise_python(g_geometry_error, e.what(), {});
  } catch (const cg::HullError& e) {
    raise_python(g_hull_error, e.what(), {});
  } catch (const cg::InternalError& e) {
    raise_python(g_internal_error, e.what(), {});
  } catch (const cg::Error& e) {
    raise_python(g_error, e.what(), {});
  }
}

std::string repr_fields(const char* name, const std::vector<std::pair<std::string, py::object>>& fields) {
  std::ostringstream s;
  s << name << "(";
  bool first = true;
  for (const auto& [k, v] : fields) {
    s << (first ? "" : ", ") << k << "=" << py::repr(v).cast<std::string>();
    first = false;
  }
  s << ")";
  return s.str();
}

}  // namespace

PYBIND11_MODULE(_certgrasp, m) {
  m.doc() =
      "certgrasp: certified force closure, Ferrari-Canny quality and independent contact regions in "
      "exact arithmetic (thin bindings over the C++ library; see python/README.md).\n\n"
      "Numbers: a str is parsed exactly ('0.3' is 3/10, '1/3' is 1/3); int and fractions.Fraction are "
      "exact; a float is the double it is, exactly. Exact results are fractions.Fraction.";
  m.attr("__version__") = CERTGRASP_VERSION_STRING;

  // Exceptions.
  g_error = new_exception(m, "Error", {PyExc_Exception}, "Base of the errors certgrasp raises on purpose.");
  g_input_error = new_exception(m, "InputError", {g_error, PyExc_ValueError},
                                "A value is malformed or out of range (attributes: field, value).");
  g_file_error = new_exception(m, "FileError", {g_error, PyExc_OSError, PyExc_ValueError},
                               "A file cannot be read or does not follow its format (attributes: path, line).");
  g_geometry_error = new_exception(m, "GeometryError", {g_error, PyExc_RuntimeError},
                                   "The geometry does not allow the computation (open mesh without a centre, "
                                   "starting grasp not force closure, ...).");
  g_hull_error = new_exception(m, "HullError", {g_error, PyExc_RuntimeError},
                               "A hull engine failed (float mode: qhull's message).");
  g_internal_error = new_exception(m, "InternalError", {g_error, PyExc_RuntimeError},
                                   "An internal invariant failed: a bug in certgrasp, please report it.");
  py::register_exception_translator(&translate);

  // Results read back and written by the library's report module.
  py::class_<cg::FilterStats>(m, "FilterStats", "What the filtered arithmetic did (docs/design.md section 5).")
      .def_readonly("filtered", &cg::FilterStats::filtered, "decisions proved in double")
      .def_readonly("exact_fallbacks", &cg::FilterStats::exact_fallbacks, "decisions left to exact rationals")
      .def_readonly("hulls", &cg::FilterStats::hulls, "hulls computed by the filtered engine")
      .def_readonly("hull_fallbacks", &cg::FilterStats::hull_fallbacks, "of those, rebuilt by the exact engine")
      .def_readonly("hull_fallback_reason", &cg::FilterStats::hull_fallback_reason)
      .def("__repr__", [](const cg::FilterStats& f) {
        return "FilterStats(filtered=" + std::to_string(f.filtered) + ", exact_fallbacks=" +
               std::to_string(f.exact_fallbacks) + ", hulls=" + std::to_string(f.hulls) + ", hull_fallbacks=" +
               std::to_string(f.hull_fallbacks) + ")";
      });
  // Output files (docs/robustness.md, "Output files").
  m.def("check_output_paths",
        [](const std::vector<std::string>& inputs, const std::vector<std::string>& outputs) {
          without_gil([&] {
            cg::check_output_paths(inputs, outputs);
            return 0;
          });
        },
        py::arg("inputs"), py::arg("outputs"),
        "Raises FileError when an output cannot be written or is the same file as an input or another output "
        "(empty paths are skipped).");
  m.def("write_output_file",
        [](const std::string& path, const py::bytes& data) {
          const std::string bytes = data;
          without_gil([&] {
            cg::write_file_atomically(path, [&](std::ostream& o) { o.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
            return 0;
          });
        },
        py::arg("path"), py::arg("data"),
        "Writes bytes to `path` as the library writes its outputs: a regular file atomically (a symbolic link "
        "through to its target), a device or FIFO directly; raises FileError for a directory or on I/O failure.");

  // Meshes.
  py::class_<cg::Mesh>(m, "Mesh", "A triangle mesh: vertices (n x 3 float64) and faces (m x 3 vertex indices).")
      .def(py::init([](py::object vertices, py::object faces) { return mesh_from_arrays(vertices, faces); }),
           py::arg("vertices"), py::arg("faces"),
           "Mesh from arrays: vertices n x 3 (float64, taken exactly), faces m x 3 (integers, counter-clockwise "
           "seen from outside).")
      .def_property_readonly("vertices", [](const cg::Mesh& mesh) { return vec3_array(mesh.vertices); },
                             "n x 3 float64 array (a copy)")
      .def_property_readonly("faces",
                             [](const cg::Mesh& mesh) {
                               py::array_t<std::int64_t> a({static_cast<py::ssize_t>(mesh.faces.size()), py::ssize_t(3)});
                               auto w = a.mutable_unchecked<2>();
                               for (std::size_t i = 0; i < mesh.faces.size(); ++i)
                                 for (int k = 0; k < 3; ++k) w(i, k) = mesh.faces[i][k];
                               return a;
                             },
                             "m x 3 int64 array (a copy)")
      .def_property_readonly("num_vertices", &cg::Mesh::num_vertices)
      .def_property_readonly("num_faces", &cg::Mesh::num_faces)
      .def_readonly("notes", &cg::Mesh::notes, "repairs done while reading, human readable")
      .def_readonly("source_faces", &cg::Mesh::source_faces,
                    "for each face, the index of the file's face it was split from when the file had polygon "
                    "faces; empty when every face was a triangle")
      .def("__repr__", [](const cg::Mesh& mesh) {
        return "Mesh(" + std::to_string(mesh.num_vertices()) + " vertices, " + std::to_string(mesh.num_faces()) +
               " faces)";
      });
  m.def("read_mesh", [](const std::string& path) { return without_gil([&] { return cg::read_mesh(path); }); },
        py::arg("path"), "Reads a mesh (.off, .obj, .ply, .stl), polygon faces split into triangles over their own vertices "
        "(`Mesh.source_faces`); raises FileError.");
  m.def(
      "write_ply",
      [](const std::string& path, const cg::Mesh& mesh, py::object face_colors, py::object vertex_colors) {
        auto colors = [](py::object h, const char* field) {
          std::vector<std::array<unsigned char, 3>> out;
          // Integers 0..255 only: a cast to uint8 would wrap 256 to 0 and truncate 0.5 to 0.
          const py::array raw = py::array::ensure(h);
          if (!raw || raw.ndim() != 2 || raw.shape(1) != 3 ||
              (raw.size() > 0 && raw.dtype().kind() != 'i' && raw.dtype().kind() != 'u'))
            throw cg::InputError(field, "", "expected an n x 3 array of integer colours 0..255");
          auto a = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(raw);
          auto r = a.unchecked<2>();
          for (py::ssize_t i = 0; i < a.shape(0); ++i) {
            for (int k = 0; k < 3; ++k)
              if (r(i, k) < 0 || r(i, k) > 255)
                throw cg::InputError(field, std::to_string(r(i, k)),
                                     "row " + std::to_string(i) + " has a colour component outside 0..255");
            out.push_back({static_cast<unsigned char>(r(i, 0)), static_cast<unsigned char>(r(i, 1)),
                           static_cast<unsigned char>(r(i, 2))});
          }
          return out;
        };
        std::optional<std::vector<std::array<unsigned char, 3>>> fc, vc;
        if (!face_colors.is_none()) fc = colors(face_colors, "face_colors");
        if (!vertex_colors.is_none()) vc = colors(vertex_colors, "vertex_colors");
        without_gil([&] {
          cg::write_ply(path, mesh, fc ? &*fc : nullptr, vc ? &*vc : nullptr);
          return 0;
        });
      },
      py::arg("path"), py::arg("mesh"), py::arg("face_colors") = py::none(), py::arg("vertex_colors") = py::none(),
      "Writes the mesh as ASCII PLY (atomically), optionally with per-face and/or per-vertex RGB colours "
      "(n x 3 uint8).");

  // Objects.
  py::class_<cg::GraspObject, ObjectPtr>(
      m, "GraspObject",
      "The immutable object model: mesh (or cloud), contact points (faces, vertices or cloud points) with inward "
      "normals and neighbours, reference point c and torque scale rho.")
      .def(py::init([](const cg::Mesh& mesh, const std::string& points, py::object center, py::object rho) {
             return make_object(mesh, object_options(points, center, rho));
           }),
           py::arg("mesh"), py::kw_only(), py::arg("points") = "faces", py::arg("center") = py::none(),
           py::arg("rho") = 1,
           "GraspObject(mesh, points='faces'|'vertices', center=None (exact solid centroid) or (x, y, z), "
           "rho=1 or a number or 'auto').")
      .def_property_readonly("num_points", &cg::GraspObject::num_points)
      .def_property_readonly("point_kind", [](const cg::GraspObject& o) { return cg::to_string(o.point_kind()); })
      .def_property_readonly("points", [](const cg::GraspObject& o) { return vec3_array(o.float_points().points); },
                             "contact points, n x 3 float64 (nearest doubles of the exact points)")
      .def_property_readonly("normals", [](const cg::GraspObject& o) { return vec3_array(o.float_points().normals); },
                             "inward normals (not unit), n x 3 float64")
      .def_property_readonly("exact_normals", [](const cg::GraspObject& o) { return o.exact_normals(); },
                             "True when the normals are the surface normals (faces), False for estimates")
      .def("exact_point",
           [](const cg::GraspObject& o, int i) {
             if (i < 0 || static_cast<std::size_t>(i) >= o.num_points()) throw py::index_error("point index out of range");
             const cg::Contact<Exact> c = o.contact<Exact>(i);
             return py::make_tuple(fraction_vec3(c.point), fraction_vec3(c.normal));
           },
           py::arg("index"), "(point, inward normal) of point `index` as tuples of Fraction")
      .def("neighbours",
           [](const cg::GraspObject& o, int i) {
             if (i < 0 || static_cast<std::size_t>(i) >= o.num_points()) throw py::index_error("point index out of range");
             const auto nb = o.neighbours(i);
             return index_array(std::vector<int>(nb.begin(), nb.end()));
           },
           py::arg("index"), "neighbours of point `index` (ascending int64 array)")
      .def_property_readonly("center", [](const cg::GraspObject& o) { return fraction_vec3(o.center()); },
                             "reference point c as a tuple of Fraction")
      .def_property_readonly("center_given", &cg::GraspObject::center_given)
      .def_property_readonly("rho", [](const cg::GraspObject& o) { return fraction(o.rho()); }, "torque scale (Fraction)")
      .def_property_readonly("mesh", &cg::GraspObject::mesh, py::return_value_policy::copy)
      .def_property_readonly("closed", [](const cg::GraspObject& o) {
                               return o.point_kind() != cg::PointKind::cloud && o.topology().closed();
                             },
                             "every mesh edge is shared by exactly two faces (False for clouds)")
      .def_property_readonly("consistently_oriented",
                             [](const cg::GraspObject& o) { return o.topology().consistently_oriented(); },
                             "neighbouring faces agree on the orientation (a closed one is outward, repaired "
                             "on loading)")
      .def_property_readonly("notes", &cg::GraspObject::notes)
      .def("__repr__", [](const cg::GraspObject& o) {
        return "GraspObject(" + std::to_string(o.num_points()) + " " + cg::to_string(o.point_kind()) + " points, rho=" +
               cg::to_string(o.rho()) + ")";
      });
  py::class_<cg::report::ResultFile>(
      m, "ResultFile", "A RESULT.json of `certgrasp icr` (or the JSON of `certgrasp grasp --json`) read back.")
      .def_readonly("path", &cg::report::ResultFile::path)
      .def_readonly("command", &cg::report::ResultFile::command, "'icr' or 'grasp'")
      .def_readonly("cloud", &cg::report::ResultFile::cloud, "the object is a point cloud")
      .def_readonly("object_path", &cg::report::ResultFile::object_path, "the mesh or cloud path as written")
      .def_property_readonly("settings",
                             [](const cg::report::ResultFile& r) {
                               return py::module_::import("json").attr("loads")(r.settings.dump());
                             },
                             "the options of the computation as written (dict)")
      .def_readonly("center", &cg::report::ResultFile::center, "reference point (Fractions) or None")
      .def_readonly("num_points", &cg::report::ResultFile::num_points)
      .def_readonly("contacts", &cg::report::ResultFile::contacts, "List[int]: the starting grasp (icr) or the best one (grasp)")
      .def_readonly("q_s", &cg::report::ResultFile::q_s)
      .def_readonly("q_r", &cg::report::ResultFile::q_r)
      .def_readonly("regions_kind", &cg::report::ResultFile::regions_kind)
      .def_readonly("certified", &cg::report::ResultFile::certified)
      .def_readonly("regions", &cg::report::ResultFile::regions, "List[List[int]]: the certified regions (icr)")
      .def_readonly("nominal_regions", &cg::report::ResultFile::nominal_regions)
      .def_readonly("maximal_regions", &cg::report::ResultFile::maximal_regions)
      .def("regions_named", &cg::report::ResultFile::regions_named, py::arg("which"),
           "the regions of family 'certified', 'nominal' or 'maximal'")
      .def("resolved_object_path", &cg::report::ResultFile::resolved_object_path)
      .def(
          "object",
          [](const cg::report::ResultFile& r, const std::string& object_file, std::optional<bool> cloud) {
            return without_gil([&] {
              return std::make_shared<cg::GraspObject>(object_file.empty() ? r.object()
                                                                           : r.object(object_file, cloud.value_or(r.cloud)));
            });
          },
          py::arg("object_file") = "", py::arg("cloud") = py::none(),
          "the GraspObject as the computation built it, checked against the file: from `object_file` (default: the "
          "path in the file; cloud: read it as a point cloud, default as the result's object)")
      .def("to_json",
           [](const cg::report::ResultFile& r) {
             return py::module_::import("json").attr("loads")(cg::report::to_json(r).dump());
           },
           "the fields read, under their names in the result document (dict)")
      .def("__repr__", [](const cg::report::ResultFile& r) {
        return "ResultFile(" + r.command + ", " + r.object_path + ", " + std::to_string(r.regions.size()) +
               " regions)";
      });
  m.def("read_result_file", [](const std::string& path) { return without_gil([&] { return cg::report::read_result_file(path); }); },
        py::arg("path"), "Reads and validates a RESULT.json; raises FileError naming the field.");
  m.def(
      "write_region_ply",
      [](const std::string& path, const cg::GraspObject& object, const std::vector<std::vector<int>>& regions,
         const std::vector<int>& contacts) {
        without_gil([&] {
          cg::report::write_region_ply(path, object, regions, contacts);
          return 0;
        });
      },
      py::arg("path"), py::arg("object"), py::arg("regions"), py::arg("contacts"),
      "Writes the object with one colour per region and the contacts dark, as PLY (the file of `icr --ply`).");
  m.def(
      "load_object",
      [](const std::string& path, const std::string& points, py::object center, py::object rho) {
        const cg::ObjectOptions o = object_options(points, center, rho);
        return make_object(without_gil([&] { return cg::read_mesh(path); }), o);
      },
      py::arg("path"), py::kw_only(), py::arg("points") = "faces", py::arg("center") = py::none(), py::arg("rho") = 1,
      "Reads a mesh file and builds its GraspObject (see GraspObject).");
  m.def(
      "object_from_arrays",
      [](py::object vertices, py::object faces, const std::string& points, py::object center, py::object rho) {
        const cg::ObjectOptions o = object_options(points, center, rho);
        return make_object(mesh_from_arrays(vertices, faces), o);
      },
      py::arg("vertices"), py::arg("faces"), py::kw_only(), py::arg("points") = "faces", py::arg("center") = py::none(),
      py::arg("rho") = 1, "GraspObject of the mesh (V n x 3 float64, F m x 3 int).");
  m.def(
      "object_from_mesh",
      [](py::object mesh, const std::string& points, py::object center, py::object rho) {
        // trimesh.Trimesh: .vertices / .faces; Open3D's TriangleMesh: .vertices / .triangles.
        const char* faces = py::hasattr(mesh, "faces") ? "faces" : (py::hasattr(mesh, "triangles") ? "triangles" : nullptr);
        if (!py::hasattr(mesh, "vertices") || !faces)
          throw cg::InputError("mesh", py::str(py::type::of(mesh).attr("__name__")).cast<std::string>(),
                               "expected an object with .vertices and .faces (trimesh) or .triangles (Open3D)");
        const py::object np = py::module_::import("numpy");
        const cg::ObjectOptions o = object_options(points, center, rho);
        return make_object(mesh_from_arrays(np.attr("asarray")(mesh.attr("vertices")),
                                            np.attr("asarray")(mesh.attr(faces))),
                           o);
      },
      py::arg("mesh"), py::kw_only(), py::arg("points") = "faces", py::arg("center") = py::none(),
      py::arg("rho") = 1,
      "GraspObject of any mesh object with .vertices (n x 3) and .faces (m x 3), as trimesh's Trimesh, or "
      ".triangles, as Open3D's TriangleMesh (read with numpy.asarray); the arrays are read as object_from_arrays "
      "reads them.");
  m.def(
      "load_cloud",
      [](const std::string& path, int neighbours, const std::string& normals, py::object center, py::object rho) {
        const cg::PointCloud cloud = without_gil([&] { return cg::read_point_cloud(path); });
        return make_cloud_object(cloud, neighbours, normals, center, rho);
      },
      py::arg("path"), py::kw_only(), py::arg("neighbours") = 8, py::arg("normals") = "outward",
      py::arg("center") = py::none(), py::arg("rho") = 1,
      "Reads a point cloud with normals (.ply with nx ny nz, .xyz/.txt/.pts) and builds its GraspObject: k nearest "
      "neighbours, normals 'outward' (negated) or 'inward', centre the exact mean of the points unless given.");
  m.def(
      "object_from_cloud",
      [](py::object points, py::object normals, int neighbours, const std::string& orientation, py::object center,
         py::object rho) {
        cg::PointCloud cloud;
        cloud.points = to_vec3_list(points, "points");
        cloud.normals = to_vec3_list(normals, "normals");
        return make_cloud_object(cloud, neighbours, orientation, center, rho);
      },
      py::arg("points"), py::arg("normals"), py::kw_only(), py::arg("neighbours") = 8,
      py::arg("orientation") = "outward", py::arg("center") = py::none(), py::arg("rho") = 1,
      "GraspObject of a point cloud given as arrays (points n x 3, normals n x 3; orientation of the normals "
      "'outward' or 'inward').");

  // Contact models.
  py::class_<cg::ContactModel>(m, "ContactModel", "Validated settings of one contact model (immutable).")
      .def_property_readonly("type", [](const cg::ContactModel& c) { return cg::to_string(c.type()); })
      .def_property_readonly("linearisation", [](const cg::ContactModel& c) { return cg::to_string(c.linearisation()); })
      .def_property_readonly("mu", [](const cg::ContactModel& c) { return fraction(c.mu()); })
      .def_property_readonly("mu_torsion", [](const cg::ContactModel& c) { return fraction(c.mu_torsion()); },
                             "mu_l (sfl) or mu_e (sfe); 0 for hard and frictionless")
      .def_property_readonly("edges", &cg::ContactModel::edges, "m (hard, sfl) or J (sfe)")
      .def_property_readonly("latitudes", &cg::ContactModel::latitudes, "K (sfe), 0 otherwise")
      .def_property_readonly("primitives_per_contact", &cg::ContactModel::primitives_per_contact)
      .def_property_readonly("outer_scale", [](const cg::ContactModel& c) { return fraction(c.outer_scale()); })
      .def_property_readonly("sphere_points",
                             [](const cg::ContactModel& c) {
                               py::list out;
                               for (const auto& p : c.sphere_points())
                                 out.append(py::make_tuple(fraction(p[0]), fraction(p[1]), fraction(p[2])));
                               return out;
                             },
                             "the primitives in normalised local coordinates (a, b, c), exact")
      .def("with_mu", [](const cg::ContactModel& c, py::object mu) { return c.with_mu(to_exact(mu, "mu")); },
           py::arg("mu"))
      .def("__repr__", [](const cg::ContactModel& c) {
        if (c.type() == cg::ContactType::frictionless)
          return "ContactModel(frictionless, " + cg::to_string(c.linearisation()) + ")";
        std::string s = "ContactModel(" + cg::to_string(c.type()) + ", mu=" + cg::to_string(c.mu());
        if (c.type() != cg::ContactType::hard) s += ", mu_torsion=" + cg::to_string(c.mu_torsion());
        if (c.type() == cg::ContactType::sfe)
          s += ", J=" + std::to_string(c.edges()) + ", K=" + std::to_string(c.latitudes());
        else
          s += ", edges=" + std::to_string(c.edges());
        return s + ", " + cg::to_string(c.linearisation()) + ")";
      });
  m.def(
      "hard_finger",
      [](py::object mu, int edges, const std::string& lin) {
        return cg::ContactModel::hard(to_exact(mu, "mu"), edges, linearisation(lin));
      },
      py::arg("mu"), py::arg("edges") = 8, py::arg("linearisation") = "inner",
      "Hard finger (paper eq. 1): friction mu > 0, m >= 3 cone edges, 'inner' or 'outer' linearisation.");
  m.def(
      "soft_finger_linear",
      [](py::object mu, py::object mu_torsion, int edges, const std::string& lin) {
        return cg::ContactModel::sfl(to_exact(mu, "mu"), to_exact(mu_torsion, "mu_torsion"), edges, linearisation(lin));
      },
      py::arg("mu"), py::arg("mu_torsion"), py::arg("edges") = 8, py::arg("linearisation") = "inner",
      "Soft finger, linear model (SFL, paper eq. 4, primitives eq. 7): mu, torsional coefficient mu_l, m edges "
        "(m + 2 primitives).");
  m.def(
      "soft_finger_elliptic",
      [](py::object mu, py::object mu_torsion, int J, int K, const std::string& lin) {
        return cg::ContactModel::sfe(to_exact(mu, "mu"), to_exact(mu_torsion, "mu_torsion"), J, K, linearisation(lin));
      },
      py::arg("mu"), py::arg("mu_torsion"), py::arg("J") = 8, py::arg("K") = 3, py::arg("linearisation") = "inner",
      "Soft finger, elliptic model (SFE, paper eq. 5, primitives eq. 6): mu, mu_e, J points per latitude, K "
        "latitudes ((2K-1)J + 2 primitives).");
  m.def(
      "frictionless",
      [](const std::string& lin) { return cg::ContactModel::frictionless(linearisation(lin)); },
      py::arg("linearisation") = "inner",
      "Frictionless point contact: one primitive per contact, the normal force (force closure needs at least 7 "
      "contacts).");
  m.def(
      "contact_model",
      [](const std::string& type, py::object mu, std::optional<int> edges, py::object mu_torsion,
         std::optional<int> J, std::optional<int> K, const std::string& lin) {
        const cg::ContactType t = cg::parse_contact_type(type);
        if (t == cg::ContactType::frictionless) {
          auto refuse = [](const char* name, bool given) {
            if (given) throw cg::InputError(name, "", "is not a parameter of the frictionless model");
          };
          refuse("mu", !mu.is_none());
          refuse("edges", edges.has_value());
          refuse("mu_torsion", !mu_torsion.is_none());
          refuse("J", J.has_value());
          refuse("K", K.has_value());
          return cg::ContactModel::frictionless(linearisation(lin));
        }
        if (mu.is_none()) throw cg::InputError("mu", "", "the " + cg::to_string(t) + " model needs mu");
        const Exact m_ = to_exact(mu, "mu");
        auto torsion = [&] {
          if (mu_torsion.is_none()) throw cg::InputError("mu_torsion", "", "soft-finger models need mu_torsion");
          return to_exact(mu_torsion, "mu_torsion");
        };
        // A parameter the model does not use is refused, not ignored.
        auto unused = [&](const char* name, bool given) {
          if (given)
            throw cg::InputError(name, "", std::string("is not a parameter of the ") + cg::to_string(t) + " model");
        };
        unused("mu_torsion", t == cg::ContactType::hard && !mu_torsion.is_none());
        unused("edges", t == cg::ContactType::sfe && edges.has_value());
        unused("J", t != cg::ContactType::sfe && J.has_value());
        unused("K", t != cg::ContactType::sfe && K.has_value());
        switch (t) {
          case cg::ContactType::hard: return cg::ContactModel::hard(m_, edges.value_or(8), linearisation(lin));
          case cg::ContactType::sfl: return cg::ContactModel::sfl(m_, torsion(), edges.value_or(8), linearisation(lin));
          case cg::ContactType::sfe: return cg::ContactModel::sfe(m_, torsion(), J.value_or(8), K.value_or(3), linearisation(lin));
          case cg::ContactType::frictionless: break;
        }
        throw cg::InternalError("unknown contact type");
      },
      py::arg("type"), py::arg("mu") = py::none(), py::arg("edges") = py::none(), py::arg("mu_torsion") = py::none(),
      py::arg("J") = py::none(), py::arg("K") = py::none(), py::arg("linearisation") = "inner",
      "The model named as on the command line: type 'hard', 'sfl', 'sfe' or 'frictionless' with the CLI's options "
      "(edges 8, J 8, K 3 unless given); a parameter the model does not use (mu_torsion for hard, edges for sfe, J "
      "and K for hard and sfl, all of them for frictionless) raises InputError.");

  // Wrenches and quality.
  py::class_<Wrenches>(m, "Wrenches",
                       "Primitive wrenches (k x 6) in exact or float arithmetic, grouped by contact.")
      .def(py::init([](py::object wrenches, py::object contact_of) {
             Wrenches w;
             w.exact = to_exact_wrenches(wrenches, contact_of);
             return w;
           }),
           py::arg("wrenches"), py::arg("contact_of") = py::none(),
           "Exact wrenches from a k x 6 array (each double exactly) or rows of numbers (str/int/Fraction/float).")
      .def_property_readonly("arithmetic", [](const Wrenches& w) { return cg::to_string(w.arith); })
      .def_property_readonly("array", &wrench_array, "k x 6 float64 (nearest doubles)")
      .def("exact",
           [](const Wrenches& w) {
             const cg::WrenchSet<Exact> e = w.as_exact();
             py::list out;
             for (const auto& x : e.wrenches) {
               py::list row;
               for (int i = 0; i < 6; ++i) row.append(fraction(x[i]));
               out.append(row);
             }
             return out;
           },
           "the wrenches as rows of six Fraction (float wrenches: the exact values of the doubles)")
      .def_property_readonly("contact_of", [](const Wrenches& w) { return index_array(w.contact_of()); })
      .def_property_readonly("num_contacts", &Wrenches::num_contacts)
      .def_property_readonly("mu_effective", [](const Wrenches& w) { return optional_fraction(w.mu_effective); },
                             "mu times the certified generator's worst scale (exact grasp wrenches)")
      .def("__len__", &Wrenches::size)
      .def("__repr__", [](const Wrenches& w) {
        return "Wrenches(" + std::to_string(w.size()) + " x 6, " + cg::to_string(w.arith) + ", " +
               std::to_string(w.num_contacts()) + " contacts)";
      });
  m.def(
      "read_wrenches", [](const std::string& path) {
        Wrenches w;
        w.exact = without_gil([&] { return cg::read_wrench_file(path); });
        return w;
      },
      py::arg("path"), "Reads a wrench file exactly (six numbers per line, optional leading contact column).");
  m.def(
      "grasp_wrenches",
      [](const cg::GraspObject& object, const std::vector<int>& contacts, const cg::ContactModel& model,
         const std::string& arith) { return grasp_wrench_set(object, contacts, model, cg::parse_arithmetic(arith)); },
      py::arg("object"), py::arg("contacts"), py::arg("model"), py::arg("arith") = "filtered",
      "The primitive wrenches of a grasp (point indices `contacts`) under `model`.");

  py::class_<Quality>(m, "Quality", "Force-closure status and Ferrari-Canny quality.")
      .def_property_readonly("arithmetic", &Quality::arithmetic, "'exact' or 'float'")
      .def_property_readonly("status", &Quality::status, "'interior', 'boundary', 'outside' or 'degenerate'")
      .def_property_readonly("force_closure", &Quality::force_closure,
                             "Optional[bool]: True proven force closure, False proven not, None neither (an inner "
                             "hull without the origin inside, an outer one with it), as the CLI's JSON says")
      .def_property_readonly("rank", &Quality::rank, "affine rank of the wrenches (0..6, -1 for none)")
      .def_property_readonly("quality", &Quality::quality, "Q as the nearest double")
      .def_property_readonly("quality_squared", &Quality::quality_squared, "Q^2: Fraction (exact) or float")
      .def_property_readonly("closest_facet", &Quality::closest_facet,
                             "index of the closest facet in the hull; -1 when the quality was computed without "
                             "returning the hull (the certified modes) or when not interior")
      .def_property_readonly("closest_plane", &Quality::closest_plane,
                             "(normal, offset) of a facet at distance Q (exact: coprime integers as Fractions, "
                             "the first such facet in canonical order; float: qhull's unit normal), None unless "
                             "interior")
      .def_property_readonly("facets", &Quality::facets, "number of hull facets")
      .def_property_readonly("wrenches", &Quality::wrenches, "number of wrenches")
      .def_property_readonly("mu_effective", &Quality::mu_effective,
                             "Optional[fractions.Fraction]: the friction radius actually used (grasps)")
      .def_property_readonly("certifies", &Quality::certifies,
                             "str: what is proven about the true grasp, 'force_closure', 'not_force_closure' or 'nothing'")
      .def_property_readonly("linearisation", &Quality::linearisation, "str: 'inner', 'outer' or 'sandwich' (grasps; '' otherwise)")
      .def_property_readonly("quality_lower", &Quality::quality_lower,
                             "Optional[float]: Q_inner <= Q_true (sandwich), else None")
      .def_property_readonly("quality_upper", &Quality::quality_upper,
                             "Optional[float]: Q_true <= Q_outer (sandwich), else None")
      .def_property_readonly("quality_lower_squared", &Quality::quality_lower_squared,
                             "Optional[fractions.Fraction]: Q_inner^2 (sandwich), else None")
      .def_property_readonly("quality_upper_squared", &Quality::quality_upper_squared,
                             "Optional[fractions.Fraction]: Q_outer^2 (sandwich), else None")
      .def_property_readonly("force_scale", &Quality::force_scale,
                             "Optional[fractions.Fraction]: under uncertainty, the scale s of the certified minimal primitives")
      .def_property_readonly("torsion_dropped", &Quality::torsion_dropped,
                             "bool: under normal uncertainty with soft fingers, only the force primitives were used")
      .def("__bool__", &Quality::proven_force_closure)
      .def("__repr__", [](const Quality& q) {
        return repr_fields("Quality", std::vector<std::pair<std::string, py::object>>{
                                          {"status", py::str(q.status())},
                                          {"force_closure", q.force_closure()},
                                          {"certifies", py::str(q.certifies())},
                                          {"rank", py::int_(q.rank())},
                                          {"quality", py::float_(q.quality())},
                                          {"quality_squared", q.quality_squared()},
                                          {"facets", py::int_(q.facets())},
                                          {"arithmetic", py::str(q.arithmetic())}});
      });
  m.def(
      "grasp_quality",
      [](const cg::GraspObject& object, const std::vector<int>& contacts, const cg::ContactModel& model,
         const std::string& arith, const std::string& linearisation, py::object kappa, py::object normal_uncertainty,
         py::object progress) {
        const cg::GraspQualitySettings settings =
            quality_settings(model, arith, linearisation, kappa, normal_uncertainty);
        return grasp_quality_object(object, contacts, settings, progress);
      },
      py::arg("object"), py::arg("contacts"), py::arg("model"), py::arg("arith") = "filtered",
      py::arg("linearisation") = "", py::arg("kappa") = 1, py::arg("normal_uncertainty") = 0,
      py::arg("progress") = py::none(),
      "Status and Ferrari-Canny quality of the grasp with contacts at point indices `contacts` ('filtered', "
      "'exact' or 'float'): wrenches of paper eq. 2, Q the distance (eq. 10) from the origin to the nearest "
      "facet of their hull, Q^2 exact. linearisation: '' (the model's), 'inner', 'outer' or 'sandwich'; kappa and normal_uncertainty "
      "(degrees) use the certified minimal model. `certifies` says what is proven about the true grasp. "
      "progress(stage, done, total) is called during long hulls; Ctrl-C interrupts the call.");
  m.def(
      "wrench_quality",
      [](py::object wrenches, const std::string& arith) {
        const cg::Arithmetic a = cg::parse_arithmetic(arith);
        if (py::isinstance<Wrenches>(wrenches) && wrenches.cast<const Wrenches&>().arith == a)
          return wrench_set_quality(wrenches.cast<const Wrenches&>());
        Wrenches w;
        w.arith = a;
        w.exact = to_exact_wrenches(wrenches);
        if (a == cg::Arithmetic::floating) w.floating = cg::convert_wrenches<Float>(w.exact);
        return wrench_set_quality(w);
      },
      py::arg("wrenches"), py::arg("arith") = "filtered",
      "Status and quality of a wrench set: Wrenches, a k x 6 array (each double exactly) or rows of numbers "
      "(str such as '1/3', int, Fraction, float).");

  m.def(
      "task_containment",
      [](py::object wrenches, const std::string& task_wrenches, const std::string& arith) {
        const cg::Arithmetic a = cg::parse_arithmetic(arith);
        if (!cg::is_certified(a))
          throw cg::InputError("task-wrenches", task_wrenches, "needs a certified arithmetic (filtered or exact)");
        const cg::TaskWrenchSpace t = cg::read_task_wrench_file(task_wrenches);
        const cg::WrenchSet<Exact> w = py::isinstance<Wrenches>(wrenches) && wrenches.cast<const Wrenches&>().arith != cg::Arithmetic::floating
                                           ? wrenches.cast<const Wrenches&>().exact
                                           : to_exact_wrenches(wrenches);
        const cg::ConvexHull<Exact> hull = cg::certified_convex_hull(w.wrenches, a);
        py::dict d;
        d["kind"] = cg::to_string(t.kind);
        if (hull.affine_rank < 6) {
          d["contained"] = py::none();
          d["reason"] = "the wrench hull is not full-dimensional (affine rank " + std::to_string(hull.affine_rank) + ")";
          return d;
        }
        const cg::TaskContainment c = cg::task_containment(hull, t);
        d["contained"] = c.contained;
        d["violated_facet"] = c.violated_facet;
        d["scale_exists"] = c.scale_exists;
        d["scale_unbounded"] = c.scale_unbounded;
        d["scale_exact"] = c.scale_exact;
        d["scale"] = c.scale_exists && !c.scale_unbounded ? fraction(c.scale) : py::none();
        return d;
      },
      py::arg("wrenches"), py::arg("task_wrenches"), py::arg("arith") = "filtered",
      "Whether the task wrench set in the file `task_wrenches` (format of --task-wrenches) lies in CH(W), decided "
      "exactly, and the largest scale t with t T inside (exact for a polytope, a certified lower bound for an "
      "ellipsoid), as `certgrasp quality --task-wrenches`: a dict. W: Wrenches (e.g. grasp_wrenches of an inner "
      "model) or a k x 6 array / rows of numbers.");

  py::class_<QualityBatch>(m, "QualityBatch",
                           "The answers of grasp_quality_batch / wrench_quality_batch, one row per grasp, as numpy arrays.")
      .def("__len__", [](const QualityBatch& b) { return b.rows.size(); })
      .def_property_readonly("arithmetic", [](const QualityBatch& b) { return cg::to_string(b.arith); })
      .def_property_readonly("status", &QualityBatch::status,
                             "numpy.ndarray: int8 codes, the index in status_names, -1 for a row in `errors`")
      .def_property_readonly_static("status_names", [](py::object) { return enum_names<cg::ClosureStatus>(); })
      .def_property_readonly("force_closure", &QualityBatch::force_closure, "numpy.ndarray: bool, status is interior")
      .def_property_readonly("certifies", &QualityBatch::certifies,
                             "numpy.ndarray: int8 codes, the index in certifies_names (what is proven about the true grasp)")
      .def_property_readonly_static("certifies_names", [](py::object) { return enum_names<cg::Certifies>(); })
      .def_property_readonly("quality", [](const QualityBatch& b) {
        return b.column<double>([](const cg::QualityRow& r) { return r.quality; });
      }, "numpy.ndarray: float64, Q (0 unless interior), correctly rounded in the certified modes")
      .def_property_readonly("quality_lower", [](const QualityBatch& b) {
        return b.column<double>([](const cg::QualityRow& r) { return r.quality_lower; });
      }, "numpy.ndarray: float64, the sandwich's Q_inner (0 otherwise)")
      .def_property_readonly("quality_upper", [](const QualityBatch& b) {
        return b.column<double>([](const cg::QualityRow& r) { return r.quality_upper; });
      }, "numpy.ndarray: float64, the sandwich's Q_outer (0 otherwise)")
      .def_property_readonly("rank", [](const QualityBatch& b) {
        return b.column<std::int8_t>([](const cg::QualityRow& r) { return static_cast<std::int8_t>(r.rank); });
      }, "numpy.ndarray: int8, the affine rank of the wrenches (-1 for a row in `errors`)")
      .def_property_readonly("by_intervals", &QualityBatch::by_intervals,
                             "numpy.ndarray: bool, decided 'outside' by interval enclosures alone, without a hull (filtered mode)")
      .def_property_readonly("quality_squared", &QualityBatch::quality_squared,
                             "list of the exact Q^2 (Fraction) when asked for with exact_values=True, else None")
      .def_property_readonly("errors", &QualityBatch::errors,
                             "{row: message} for the rows that could not be decided (float hull failure, ...)");
  m.def(
      "nearest_points",
      [](const cg::GraspObject& object, py::object points) {
        const py::array a = py::module_::import("numpy").attr("asarray")(points);
        const char kind = a.dtype().kind();
        if (a.ndim() != 2 || a.shape(1) != 3 || (kind != 'f' && kind != 'i' && kind != 'u'))
          throw cg::InputError("points", std::to_string(a.ndim()) + " dimensions, dtype kind '" + kind + "'",
                               "expected an (n, 3) array of numbers");
        const auto v = py::array_t<double, py::array::c_style | py::array::forcecast>(a).unchecked<2>();
        std::vector<cg::Vec3<double>> queries(static_cast<std::size_t>(v.shape(0)));
        for (py::ssize_t r = 0; r < v.shape(0); ++r) queries[static_cast<std::size_t>(r)] = {v(r, 0), v(r, 1), v(r, 2)};
        std::vector<int> out;
        without_gil([&] { out = cg::nearest_points(object, queries); });
        return index_array(out);
      },
      py::arg("object"), py::arg("points"),
      "For each row of the (n, 3) array `points` (mesh units), the index of the object's usable contact point "
      "nearest to it: the closest face for face points, the nearest point for vertices and clouds (in double; a "
      "helper for choosing indices, the quality of the chosen indices is what is certified).");
  m.def(
      "contact_quality",
      [](py::object points, py::object normals, const cg::ContactModel& model, const std::string& arith,
         py::object center, py::object rho, const std::string& normals_point, const std::string& linearisation,
         py::object kappa, py::object normal_uncertainty, py::object progress) {
        const std::vector<cg::Vec3<Exact>> p = exact_rows3(points, "points");
        std::vector<cg::Vec3<Exact>> n = exact_rows3(normals, "normals");
        if (p.size() != n.size())
          throw cg::InputError("normals", std::to_string(n.size()) + " rows",
                               "one normal per point is needed (" + std::to_string(p.size()) + " points)");
        if (normals_point != "inward" && normals_point != "outward")
          throw cg::InputError("normals_point", normals_point, "expected 'inward' or 'outward'");
        std::vector<cg::Contact<Exact>> contacts;
        for (std::size_t i = 0; i < p.size(); ++i) {
          if (normals_point == "outward")
            for (auto& x : n[i]) x = -x;
          contacts.push_back({p[i], n[i]});
        }
        cg::TorqueFrame<Exact> frame{to_exact_vec3(center, "center"), to_exact(rho, "rho")};
        const cg::GraspQualitySettings settings =
            quality_settings(model, arith, linearisation, kappa, normal_uncertainty);
        return Quality(Quality::Grasp{
            interruptible([&](const cg::RunControl& control) {
              return cg::contact_quality(contacts, frame, settings, control);
            }, progress),
            settings.uncertainty.friction_changes()});
      },
      py::arg("points"), py::arg("normals"), py::arg("model"), py::arg("arith") = "filtered", py::kw_only(),
      py::arg("center") = py::make_tuple(0, 0, 0), py::arg("rho") = 1, py::arg("normals_point") = "inward",
      py::arg("linearisation") = "", py::arg("kappa") = 1, py::arg("normal_uncertainty") = 0,
      py::arg("progress") = py::none(),
      "Quality of a grasp given as contact points and normals, (n, 3) arrays read exactly (each double is "
      "the rational it holds), without an object (Dex-Net's convention): torques about `center` scaled by "
      "`rho` (paper eq. 2; pass obj.center and obj.rho to match an object), normals inward unless "
      "normals_point='outward'. Otherwise as grasp_quality.");
  m.def(
      "grasp_quality_batch",
      [](const cg::GraspObject& object, py::object contacts, const cg::ContactModel& model, const std::string& arith,
         int threads, bool exact_values, const std::string& linearisation, py::object kappa,
         py::object normal_uncertainty, py::object progress) {
        const cg::GraspQualitySettings settings =
            quality_settings(model, arith, linearisation, kappa, normal_uncertainty);
        const std::vector<std::vector<int>> rows = grasp_rows(contacts);
        const cg::BatchSettings batch{.threads = threads, .exact_values = exact_values};
        return QualityBatch{interruptible([&](const cg::RunControl& control) {
                              return cg::grasp_quality_batch(object, rows, settings, batch, control);
                            }, progress),
                            settings.arithmetic, exact_values};
      },
      py::arg("object"), py::arg("contacts"), py::arg("model"), py::arg("arith") = "filtered", py::kw_only(),
      py::arg("threads") = 0, py::arg("exact_values") = false, py::arg("linearisation") = "", py::arg("kappa") = 1,
      py::arg("normal_uncertainty") = 0, py::arg("progress") = py::none(),
      "grasp_quality for every row of `contacts`, a (grasps, fingers) integer array of point indices, on "
      "`threads` threads (0: all cores) without the GIL: a QualityBatch of numpy arrays (status codes, "
      "force_closure, quality, certifies; the exact Q^2 with exact_values=True). Ferrari-Canny Q = min_k b_k / "
      "|a_k| over the facets of CH(W) (the hyperplane distance of paper eq. 10). Every row is checked first (InputError names it).");
  m.def(
      "wrench_quality_batch",
      [](py::list sets, const std::string& arith, int threads, bool exact_values, py::object progress) {
        const cg::Arithmetic a = cg::parse_arithmetic(arith);
        std::vector<cg::WrenchSet<Exact>> exact;
        for (const auto& w : sets)
          exact.push_back(py::isinstance<Wrenches>(w) ? w.cast<const Wrenches&>().as_exact() : to_exact_wrenches(w));
        const cg::BatchSettings batch{.threads = threads, .exact_values = exact_values};
        return QualityBatch{interruptible([&](const cg::RunControl& control) {
                              return cg::wrench_set_quality_batch(exact, a, batch, control);
                            }, progress),
                            a, exact_values};
      },
      py::arg("sets"), py::arg("arith") = "filtered", py::kw_only(), py::arg("threads") = 0,
      py::arg("exact_values") = false, py::arg("progress") = py::none(),
      "wrench_quality for every wrench set of the list `sets` (Wrenches, k x 6 arrays or rows of numbers), on "
      "`threads` threads without the GIL: a QualityBatch.");

  py::class_<CrossCheckResult>(m, "CrossCheck", "Exact vs float on the same wrenches.")
      .def_property_readonly("exact", [](const CrossCheckResult& r) { return make_quality(r.check.exact, r.wrenches, cg::Arithmetic::exact); })
      .def_property_readonly("float",
                             [](const CrossCheckResult& r) -> py::object {
                               if (r.check.float_failed) return py::none();
                               return py::cast(make_quality(r.check.floating, r.wrenches, cg::Arithmetic::floating));
                             },
                             "Quality, or None when the float engine failed")
      .def_property_readonly("float_failed", [](const CrossCheckResult& r) { return r.check.float_failed; })
      .def_property_readonly("float_error", [](const CrossCheckResult& r) { return r.check.float_error; })
      .def_property_readonly("disagreements", [](const CrossCheckResult& r) { return r.check.disagreements; })
      .def_property_readonly("agree", [](const CrossCheckResult& r) { return r.check.agree(); });
  m.def(
      "cross_check",
      [](py::object wrenches, double relative_tolerance) {
        const cg::WrenchSet<Exact> w = to_exact_wrenches(wrenches);
        return CrossCheckResult{without_gil([&] { return cg::cross_check(w.wrenches, relative_tolerance); }), w.size()};
      },
      py::arg("wrenches"), py::arg("relative_tolerance") = 1e-9,
      "Runs the exact and the float path on the same wrenches and lists their disagreements.");

  // Independent contact regions.
  py::class_<RegionFamily>(m, "RegionSet", "One family of regions (nominal, minimal or maximal).")
      .def_property_readonly("kind", [](const RegionFamily& f) { return f.visit([](const auto& r) { return r.kind; }); })
      .def_property_readonly("certified",
                             [](const RegionFamily& f) { return f.visit([](const auto& r) { return r.certified; }); })
      .def_property_readonly(
          "not_certified_reason",
          [](const RegionFamily& f) { return f.visit([](const auto& r) { return r.not_certified_reason; }); },
          "why not, '' when certified")
      .def_property_readonly(
          "force_scale", [](const RegionFamily& f) { return f.visit([](const auto& r) { return fraction(r.force_scale); }); },
          "Optional[fractions.Fraction]: the scale of the primitives under normal uncertainty")
      .def_property_readonly(
          "torsion_dropped", [](const RegionFamily& f) { return f.visit([](const auto& r) { return r.torsion_dropped; }); },
          "bool: under normal uncertainty with soft fingers, the force primitives only")
      .def_property_readonly(
          "mu", [](const RegionFamily& f) { return f.visit([](const auto& r) { return fraction(r.mu); }); },
          "friction coefficient used (Fraction)")
      .def_property_readonly(
          "dp", [](const RegionFamily& f) { return f.visit([](const auto& r) { return fraction(r.dp); }); },
          "position uncertainty used in the zone tests (Fraction)")
      .def_property_readonly(
          "start",
          [](const RegionFamily& f) {
            return f.visit([&](const auto& r) { return make_quality(r.start, f.start_wrenches, f.arithmetic); });
          },
          "the starting grasp under this mu")
      .def_property_readonly(
          "regions", [](const RegionFamily& f) { return f.visit([](const auto& r) { return index_arrays(r.regions); }); },
          "one int64 array of point indices per contact, start first")
      .def_property_readonly("region_sizes",
                             [](const RegionFamily& f) {
                               return f.visit([](const auto& r) {
                                 std::vector<std::size_t> n;
                                 for (const auto& region : r.regions) n.push_back(region.size());
                                 return n;
                               });
                             })
      .def_property_readonly("empty_reasons",
                             [](const RegionFamily& f) { return f.visit([](const auto& r) { return r.empty_reasons; }); })
      .def_property_readonly("empty", [](const RegionFamily& f) { return f.visit([](const auto& r) { return r.empty(); }); })
      .def_property_readonly("points_tested", &growth_total<&cg::GrowthStats::points_tested>)
      .def_property_readonly("points_skipped", &growth_total<&cg::GrowthStats::points_skipped>)
      .def_property_readonly("seconds_hull",
                             [](const RegionFamily& f) { return f.visit([](const auto& r) { return r.seconds_hull; }); })
      .def_property_readonly("seconds_growing",
                             [](const RegionFamily& f) { return f.visit([](const auto& r) { return r.seconds_growing; }); })
      .def_property_readonly(
          "zones",
          [](const RegionFamily& f) {
            return f.visit([](const auto& r) { return r.zones ? zones_object(*r.zones) : py::object(py::none()); });
          },
          "list: per contact, dict(facets=[dict(index, normal, offset)], primitive_zones, zone_primitive, "
          "threshold_squared, rule), or None when the start grasp fails under this mu")
      .def("__repr__", [](const RegionFamily& f) {
        return f.visit([](const auto& r) {
          std::string s = "RegionSet(" + r.kind + (r.certified ? ", certified" : "") + ", sizes [";
          for (std::size_t i = 0; i < r.regions.size(); ++i) s += (i ? ", " : "") + std::to_string(r.regions[i].size());
          return s + "])";
        });
      });
  py::class_<Icr>(m, "IcrResult", "Independent contact regions (Algorithm 1).")
      .def_property_readonly("arithmetic", [](const Icr& r) { return cg::to_string(r.arithmetic); },
                             "str: 'filtered', 'exact' or 'float'")
      .def_property_readonly("certified", [](const Icr& r) { return r.visit([](const auto& x) { return x.certified().certified; }); },
                             "bool: the regions in `regions` are certified")
      .def_readonly("threads", &Icr::threads, "threads growing the regions (0: all cores)")
      .def_property_readonly("filter", [](const Icr& r) { return r.visit([](const auto& x) { return x.filter; }); },
                             "FilterStats: the hulls' and the closures' filter counts (filtered mode)")
      .def_readonly("contacts", &Icr::contacts)
      .def_property_readonly(
          "start", [](const Icr& r) { return r.visit([&](const auto& x) { return make_quality(x.start, r.start_wrenches, r.arithmetic); }); },
          "the starting grasp (nominal)")
      .def_property_readonly("q_s", [](const Icr& r) { return r.visit([](const auto& x) { return x.qs; }); })
      .def_property_readonly("q_r", [](const Icr& r) { return r.visit([](const auto& x) { return x.qr; }); })
      .def_property_readonly("q_s_squared", [](const Icr& r) { return r.squared(true); },
                             "Fraction (float mode: float, as Quality.quality_squared)")
      .def_property_readonly("q_r_squared", [](const Icr& r) { return r.squared(false); },
                             "Fraction (float mode: float, as Quality.quality_squared)")
      .def_property_readonly("mu_min",
                             [](const Icr& r) { return r.visit([](const auto& x) { return optional_fraction(x.mu_min); }); },
                             "Fraction or None")
      .def_property_readonly("mu_max",
                             [](const Icr& r) { return r.visit([](const auto& x) { return optional_fraction(x.mu_max); }); },
                             "Fraction or None")
      .def_property_readonly("nominal", [](const Icr& r) {
        return r.visit([&](const auto& x) { return RegionFamily{x.nominal, r.start_wrenches, r.arithmetic}; });
      })
      .def_property_readonly(
          "minimal", [](const Icr& r) { return r.visit([&](const auto& x) { return r.family(x.minimal); }); },
          "RegionSet under uncertainty, else None")
      .def_property_readonly(
          "maximal", [](const Icr& r) { return r.visit([&](const auto& x) { return r.family(x.maximal); }); },
          "RegionSet under normal uncertainty (not certified), else None")
      .def_property_readonly("regions_kind",
                             [](const Icr& r) { return r.visit([](const auto& x) { return x.certified().kind; }); })
      .def_property_readonly(
          "regions", [](const Icr& r) { return r.visit([](const auto& x) { return index_arrays(x.certified().regions); }); },
          "List[numpy.ndarray]: the certified regions, minimal under uncertainty, nominal otherwise")
      .def_property_readonly("nominal_regions",
                             [](const Icr& r) { return r.visit([](const auto& x) { return index_arrays(x.nominal.regions); }); })
      .def_property_readonly("minimal_regions",
                             [](const Icr& r) {
                               return r.visit([](const auto& x) {
                                 return x.minimal ? py::object(index_arrays(x.minimal->regions)) : py::object(py::none());
                               });
                             })
      .def_property_readonly("maximal_regions",
                             [](const Icr& r) {
                               return r.visit([](const auto& x) {
                                 return x.maximal ? py::object(index_arrays(x.maximal->regions)) : py::object(py::none());
                               });
                             })
      .def_property_readonly("region_sizes",
                             [](const Icr& r) {
                               return r.visit([](const auto& x) {
                                 std::vector<std::size_t> s;
                                 for (const auto& region : x.certified().regions) s.push_back(region.size());
                                 return s;
                               });
                             })
      .def("__repr__", [](const Icr& r) {
        return r.visit([](const auto& x) {
          std::string s = "IcrResult(q_s=" + cg::format_double(x.qs) + ", q_r=" + cg::format_double(x.qr) + ", " +
                          x.certified().kind + " regions [";
          const auto& regions = x.certified().regions;
          for (std::size_t i = 0; i < regions.size(); ++i) s += (i ? ", " : "") + std::to_string(regions[i].size());
          return s + "])";
        });
      });
  m.def(
      "independent_contact_regions",
      [](const cg::GraspObject& object, const std::vector<int>& contacts, const cg::ContactModel& model,
         py::object alpha, py::object qr, const std::string& rule, py::object kappa, py::object theta, py::object dp,
         const std::string& arith, int threads, py::object progress, py::object task_wrenches) {
        cg::IcrSettings s{model, contacts, optional_exact(alpha, "alpha"), optional_exact(qr, "qr"),
                          cg::parse_inclusion_rule(rule), {}};
        if (!task_wrenches.is_none()) s.task = cg::read_task_wrench_file(py::str(task_wrenches));
        s.uncertainty.kappa = to_exact(kappa, "kappa");
        s.uncertainty.theta_degrees = to_exact(theta, "normal-uncertainty");
        s.uncertainty.dp = to_exact(dp, "position-uncertainty");
        s.arithmetic = cg::parse_arithmetic(arith);
        s.threads = threads;
        const std::size_t start_wrenches =
            s.contacts.size() * static_cast<std::size_t>(s.model.primitives_per_contact());
        if (cg::is_certified(s.arithmetic)) {
          return Icr{interruptible([&](const cg::RunControl& c) { return cg::independent_contact_regions<Exact>(object, s, c); },
                                   progress),
                     s.threads, s.contacts, start_wrenches, s.arithmetic};
        }
        return Icr{interruptible([&](const cg::RunControl& c) { return cg::independent_contact_regions<Float>(object, s, c); },
                                 progress),
                   s.threads, s.contacts, start_wrenches, s.arithmetic};
      },
      py::arg("object"), py::arg("contacts"), py::arg("model"), py::kw_only(), py::arg("alpha") = py::none(),
      py::arg("qr") = py::none(), py::arg("rule") = "primitive", py::arg("kappa") = 1, py::arg("theta") = 0,
      py::arg("dp") = 0, py::arg("arith") = "filtered", py::arg("threads") = 0, py::arg("progress") = py::none(),
      py::arg("task_wrenches") = py::none(),
      "ICRs around the starting grasp `contacts` (paper Algorithm 1, as `certgrasp icr`): exactly one of alpha "
      "(Q_r = alpha Q_s, 0 < alpha <= 1), qr (absolute Q_r) or task_wrenches (a task wrench file, as "
      "--task-wrenches); rule 'primitive', 'paper' or 'lp'; friction "
      "uncertainty kappa >= 1 (mu_min = mu / kappa, eq. 3); normal uncertainty theta (degrees); position "
      "uncertainty dp (mesh units, eqs. 8-9); arith 'filtered' (default), 'exact' or 'float'; threads growing the "
      "regions side by side (0: all cores, 1: serial; the same regions). progress(stage, done, total) is called "
      "during the computation (stages 'nominal region 1', ...); Ctrl-C interrupts it.");

  // Grasp synthesis.
  py::class_<SynthGrasp>(m, "SynthesizedGrasp", "A locally optimal force-closure grasp found by synthesize().")
      .def_property_readonly("contacts", [](const SynthGrasp& g) { return index_array(g.grasp.contacts); },
                             "point indices, ascending")
      .def_property_readonly("float_quality", [](const SynthGrasp& g) { return g.grasp.float_quality; })
      .def_property_readonly("closure", &SynthGrasp::quality,
                             "Quality: the grasp's answer in the search's arithmetic (certified unless 'float')")
      .def_property_readonly("exact", &SynthGrasp::exact,
                             "Optional[Quality]: exact status and Q^2 (certified); None in float arithmetic")
      .def_property_readonly("certified", [](const SynthGrasp& g) { return cg::is_certified(g.arithmetic); },
                             "bool: status and quality are certified (not in float arithmetic)")
      .def_property_readonly("status", [](const SynthGrasp& g) { return g.quality().status(); },
                             "str: 'interior' for a returned grasp")
      .def_property_readonly("quality", [](const SynthGrasp& g) { return g.quality().quality(); },
                             "float: Ferrari-Canny Q (the double nearest the exact one when certified)")
      .def_property_readonly("quality_squared",
                             [](const SynthGrasp& g) -> py::object {
                               if (!cg::is_certified(g.arithmetic)) return py::none();
                               return fraction(g.grasp.exact.quality_squared);
                             },
                             "Optional[fractions.Fraction]: exact Q^2; None in float arithmetic")
      .def_property_readonly("rank", [](const SynthGrasp& g) { return g.quality().rank(); })
      .def_property_readonly("facets", [](const SynthGrasp& g) { return g.quality().facets(); })
      .def_property_readonly("local_optimum_verified", [](const SynthGrasp& g) { return g.grasp.local_optimum_verified; })
      .def_property_readonly("mu_effective", [](const SynthGrasp& g) { return fraction(g.grasp.mu_effective); })
      .def_property_readonly("restart", [](const SynthGrasp& g) { return g.grasp.restart; })
      .def_property_readonly("neighbour_moves_checked",
                             [](const SynthGrasp& g) { return g.grasp.neighbour_moves_checked; })
      .def_property_readonly("refinements", [](const SynthGrasp& g) { return g.grasp.refinements; })
      .def_property_readonly("region_sizes", [](const SynthGrasp& g) { return g.grasp.region_sizes; },
                             "the sizes of the certified regions of this start (ICR objectives; else empty)")
      .def_property_readonly("region_total", [](const SynthGrasp& g) { return g.grasp.region_total; })
      .def_property_readonly("region_min", [](const SynthGrasp& g) { return g.grasp.region_min; })
      .def_property_readonly("region_note", [](const SynthGrasp& g) { return g.grasp.region_note; })
      .def("__repr__", [](const SynthGrasp& g) {
        return "SynthesizedGrasp(contacts=" + py::repr(py::cast(g.grasp.contacts)).cast<std::string>() +
               (cg::is_certified(g.arithmetic)
                    ? ", quality_squared=" + py::repr(fraction(g.grasp.exact.quality_squared)).cast<std::string>()
                    : ", float_quality=" + py::repr(py::float_(g.grasp.float_quality)).cast<std::string>()) +
               ")";
      });
  py::class_<Synthesis>(m, "SynthesisResult", "Result of synthesize().")
      .def_property_readonly("grasps",
                             [](const Synthesis& s) {
                               py::list out;
                               for (const auto& g : s.result.grasps)
                                 out.append(py::cast(SynthGrasp{g, s.primitives_per_contact, s.arithmetic}));
                               return out;
                             },
                             "best first (by exact Q^2; by float Q in float arithmetic)")
      .def_property_readonly("arithmetic", [](const Synthesis& s) { return cg::to_string(s.arithmetic); },
                             "str: the arithmetic of the returned grasps, 'filtered', 'exact' or 'float'")
      .def_property_readonly("filter", [](const Synthesis& s) { return s.result.filter; },
                             "FilterStats: the filter's counts (filtered certification)")
      .def_property_readonly("evaluations", [](const Synthesis& s) { return s.result.evaluations; })
      .def_property_readonly("hull_failures", [](const Synthesis& s) { return s.result.hull_failures; })
      .def_property_readonly("exact_evaluations", [](const Synthesis& s) { return s.result.exact_evaluations; })
      .def_property_readonly("moves", [](const Synthesis& s) { return s.result.moves; })
      .def_property_readonly("restarts_done", [](const Synthesis& s) { return s.result.restarts_done; })
      .def_property_readonly("local_optima", [](const Synthesis& s) { return s.result.local_optima; })
      .def_property_readonly("budget_exhausted", [](const Synthesis& s) { return s.result.budget_exhausted; })
      .def_property_readonly("seconds", [](const Synthesis& s) { return s.result.seconds; })
      .def_property_readonly("message", [](const Synthesis& s) { return s.result.message; });
  m.def(
      "synthesize",
      [](const cg::GraspObject& object, const cg::ContactModel& model, int fingers, std::uint64_t seed, int restarts,
         int max_iterations, int move_radius, double time_budget, int best, int min_spacing,
         std::optional<std::vector<int>> initial, bool verify_local_optimum, const std::string& arith,
         const std::string& objective, py::object icr_alpha, py::object icr_qr, int candidates, py::object progress) {
        cg::SynthesisSettings s{.model = model,
                                      .fingers = fingers,
                                      .seed = seed,
                                      .restarts = restarts,
                                      .max_iterations = max_iterations,
                                      .move_radius = move_radius,
                                      .time_budget_seconds = time_budget,
                                      .best = best,
                                      .min_spacing = min_spacing,
                                      .initial = initial.value_or(std::vector<int>{}),
                                      .verify_local_optimum = verify_local_optimum,
                                      .arithmetic = cg::parse_arithmetic(arith)};
        s.objective.objective = cg::parse_synthesis_objective(objective);
        s.objective.alpha = optional_exact(icr_alpha, "icr_alpha");
        s.objective.qr = optional_exact(icr_qr, "icr_qr");
        s.objective.candidates = candidates;
        if (s.objective.objective == cg::SynthesisObjective::quality && (s.objective.alpha || s.objective.qr))
          throw cg::InputError("objective", objective, "icr_alpha and icr_qr set an ICR objective");
        if (s.objective.objective != cg::SynthesisObjective::quality && !s.objective.alpha && !s.objective.qr)
          s.objective.alpha = Exact(1, 2);
        // Called by the search on its worker thread: takes the GIL and forwards.
        cg::SynthesisProgress callback;
        if (!progress.is_none())
          callback = [&progress](int restart, int iteration, double best_q) {
            py::gil_scoped_acquire gil;
            progress(restart, iteration, best_q);
          };
        return Synthesis{
            interruptible([&](const cg::RunControl& control) { return cg::synthesize(object, s, callback, control); }),
            s.arithmetic, model.primitives_per_contact()};
      },
      py::arg("object"), py::arg("model"), py::arg("fingers"), py::kw_only(), py::arg("seed") = 1,
      py::arg("restarts") = 8, py::arg("max_iterations") = 200, py::arg("move_radius") = 0,
      py::arg("time_budget") = 0.0, py::arg("best") = 1,
      py::arg("min_spacing") = 0, py::arg("initial") = py::none(), py::arg("verify_local_optimum") = true,
      py::arg("arith") = "filtered", py::arg("objective") = "quality", py::arg("icr_alpha") = py::none(),
      py::arg("icr_qr") = py::none(), py::arg("candidates") = 8, py::arg("progress") = py::none(),
      "Locally optimal force-closure grasps by hill climbing with random restarts (float search, exact "
      "certification of the returned grasps with arith 'filtered' or 'exact'; 'float' keeps their float answers, "
      "not certified). objective 'icr-total' or 'icr-min' ranks the `candidates` best-Q certified local optima by "
      "the size of their certified regions (Q_r = icr_alpha Q_s, default 1/2, or the absolute icr_qr). "
      "progress(restart, iteration, best_q) is called during the search; Ctrl-C interrupts it.");
}
