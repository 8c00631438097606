// SPDX-License-Identifier: MIT
// pcdgen runtime (runtime/LICENSE): MIT, so that it can ship in a robot's firmware.
#pragma once
// The Python extension of one generated system (pybind11): `pcdgen.compile(spec)` compiles
//   PYBIND11_MODULE(<name>, m) { pcdgen::bind_system<Model>(m); }
// (templates/python_module.cpp.mustache). simulate() runs pcdgen::simulate with the CLI
// simulator's defaults and options (simulator_options.hpp: keyword t_final is --t-final), records
// every sample into preallocated NumPy arrays (the CSV's columns, no CSV written) and returns
// them with the summary of simulation_json.hpp. Bad input raises ValueError (docs/python.md).
#include "pcdgen/runtime.hpp"  // first: it configures Eigen

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "pcdgen/simulation.hpp"
#include "pcdgen/simulation_json.hpp"
#include "pcdgen/simulator_main.hpp"
#include "pcdgen/simulator_options.hpp"

namespace pcdgen {

namespace py = pybind11;

// The most a simulate() call may preallocate for its recording, checked before allocating.
inline constexpr double max_recording_bytes = 4.0 * (1 << 30);

// One row per logged sample into NumPy arrays allocated before the run (samples = the loop's
// count, floor(t_final/period) + 1), so the run itself neither allocates nor needs the GIL. Like
// CsvLogger's FILE*, the arrays are written through a const logger: the row counter is mutable.
template <class Model>
class RecordingLogger {
 public:
  // The recorded columns and their widths (0: one value per row); the θ̂ of the adaptive PBVC
  // when the spec marks uncertain parameters.
  static std::vector<std::pair<const char*, int>> layout() {
    std::vector<std::pair<const char*, int>> out = {
        {"t", 0},          {"q", Model::n},  {"dq", Model::n},     {"v", Model::nv},     {"nu_s", Model::nu},
        {"phi_s", 0},      {"kappa_s", 0},   {"V_s", 0},           {"us", Model::nu},    {"ur", Model::nr},
        {"tau", Model::n}, {"u", Model::ni}, {"u_cmd", Model::ni}, {"omega", Model::ni}, {"sliding", 0}};
    if constexpr (Model::uncertain_count > 0) out.push_back({"theta_hat", Model::uncertain_count});
    return out;
  }

  // The bytes one row takes in the arrays (σ is an int column).
  static double row_bytes() {
    double doubles = 0;
    for (const auto& [name, width] : layout()) doubles += width > 0 ? width : 1;
    return doubles * sizeof(double) + sizeof(int);
  }

  explicit RecordingLogger(long capacity) : capacity_(capacity) {
    for (const auto& [name, width] : layout()) add(name, width);
    sigma_ = py::array_t<int>(std::vector<py::ssize_t>{capacity_});
    sigma_data_ = sigma_.mutable_data();
  }

  void header() const {}

  template <class Row>
  void row(const Row& r) const {
    if (rows_ >= capacity_) {  // cannot happen (the capacity is simulate's loop count); never overrun
      overflow_ = true;
      return;
    }
    std::size_t c = 0;
    put(c++, &r.t);
    put(c++, r.q.data());
    put(c++, r.dq.data());
    put(c++, r.v.data());
    put(c++, r.v.data());  // νs: the first nu entries of v
    put(c++, &r.m.phi_s);
    put(c++, &r.m.kappa_s);
    put(c++, &r.m.V_s);
    put(c++, r.c.us.data());
    put(c++, r.c.ur.data());
    put(c++, r.tau.data());
    put(c++, r.c.u.data());
    put(c++, r.u_cmd.data());
    put(c++, r.omega.data());
    put(c++, &r.sliding);
    if constexpr (Model::uncertain_count > 0) put(c++, r.theta_hat.data());
    sigma_data_[rows_] = r.sigma;
    ++rows_;
  }

  long rows() const noexcept { return rows_; }
  bool overflowed() const noexcept { return overflow_; }

  // The columns cut to the rows logged (a run stopped by a fault logs fewer). Needs the GIL.
  py::dict columns() const {
    py::dict out;
    const auto cut = [&](const py::array& a) -> py::object {
      if (rows_ == capacity_) return a;
      return a[py::slice(0, rows_, 1)].attr("copy")();
    };
    for (const Column& c : columns_) out[c.name] = cut(c.array);
    out["sigma"] = cut(sigma_);
    return out;
  }

 private:
  struct Column {
    const char* name;
    int width;  // 0: one value per row (a 1-D array)
    py::array_t<double> array;
    double* data;
  };

  void add(const char* name, int width) {
    std::vector<py::ssize_t> shape{capacity_};
    if (width > 0) shape.push_back(width);
    py::array_t<double> a(shape);
    double* data = a.mutable_data();
    columns_.push_back({name, width, std::move(a), data});
  }

  void put(std::size_t column, const double* values) const {
    const Column& c = columns_[column];
    const int w = c.width > 0 ? c.width : 1;
    double* out = c.data + rows_ * w;
    for (int i = 0; i < w; ++i) out[i] = values[i];
  }

  long capacity_;
  std::vector<Column> columns_;
  py::array_t<int> sigma_;
  int* sigma_data_ = nullptr;
  mutable long rows_ = 0;
  mutable bool overflow_ = false;
};

namespace python_detail {

inline py::list name_list(const auto& names) {
  py::list out;
  for (const char* s : names) out.append(py::str(s));
  return out;
}

template <int N>
py::array_t<double> to_array(const Vec<N>& v) {
  py::array_t<double> a(N);
  for (int i = 0; i < N; ++i) a.mutable_data()[i] = v(i);
  return a;
}

// A 1-D sequence of `size` finite numbers, or ValueError naming `what`.
inline std::vector<double> finite_values(const py::handle& values, std::size_t size, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(values);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1)
    throw py::value_error(what + " must be a 1-D sequence of " + std::to_string(size) + " numbers");
  if (static_cast<std::size_t>(a.size()) != size)
    throw py::value_error(what + " must have " + std::to_string(size) + " entries, got " + std::to_string(a.size()));
  std::vector<double> out(a.data(), a.data() + size);
  for (std::size_t i = 0; i < size; ++i)
    if (!std::isfinite(out[i])) throw py::value_error(what + "[" + std::to_string(i) + "] is not finite");
  return out;
}

// A Python number (not a str, not a bool) as a double; false for anything else.
inline bool number_value(const py::handle& h, double& out) {
  if (!PyNumber_Check(h.ptr()) || PyBool_Check(h.ptr())) return false;
  try {
    out = py::float_(py::reinterpret_borrow<py::object>(h)).cast<double>();
  } catch (const py::error_already_set&) {
    return false;
  }
  return true;
}

// A number as the simulator's parser reads it back exactly (17 significant digits).
inline std::string exact_text(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// simulate()'s keyword arguments through the simulator's option table (simulator_options.hpp),
// so the defaults, names, ranges and messages are the command line's: t_final=5 is --t-final 5,
// realism=False is --no-realism, gain={"ks": 5} is --gain ks=5. Returns the error, or empty.
template <class Model>
std::string parse_keywords(const py::dict& kwargs, SimulatorCommand& c) {
  using Takes = SimulatorOption::Takes;
  const std::vector<SimulatorOption> options = simulator_options(c);
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    const SimulatorOption* option = nullptr;
    for (const auto& o : options)
      if (option_spelling(o.flag, true) == name) option = &o;
    if (!option) return "unknown keyword argument '" + name + "'";
    if (option->not_a_keyword) return "simulate() does not take '" + name + "' (" + option->not_a_keyword + ")";
    const bool is_bool = py::isinstance<py::bool_>(value);
    if (option->takes == Takes::optional_number && is_bool) {
      option->number(value.ptr() == Py_True ? option->preset : 0.0);  // False: off
    } else if (option->takes == Takes::toggle) {
      if (!is_bool) return "'" + name + "' takes True or False, got " + std::string(py::repr(value));
      option->toggle(value.ptr() == Py_True);
    } else if (option->takes == Takes::text) {
      if (!py::isinstance<py::str>(value)) return "'" + name + "' takes a str, got " + std::string(py::repr(value));
      option->text(py::str(value));
    } else if (option->takes == Takes::gain) {
      if (!py::isinstance<py::dict>(value))
        return "'" + name + "' takes a dict {gain name: number}, got " + std::string(py::repr(value));
      for (const auto& [gain, v] : py::reinterpret_borrow<py::dict>(value)) {
        double x = 0;
        if (!py::isinstance<py::str>(gain) || !number_value(v, x))
          return "'" + name + "' takes a dict {gain name: number}, got the entry " + std::string(py::repr(gain)) +
                 ": " + std::string(py::repr(v));
        if (std::string error = add_gain(c, py::str(gain), x, name); !error.empty()) return error;
      }
    } else {
      double v = 0;
      if (is_bool) return "'" + name + "' takes a number, not True or False";
      if (!number_value(value, v)) return "'" + name + "' takes a number, got " + std::string(py::repr(value));
      if (std::string error = set_number_option(*option, v, exact_text(v), name); !error.empty()) return error;
    }
  }
  if (std::string error = finish_simulator_command(c, true); !error.empty()) return error;
  return check_simulator_command<Model>(c, true);
}

}  // namespace python_detail

// The rows a run logs at most (its loop runs k = 0 .. floor(t_final/period + 1e-9), on either
// plant), refused with ValueError when the arrays would exceed max_recording_bytes.
template <class Model>
long recording_rows(const SimulationSettings& settings) {
  const double period = settings.control_period > 0 ? settings.control_period : settings.dt;
  const double count = std::floor(settings.t_final / period + 1e-9) + 1;
  const double bytes = count * RecordingLogger<Model>::row_bytes();
  if (!(bytes <= max_recording_bytes))
    throw py::value_error("t_final / control period gives " + short_number(count) + " samples of " +
                          short_number(RecordingLogger<Model>::row_bytes()) +
                          " bytes: " + short_number(bytes / (1 << 30)) + " GiB of arrays, more than the limit of " +
                          short_number(max_recording_bytes / (1 << 30)) +
                          " GiB; shorten t_final or lengthen control_period");
  return static_cast<long>(count);
}

// A generated system from Python: its parameters and initial state, which can be overridden, and
// the closed-loop simulation.
template <class Model>
class PythonSystem {
 public:
  PythonSystem() { reset(); }

  // The spec's parameters and initial state again.
  void reset() {
    P_ = typename Model::Params{};
    q0_.clear();
    dq0_.clear();
  }

  py::array_t<double> parameters() const {
    py::array_t<double> a(Model::parameter_count);
    typename Model::Params P = P_;
    for (int i = 0; i < Model::parameter_count; ++i) a.mutable_data()[i] = Model::parameter(P, i);
    return a;
  }

  // A sequence of parameter_count values in spec order, or a dict {name: value} for some of them.
  void set_parameters(const py::object& values) { P_ = with_parameters(P_, values); }

  py::array_t<double> q0() const { return python_detail::to_array<Model::n>(initial(P_).q); }
  py::array_t<double> dq0() const { return python_detail::to_array<Model::n>(initial_dq(P_)); }
  void set_q0(const py::object& q) {
    q0_ = q.is_none() ? std::vector<double>{} : python_detail::finite_values(q, Model::n, "q0");
  }
  void set_dq0(const py::object& dq) {
    dq0_ = dq.is_none() ? std::vector<double>{} : python_detail::finite_values(dq, Model::n, "dq0");
  }

  // simulate(controller="pbvc", t_final=..., dt=..., control_period=..., parameters=..., q0=...,
  // dq0=..., any other simulator option by its keyword): the recorded columns and "summary".
  py::dict simulate(const py::kwargs& kwargs) const {
    py::dict options;
    typename Model::Params P = P_;
    std::vector<double> q0 = q0_, dq0 = dq0_;
    double control_period = -1;
    for (const auto& [key, value] : kwargs) {
      const std::string name = py::str(key);
      if (name == "parameters")
        P = with_parameters(P, py::reinterpret_borrow<py::object>(value));
      else if (name == "q0")
        q0 = python_detail::finite_values(value, Model::n, "q0");
      else if (name == "dq0")
        dq0 = python_detail::finite_values(value, Model::n, "dq0");
      else if (name == "control_period") {
        if (!python_detail::number_value(value, control_period) || !(control_period > 0) ||
            !std::isfinite(control_period))
          throw py::value_error("control_period must be a positive number of seconds");
      } else
        options[key] = value;
    }
    if (control_period > 0 && options.contains("rate")) throw py::value_error("give control_period or rate, not both");
    SimulatorCommand c = default_simulator_command<Model>();
    const std::string error = python_detail::parse_keywords<Model>(options, c);
    if (!error.empty()) throw py::value_error(error);
    const bool mujoco = c.plant == "mujoco";
    if (mujoco && !mujoco_run)  // the command line's message, in Python's spelling
      throw py::value_error(!mujoco_missing.empty()
                                ? mujoco_missing
                                : "plant='mujoco' needs the spec's 'plant' block (mjcf:, joints:, actuators:)");
    if (mujoco && !same_parameters(P, typename Model::Params{}))
      throw py::value_error(
          "plant='mujoco' runs the spec's parameters: the plant's physics is its MJCF, and other parameters would "
          "change only the controller's model");
    SimulationSettings& settings = c.settings;
    if (control_period > 0) settings.control_period = control_period;
    settings.progress = false;

    typename Model::Gains G;
    Model::controller_gains(G, gain_set(settings.controller));
    if (const std::string gain_error = apply_gains<Model>(c, G, true); !gain_error.empty())
      throw py::value_error(gain_error);
    State<Model> x;
    Vec<Model::n> dq;
    Model::initial_state(P, G, x.q, dq);
    if (!q0.empty()) x.q = Eigen::Map<const Vec<Model::n>>(q0.data());
    if (!dq0.empty()) dq = Eigen::Map<const Vec<Model::n>>(dq0.data());
    if (!admissible_velocity<Model>(P, dq, x))
      throw py::value_error("the initial velocity dq0 violates the constraint (it is not in D(q0))");
    const long rows = recording_rows<Model>(settings);
    if (mujoco) return mujoco_run(P, G, x.q, dq, c, spec_file, rows);

    const RecordingLogger<Model> log(rows);
    SimulationSummary summary;
    {
      py::gil_scoped_release release;  // the run touches no Python object
      summary = pcdgen::simulate<Model>(P, G, x, settings, log);
    }
    if (log.overflowed()) throw std::logic_error("pcdgen: more samples than simulate's loop count");
    py::dict out = log.columns();
    const py::object loads = py::module_::import("json").attr("loads");
    py::dict s = loads(summary_json<Model>(summary, settings, c.controller).dump());
    out["summary"] = s;
    return out;
  }

 private:
  static typename Model::Params with_parameters(typename Model::Params P, const py::object& values) {
    if (py::isinstance<py::dict>(values)) {
      for (const auto& [key, value] : py::reinterpret_borrow<py::dict>(values)) {
        const std::string name = py::str(key);
        const int i = Model::parameter_index(name);
        if (i < 0) {
          std::string known;
          for (const char* spelling : Model::parameter_names)
            known += (known.empty() ? "" : ", ") + std::string(spelling);
          throw py::value_error("unknown parameter '" + name + "' (the parameters are " + known + ")");
        }
        double v = 0;
        if (!python_detail::number_value(value, v) || !std::isfinite(v))
          throw py::value_error("parameter '" + name + "' must be a finite number");
        Model::parameter(P, i) = v;
      }
      return P;
    }
    const std::vector<double> v = python_detail::finite_values(values, Model::parameter_count, "parameters");
    for (int i = 0; i < Model::parameter_count; ++i) Model::parameter(P, i) = v[i];
    return P;
  }

  State<Model> initial(const typename Model::Params& P) const {
    typename Model::Gains G;
    State<Model> x;
    Vec<Model::n> dq;
    Model::initial_state(P, G, x.q, dq);
    if (!q0_.empty()) x.q = Eigen::Map<const Vec<Model::n>>(q0_.data());
    return x;
  }

  Vec<Model::n> initial_dq(const typename Model::Params& P) const {
    typename Model::Gains G;
    Vec<Model::n> q, dq;
    Model::initial_state(P, G, q, dq);
    if (!dq0_.empty()) dq = Eigen::Map<const Vec<Model::n>>(dq0_.data());
    return dq;
  }

  static bool same_parameters(const typename Model::Params& a, const typename Model::Params& b) {
    typename Model::Params x = a, y = b;
    for (int i = 0; i < Model::parameter_count; ++i)
      if (!(Model::parameter(x, i) == Model::parameter(y, i))) return false;
    return true;
  }

  typename Model::Params P_;
  std::vector<double> q0_, dq0_;  // empty: the spec's

 public:
  // simulate(plant="mujoco"): set by bind_mujoco_system (python_mujoco.hpp) for a spec with a
  // plant block, empty otherwise. Its arguments: the controller's parameters and gains, (q0, q̇0),
  // the parsed options, the spec compile() was given (where the MJCF is found) and the rows to record.
  using MujocoRun =
      std::function<py::dict(const typename Model::Params&, const typename Model::Gains&, const Vec<Model::n>&,
                             const Vec<Model::n>&, const SimulatorCommand&, const std::string&, long)>;
  static inline MujocoRun mujoco_run;
  static inline std::string spec_file;       // module._set_spec_file(path, missing), by compile()
  static inline std::string mujoco_missing;  // why the module was built without MuJoCo, if it was
};

// The module of one generated system: its names and sizes, the spec's defaults, the System class,
// and simulate() on a fresh System (the spec's parameters and initial state).
template <class Model>
void bind_system(py::module_& m) {
  using System = PythonSystem<Model>;
  namespace d = python_detail;
  m.doc() = std::string("pcdgen: the generated system ") + Model::name + " (docs/python.md)";
  m.attr("name") = Model::name;
  m.attr("spec_hash") = Model::spec_hash;
  m.attr("runtime_version") = PCDGEN_RUNTIME_VERSION;
  m.attr("n") = Model::n;
  m.attr("ns") = Model::ns;
  m.attr("nr") = Model::nr;
  m.attr("p") = Model::p;
  m.attr("nu") = Model::nu;
  m.attr("nv") = Model::nv;
  m.attr("ni") = Model::ni;
  m.attr("coordinate_names") = d::name_list(Model::coordinate_names);
  m.attr("velocity_names") = d::name_list(Model::velocity_names);
  m.attr("input_names") = d::name_list(Model::input_names);
  m.attr("parameter_names") = d::name_list(Model::parameter_names);
  m.attr("gain_names") = d::name_list(Model::gain_names);
  py::list uncertain;  // Sec. IV-D: the parameters the spec marks uncertain, in theta_hat's order
  for (int k = 0; k < Model::uncertain_count; ++k)
    uncertain.append(Model::parameter_names[Model::uncertain_parameters[k]]);
  m.attr("uncertain_parameter_names") = uncertain;
  py::list spread;  // what realism's parameter_spread perturbs (the spec's `spread: false` ones are not)
  for (int i = 0; i < Model::parameter_count; ++i)
    if (Model::parameter_spread[static_cast<std::size_t>(i)]) spread.append(Model::parameter_names[i]);
  m.attr("spread_parameter_names") = spread;
  m.attr("uncertainty_available") = Model::uncertainty_available;
  m.attr("uncertainty_note") = Model::uncertainty_note;
  const System defaults;
  m.attr("default_parameters") = defaults.parameters();
  m.attr("default_q0") = defaults.q0();
  m.attr("default_dq0") = defaults.dq0();
  const SimulatorCommand c = default_simulator_command<Model>();
  py::dict settings;
  settings["t_final"] = c.settings.t_final;
  settings["dt"] = c.settings.dt;
  settings["control_period"] = c.settings.control_period > 0 ? c.settings.control_period : c.settings.dt;
  settings["realism"] = c.settings.realism.enabled;
  m.attr("default_settings") = settings;

  py::class_<System>(m, "System", py::module_local())
      .def(py::init<>())
      .def("reset", &System::reset, "The spec's parameters and initial state again.")
      .def_property("parameters", &System::parameters, &System::set_parameters,
                    "The physical parameters in spec order (parameter_names); set a sequence or a dict.")
      .def_property("q0", &System::q0, &System::set_q0, "The initial configuration (None: the spec's).")
      .def_property("dq0", &System::dq0, &System::set_dq0, "The initial velocity q̇0, in D(q0) (None: the spec's).")
      .def("simulate", &System::simulate, "The closed loop; returns the recorded columns and 'summary'.");
  m.def(
      "_set_spec_file",
      [](const std::string& path, const std::string& missing) {
        System::spec_file = path;
        System::mujoco_missing = System::mujoco_run ? std::string() : missing;
      },
      "compile() names the spec here: simulate(plant='mujoco') finds the MJCF relative to its folder; `missing`: "
      "why MuJoCo was not compiled in, when it was not.");
  m.attr("has_mujoco_plant") = static_cast<bool>(System::mujoco_run);
  m.def(
      "simulate", [](const py::kwargs& kwargs) { return System().simulate(kwargs); },
      "simulate() on the spec's parameters and initial state (System().simulate).");
}

}  // namespace pcdgen
