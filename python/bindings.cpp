// sandglass._sandglass: the engine in-process for Python (python/sandglass/ is the interface users
// import; this module is its native half). Runs release the GIL; Ctrl-C during a run or a step
// stops it as the command line does (a checkpoint, then KeyboardInterrupt in Python). Errors
// become sandglass.InputError / sandglass.RunError (python/sandglass/_errors.py).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "sandglass/core/error.hpp"
#include "sandglass/io/checkpoint.hpp"
#include "sandglass/io/overrides.hpp"
#include "sandglass/run/load_case.hpp"
#include "sandglass/run/run_file.hpp"
#include "sandglass/run/runner.hpp"
#include "sandglass/run/simulation.hpp"
#include "sandglass/study/command.hpp"
#include "sandglass/version.hpp"

namespace py = pybind11;

namespace {

static_assert(sizeof(sg::Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");

// Set by SIGINT while a run holds it (the only global: a signal handler can reach nothing else).
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_sigint(int sig) {
  g_stop = sig;
}

// While a run or a step works without the GIL, SIGINT sets g_stop (the engine checks it every
// step) instead of Python's handler, which could not run before the step returns; the old handler
// comes back afterwards. Only on the main thread, where Python delivers signals.
class SigintScope {
 public:
  explicit SigintScope(bool active) : active_(active) {
    g_stop = 0;
    if (!active_) return;
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_);
  }
  ~SigintScope() {
    if (active_) sigaction(SIGINT, &old_, nullptr);
  }
  SigintScope(const SigintScope&) = delete;
  SigintScope& operator=(const SigintScope&) = delete;

 private:
  bool active_;
  struct sigaction old_ {};
};

// The interpreter's main thread, read when the module is imported.
unsigned long g_main_thread = 0;

bool on_main_thread() {
  return PyThread_get_thread_ident() == g_main_thread;
}

[[noreturn]] void raise_keyboard_interrupt() {
  g_stop = 0;
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw py::error_already_set();
}

std::vector<sg::Override> overrides_of(const std::vector<std::string>& sets) {
  std::vector<sg::Override> out;
  for (const std::string& s : sets) out.push_back(sg::parse_override(s));
  return out;
}

sg::Case load_case(const std::string& path, const std::vector<std::string>& sets) {
  const auto o = overrides_of(sets);
  return path.empty() ? sg::load_case_text(sg::default_case_text(), "<built-in default case>", ".", o)
                      : sg::load_case_file(path, o);
}

// A read-only NumPy view of a vector's storage, kept alive by owner.
template <class T>
py::array view(const std::vector<T>& v, py::handle owner) {
  py::array a;
  if constexpr (std::is_same_v<T, sg::Vec3>)
    a = py::array_t<double>({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}},
                            {static_cast<py::ssize_t>(sizeof(sg::Vec3)),
                             static_cast<py::ssize_t>(sizeof(double))},
                            reinterpret_cast<const double*>(v.data()), owner);
  else
    a = py::array_t<T>({static_cast<py::ssize_t>(v.size())}, {static_cast<py::ssize_t>(sizeof(T))},
                       v.data(), owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

std::vector<sg::Vec3> rows_of(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                              const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(std::string(what) + ": an (N, 3) array is needed");
  std::vector<sg::Vec3> out(static_cast<size_t>(a.shape(0)));
  std::copy_n(a.data(), 3 * out.size(), reinterpret_cast<double*>(out.data()));
  return out;
}

// The particles of a state as arrays sorted by id (copies).
py::dict particle_arrays(const sg::Particles& p) {
  std::vector<size_t> order(p.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p.id[a] < p.id[b]; });
  const auto n = static_cast<py::ssize_t>(p.size());
  py::array_t<int64_t> id(n);
  py::array_t<double> x({n, py::ssize_t{3}}), v({n, py::ssize_t{3}}), w({n, py::ssize_t{3}});
  py::array_t<double> r(n);
  py::array_t<int32_t> mat(n);
  auto pid = id.mutable_unchecked<1>();
  auto px = x.mutable_unchecked<2>(), pv = v.mutable_unchecked<2>(), pw = w.mutable_unchecked<2>();
  auto pr = r.mutable_unchecked<1>();
  auto pm = mat.mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < n; ++k) {
    const size_t q = order[static_cast<size_t>(k)];
    pid(k) = p.id[q];
    const sg::Vec3 a = p.x[q], b = p.v[q], c = p.w[q];
    px(k, 0) = a.x, px(k, 1) = a.y, px(k, 2) = a.z;
    pv(k, 0) = b.x, pv(k, 1) = b.y, pv(k, 2) = b.z;
    pw(k, 0) = c.x, pw(k, 1) = c.y, pw(k, 2) = c.z;
    pr(k) = p.radius[q];
    pm(k) = p.material[q];
  }
  py::dict d;
  d["id"] = id, d["position"] = x, d["velocity"] = v, d["angular_velocity"] = w;
  d["radius"] = r, d["material"] = mat;
  return d;
}

// A live run: the case it runs (a copy of the user's, or the checkpoint's) and the Simulation.
struct PySimulation {
  std::unique_ptr<sg::Case> c;
  std::unique_ptr<sg::Simulation> sim;
  sg::RunOptions options;

  int64_t advance(int64_t n, bool until, double t) {
    int64_t taken = 0;
    {
      SigintScope scope(on_main_thread());
      py::gil_scoped_release release;
      taken = until ? sim->advance_to(t) : sim->advance(n);
    }
    if (sim->interrupted()) raise_keyboard_interrupt();
    return taken;
  }
};

sg::RunOptions run_options(int threads, bool quiet, const std::string& out) {
  sg::RunOptions o;
  o.threads = threads;
  o.progress = !quiet;
  o.out_dir = out;
  o.stop = &g_stop;
  return o;
}

void set_error(const char* name, const std::string& msg, py::dict kw) {
  py::object cls = py::module_::import("sandglass._errors").attr(name);
  py::object inst = cls(msg, **kw);
  PyErr_SetObject(cls.ptr(), inst.ptr());
}

}  // namespace

PYBIND11_MODULE(_sandglass, m) {
  m.doc() = "sandglass engine bindings (use the sandglass package, not this module)";
  m.attr("version") = sg::kVersion;
  g_main_thread = py::module_::import("threading")
                      .attr("main_thread")()
                      .attr("ident")
                      .cast<unsigned long>();

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sg::InputError& e) {
      py::dict kw;
      kw["file"] = e.file(), kw["line"] = e.line(), kw["key"] = e.key(), kw["reason"] = e.reason();
      set_error("InputError", e.what(), kw);
    } catch (const sg::RunError& e) {
      set_error("RunError", e.what(), py::dict());
    }
  });

  py::class_<sg::Case>(m, "Case")
      .def_property_readonly("file", [](const sg::Case& c) { return c.file; })
      .def_property_readonly("text", [](const sg::Case& c) { return c.text; })
      .def_property_readonly("base_dir", [](const sg::Case& c) { return c.base_dir; })
      .def_property_readonly("n_particles", [](const sg::Case& c) { return c.state.particles.size(); })
      .def_property_readonly("n_walls", [](const sg::Case& c) { return c.model.walls.size(); })
      .def_property_readonly("time_step", [](const sg::Case& c) { return c.model.dt; })
      .def_property_readonly("end_time", [](const sg::Case& c) { return c.model.t_end; })
      .def_property_readonly("n_phases", [](const sg::Case& c) { return c.phases.size(); })
      .def_property_readonly("output_directory",
                             [](const sg::Case& c) { return sg::output_directory(c, {}); })
      .def_property_readonly("gravity",
                             [](const sg::Case& c) {
                               const sg::Vec3 g = c.model.gravity;
                               return py::make_tuple(g.x, g.y, g.z);
                             })
      .def("particles", [](const sg::Case& c) { return particle_arrays(c.state.particles); });

  m.def("load_case", &load_case, py::arg("path"), py::arg("sets"));
  m.def(
      "expand",
      [](const std::string& path, const std::vector<std::string>& sets) {
        return sg::expand_case_file(path, overrides_of(sets));
      },
      py::arg("path"), py::arg("sets"));

  m.def(
      "run_file",
      [](const std::string& path, const std::vector<std::string>& sets, const std::string& out,
         int threads, bool quiet) {
        const auto o = overrides_of(sets);
        sg::FileRunResult r;
        {
          SigintScope scope(on_main_thread());
          py::gil_scoped_release release;
          r = sg::run_file(path, o, run_options(threads, quiet, out), !quiet);
        }
        if (r.status == "interrupted") raise_keyboard_interrupt();
        return py::make_tuple(r.directory, r.status);
      },
      py::arg("path"), py::arg("sets"), py::arg("out"), py::arg("threads"), py::arg("quiet"));

  m.def(
      "read_checkpoint",
      [](const std::string& dir) {
        const sg::Checkpoint k = sg::read_checkpoint(dir + "/" + sg::kCheckpointFile);
        py::dict d = particle_arrays(k.state.particles);
        d["time"] = k.state.time;
        d["step"] = k.state.step;
        return d;
      },
      py::arg("dir"));

  m.def(
      "study",
      [](const std::string& path, const std::string& out, int workers, const std::string& engine,
         bool quiet, bool dry_run) {
        sg::study::StudyCommand cmd;
        cmd.study_file = path;
        cmd.out_dir = out;
        cmd.workers = workers;
        cmd.engine = engine;
        cmd.quiet = quiet;
        cmd.dry_run = dry_run;
        cmd.stop = &g_stop;
        std::string error;
        cmd.error = &error;
        int rc = 0;
        {
          SigintScope scope(on_main_thread());
          py::gil_scoped_release release;
          rc = sg::study::study_command(cmd);
        }
        if (rc >= 128) raise_keyboard_interrupt();
        return py::make_tuple(rc, error);
      },
      py::arg("path"), py::arg("out"), py::arg("workers"), py::arg("engine"), py::arg("quiet"),
      py::arg("dry_run"));

  py::class_<PySimulation>(m, "Simulation")
      .def(py::init([](const sg::Case& c, const std::string& out, int threads, bool quiet) {
             auto s = std::make_unique<PySimulation>();
             s->c = std::make_unique<sg::Case>(c);
             s->options = run_options(threads, quiet, out);
             {
               py::gil_scoped_release release;
               s->sim = std::make_unique<sg::Simulation>(*s->c, s->options);
             }
             return s;
           }),
           py::arg("case"), py::arg("out"), py::arg("threads"), py::arg("quiet"))
      .def_static(
          "resume",
          [](const std::string& dir, int threads, bool quiet) {
            auto s = std::make_unique<PySimulation>();
            s->options = run_options(threads, quiet, dir);
            py::gil_scoped_release release;
            s->sim = sg::Simulation::resume(dir, "", s->options);
            return s;
          },
          py::arg("dir"), py::arg("threads"), py::arg("quiet"))
      .def(
          "step", [](PySimulation& s, int64_t n) { return s.advance(n, false, 0.0); },
          py::arg("n"))
      .def(
          "run_until", [](PySimulation& s, double t) { return s.advance(0, true, t); },
          py::arg("t"))
      .def("finish",
           [](PySimulation& s) {
             py::gil_scoped_release release;
             s.sim->finish();
           })
      .def("checkpoint", [](PySimulation& s) { s.sim->write_checkpoint(); })
      .def_property_readonly("finished", [](const PySimulation& s) { return s.sim->finished(); })
      .def_property_readonly("done", [](const PySimulation& s) { return s.sim->done(); })
      .def_property_readonly("time", [](const PySimulation& s) { return s.sim->state().time; })
      .def_property_readonly("steps", [](const PySimulation& s) { return s.sim->state().step; })
      .def_property_readonly("time_step", [](const PySimulation& s) { return s.sim->model().dt; })
      .def_property_readonly("end_time", [](const PySimulation& s) { return s.sim->model().t_end; })
      .def_property_readonly("threads", [](const PySimulation& s) { return s.sim->threads(); })
      .def_property_readonly("directory", [](const PySimulation& s) { return s.sim->directory(); })
      .def_property_readonly("case", [](const PySimulation& s) { return s.sim->case_def(); })
      .def_property_readonly("n_particles",
                             [](const PySimulation& s) { return s.sim->state().particles.size(); })
      .def_property_readonly(
          "ids", [](py::object self) {
            return view(self.cast<PySimulation&>().sim->state().particles.id, self);
          })
      .def_property_readonly(
          "positions", [](py::object self) {
            return view(self.cast<PySimulation&>().sim->state().particles.x, self);
          })
      .def_property_readonly(
          "velocities", [](py::object self) {
            return view(self.cast<PySimulation&>().sim->state().particles.v, self);
          })
      .def_property_readonly(
          "angular_velocities", [](py::object self) {
            return view(self.cast<PySimulation&>().sim->state().particles.w, self);
          })
      .def_property_readonly(
          "forces", [](py::object self) {
            return view(self.cast<PySimulation&>().sim->state().particles.f, self);
          })
      .def_property_readonly(
          "torques", [](py::object self) {
            return view(self.cast<PySimulation&>().sim->state().particles.torque, self);
          })
      .def_property_readonly(
          "radii", [](py::object self) {
            return view(self.cast<PySimulation&>().sim->state().particles.radius, self);
          })
      .def_property_readonly(
          "masses", [](py::object self) {
            return view(self.cast<PySimulation&>().sim->state().particles.mass, self);
          })
      .def_property_readonly(
          "materials", [](py::object self) {
            return view(self.cast<PySimulation&>().sim->state().particles.material, self);
          })
      .def("wall_loads",
           [](const PySimulation& s) {
             const std::vector<sg::WallLoad> loads = s.sim->wall_loads();
             const auto n = static_cast<py::ssize_t>(loads.size());
             py::array_t<double> f({n, py::ssize_t{3}}), t({n, py::ssize_t{3}});
             auto pf = f.mutable_unchecked<2>(), pt = t.mutable_unchecked<2>();
             for (py::ssize_t k = 0; k < n; ++k) {
               const sg::WallLoad& l = loads[static_cast<size_t>(k)];
               pf(k, 0) = l.force.x, pf(k, 1) = l.force.y, pf(k, 2) = l.force.z;
               pt(k, 0) = l.torque.x, pt(k, 1) = l.torque.y, pt(k, 2) = l.torque.z;
             }
             return py::make_tuple(f, t);
           })
      .def("energy",
           [](const PySimulation& s) {
             const sg::State& st = s.sim->state();
             const sg::Energies e = sg::energies(s.sim->model(), st);
             py::dict d;
             d["kinetic"] = e.kinetic, d["gravitational"] = e.potential, d["elastic"] = e.stored();
             d["dissipated"] = st.energy.dissipated, d["external_work"] = st.energy.external_work;
             d["balance"] = sg::energy_balance(s.sim->model(), st);
             return d;
           })
      .def("set_velocities",
           [](PySimulation& s, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
             s.sim->set_velocities(rows_of(a, "set_velocities"));
           })
      .def("set_angular_velocities",
           [](PySimulation& s, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
             s.sim->set_angular_velocities(rows_of(a, "set_angular_velocities"));
           })
      .def("set_positions",
           [](PySimulation& s, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
             const std::vector<sg::Vec3> x = rows_of(a, "set_positions");
             py::gil_scoped_release release;
             s.sim->set_positions(x);
           });
}
