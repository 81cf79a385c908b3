// _gaitopt, the extension module under the Python package gaitopt (python/gaitopt/): the CLI's own
// code (app/commands.h) and the libraries, called with the GIL released. Its functions take the
// subcommands' argument structs and return what the CLI writes (gait files and reports as JSON
// text, tables as NumPy arrays), so that Python gets the CLI's numbers to the last digit; the
// Python layer gives them names, defaults and docstrings. Units: m = g = l_max = 1.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <future>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "analytic/collisional.h"
#include "app/commands.h"
#include "app/provenance.h"
#include "io/gait_file.h"
#include "optimize/optimize.h"
#include "sim/sim.h"

namespace py = pybind11;

namespace gaitopt::python {
namespace {

// How often a long call looks for a Ctrl-C: a solve stops at its next objective evaluation after
// the flag is set, so KeyboardInterrupt follows within about this plus one evaluation.
constexpr std::chrono::milliseconds kSignalPoll(50);

// Runs work(stop) on a thread of its own while the calling thread, with the GIL released, waits
// for it and every kSignalPoll takes the GIL to run Python's signal handlers. Where a handler
// raises (Ctrl-C: KeyboardInterrupt), `stop` is set, the work is waited for (it ends with
// Interrupted at its next evaluation) and the handler's exception is raised. The work's own
// exceptions reach the caller as they are.
template <class Work>
auto RunReleased(Work work) -> decltype(work(static_cast<const std::atomic<bool>*>(nullptr))) {
  std::atomic<bool> stop{false};
  py::gil_scoped_release released;
  auto done = std::async(std::launch::async, [&] { return work(&stop); });
  while (done.wait_for(kSignalPoll) != std::future_status::ready) {
    py::gil_scoped_acquire held;
    if (PyErr_CheckSignals() != 0) {
      stop = true;
      {
        py::gil_scoped_release waiting;
        done.wait();
      }
      throw py::error_already_set();
    }
  }
  return done.get();
}

// A gait file's JSON text as the GaitFile it holds, checked as the CLI checks a file it reads
// (ReadGaitFile): a gait that does not check is bad input.
GaitFile GaitFromText(const std::string& text) {
  try {
    return GaitFileFromJson(nlohmann::json::parse(text));
  } catch (const std::exception& e) {
    throw cli::UsageError(std::string("gait: ") + e.what());
  }
}

py::array_t<double> Array(const std::vector<double>& values) {
  py::array_t<double> out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

double OrNan(const std::optional<double>& v) {
  return v.value_or(std::numeric_limits<double>::quiet_NaN());
}

// optimize: the gait file's JSON text of the result (converged or not), provenance `command`.
std::string Optimize(const cli::OptimizeArgs& args, const std::string& command) {
  auto [problem, options] = cli::OptimizeSetup(args);
  return RunReleased([&, problem = problem, options = options](const std::atomic<bool>* stop) mutable {
    options.stop = stop;
    return cli::OptimizeGaitJson(gaitopt::Optimize(problem, options), command).dump();
  });
}

// load: the text of the gait file at `path` once ReadGaitFile has accepted it.
void CheckGaitFile(const std::string& path) {
  try {
    ReadGaitFile(path);
  } catch (const std::runtime_error& e) {
    throw cli::UsageError(e.what());
  }
}

// save: `text` re-serialised as the CLI writes a gait file (one-space indent, a final newline),
// through a temporary file and a rename, once it checks as a gait file that is read back would.
void WriteGait(const std::string& text, const std::string& path) {
  if (path.empty()) throw cli::UsageError("gait file: the path is empty");
  cli::CheckWritable(path);
  GaitFromText(text);
  cli::WriteOutput(path, nlohmann::json::parse(text).dump(1) + "\n");
}

// simulate: the replay report's JSON text, MuJoCo's knot states of the first step (N+1 x 4) and
// the trajectory the video shows (sim::SampleGait) at the same RK4 step.
py::tuple Simulate(cli::SimulateArgs args, const std::string& gait_text, const std::string& command) {
  const GaitFile gait = GaitFromText(gait_text);
  sim::ReplayReport report;
  std::vector<sim::TrajectorySample> samples;
  const std::string json = RunReleased([&](const std::atomic<bool>* stop) {
    args.stop = stop;
    const std::string text = cli::SimulateGait(args, gait, command, &report).dump();
    const auto model = cli::LoadModel(args.model);
    samples = sim::SampleGait(*model, gait.problem, gait.decision, args.steps, args.timestep, stop);
    return text;
  });
  py::array_t<double> knots({static_cast<py::ssize_t>(report.stance_knots.size()), py::ssize_t{4}});
  auto k = knots.mutable_unchecked<2>();
  for (size_t i = 0; i < report.stance_knots.size(); ++i) {
    const MassState& s = report.stance_knots[i];
    k(i, 0) = s.x, k(i, 1) = s.y, k(i, 2) = s.xdot, k(i, 3) = s.ydot;
  }
  std::vector<double> time, x, y, foot_x, leg_force;
  py::array_t<bool> stance(static_cast<py::ssize_t>(samples.size()));
  for (size_t i = 0; i < samples.size(); ++i) {
    time.push_back(samples[i].time);
    x.push_back(samples[i].x);
    y.push_back(samples[i].y);
    foot_x.push_back(samples[i].foot_x);
    leg_force.push_back(samples[i].leg_force);
    stance.mutable_data()[i] = samples[i].stance;
  }
  py::dict trajectory;
  trajectory["time"] = Array(time);
  trajectory["x"] = Array(x);
  trajectory["y"] = Array(y);
  trajectory["foot_x"] = Array(foot_x);
  trajectory["stance"] = stance;
  trajectory["leg_force"] = Array(leg_force);
  return py::make_tuple(json, knots, trajectory);
}

std::string Render(cli::RenderArgs args, const std::string& gait_text) {
  const GaitFile gait = GaitFromText(gait_text);
  return RunReleased([&](const std::atomic<bool>* stop) {
    args.stop = stop;
    return cli::RenderGait(args, gait);
  });
}

std::string Collisional(const cli::CollisionalArgs& args) {
  return cli::CollisionalReport(args).dump();
}

// boundaries: the columns of `gaitopt boundaries`, NaN where a boundary does not exist.
py::dict Boundaries(const cli::BoundariesArgs& args) {
  const auto [steps, rows] =
      RunReleased([&](const std::atomic<bool>*) { return cli::BoundariesTable(args); });
  std::vector<double> walk_to_pendular, pendular_to_impulsive, walk_feasibility;
  for (const GaitBoundaries& b : rows) {
    walk_to_pendular.push_back(OrNan(b.walk_to_pendular));
    pendular_to_impulsive.push_back(OrNan(b.pendular_to_impulsive));
    walk_feasibility.push_back(OrNan(b.walk_feasibility));
  }
  py::dict out;
  out["step"] = Array(steps);
  out["walk_to_pendular"] = Array(walk_to_pendular);
  out["pendular_to_impulsive"] = Array(pendular_to_impulsive);
  out["walk_feasibility"] = Array(walk_feasibility);
  return out;
}

// map: `gaitopt map` into args.out_dir; the Python layer reads map.csv.
void Map(cli::MapArgs args, const std::string& command) {
  // A figures script that fails is an EnvironmentError (OSError), as any failure of the environment.
  RunReleased([&](const std::atomic<bool>* stop) {
    args.stop = stop;
    return cli::RunMap(args, command);
  });
}

// The CLI's error types, each as its exit status says: bad input (exit 2) is ValueError with the
// CLI's one-line message; a failure of the environment (exit 1: ffmpeg missing or failing, a
// file that cannot be written, a figure script failing) is OSError; a stopped call is
// KeyboardInterrupt (where the stop came from elsewhere than a signal); anything else
// RuntimeError (pybind11's own translation).
void TranslateErrors() {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cli::UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const cli::EnvironmentError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });
}

// The subcommands' argument structs, their fields by the CLI's names (app/commands.h).
void BindOptimizeArgs(py::module_& m) {
  py::class_<cli::OptimizeArgs>(m, "OptimizeArgs")
      .def(py::init<>())
      .def_readwrite("speed", &cli::OptimizeArgs::speed)
      .def_readwrite("step", &cli::OptimizeArgs::step)
      .def_readwrite("knots", &cli::OptimizeArgs::knots)
      .def_readwrite("starts", &cli::OptimizeArgs::starts)
      .def_readwrite("seed", &cli::OptimizeArgs::seed)
      .def_readwrite("force_max", &cli::OptimizeArgs::force_max)
      .def_readwrite("force_min", &cli::OptimizeArgs::force_min)
      .def_readwrite("min_stance", &cli::OptimizeArgs::min_stance)
      .def_readwrite("smoothing", &cli::OptimizeArgs::smoothing)
      .def_readwrite("smoothing_speed", &cli::OptimizeArgs::smoothing_speed)
      .def_readwrite("end_refinement", &cli::OptimizeArgs::end_refinement)
      .def_readwrite("slope", &cli::OptimizeArgs::slope)
      .def_readwrite("work_weights", &cli::OptimizeArgs::work_weights)
      .def_readwrite("swing_cost", &cli::OptimizeArgs::swing_cost)
      .def_readwrite("tendon_stiffness", &cli::OptimizeArgs::tendon_stiffness)
      .def_readwrite("free_step", &cli::OptimizeArgs::free_step)
      .def_readwrite("free_step_range", &cli::OptimizeArgs::free_step_range)
      .def_readwrite("max_evaluations", &cli::OptimizeArgs::max_evaluations)
      .def_readwrite("refine", &cli::OptimizeArgs::refine)
      .def_readwrite("max_knots", &cli::OptimizeArgs::max_knots)
      .def_readwrite("jobs", &cli::OptimizeArgs::jobs)
      .def_readwrite("solver", &cli::OptimizeArgs::solver)
      .def_readwrite("ipopt_options", &cli::OptimizeArgs::ipopt_options);
}

void BindReplayArgs(py::module_& m) {
  py::class_<cli::SimulateArgs>(m, "SimulateArgs")
      .def(py::init<>())
      .def_readwrite("steps", &cli::SimulateArgs::steps)
      .def_readwrite("timestep", &cli::SimulateArgs::timestep)
      .def_readwrite("model", &cli::SimulateArgs::model);

  py::class_<cli::RenderArgs>(m, "RenderArgs")
      .def(py::init<>())
      .def_readwrite("output", &cli::RenderArgs::output)
      .def_readwrite("still", &cli::RenderArgs::still)
      .def_readwrite("steps", &cli::RenderArgs::steps)
      .def_readwrite("width", &cli::RenderArgs::width)
      .def_readwrite("height", &cli::RenderArgs::height)
      .def_readwrite("fps", &cli::RenderArgs::fps)
      .def_readwrite("slowmo", &cli::RenderArgs::slowmo)
      .def_readwrite("camera", &cli::RenderArgs::camera)
      .def_readwrite("model", &cli::RenderArgs::model);
}

void BindAnalyticArgs(py::module_& m) {
  py::class_<cli::CollisionalArgs>(m, "CollisionalArgs")
      .def(py::init<>())
      .def_readwrite("speed", &cli::CollisionalArgs::speed)
      .def_readwrite("step", &cli::CollisionalArgs::step)
      .def_readwrite("slope", &cli::CollisionalArgs::slope)
      .def_readwrite("swing_cost", &cli::CollisionalArgs::swing_cost)
      .def_readwrite("free_step", &cli::CollisionalArgs::free_step)
      .def_readwrite("free_step_range", &cli::CollisionalArgs::free_step_range);

  py::class_<cli::BoundariesArgs>(m, "BoundariesArgs")
      .def(py::init<>())
      .def_readwrite("steps", &cli::BoundariesArgs::steps)
      .def_readwrite("jobs", &cli::BoundariesArgs::jobs)
      .def_readwrite("slope", &cli::BoundariesArgs::slope);
}

void BindMapArgs(py::module_& m) {
  py::class_<cli::MapArgs>(m, "MapArgs")
      .def(py::init<>())
      .def_readwrite("speeds", &cli::MapArgs::speeds)
      .def_readwrite("steps", &cli::MapArgs::steps)
      .def_readwrite("curve_steps", &cli::MapArgs::curve_steps)
      .def_readwrite("knots", &cli::MapArgs::knots)
      .def_readwrite("starts", &cli::MapArgs::starts)
      .def_readwrite("refine", &cli::MapArgs::refine)
      .def_readwrite("max_knots", &cli::MapArgs::max_knots)
      .def_readwrite("force_max", &cli::MapArgs::force_max)
      .def_readwrite("smoothing", &cli::MapArgs::smoothing)
      .def_readwrite("smoothing_speed", &cli::MapArgs::smoothing_speed)
      .def_readwrite("end_refinement", &cli::MapArgs::end_refinement)
      .def_readwrite("slope", &cli::MapArgs::slope)
      .def_readwrite("swing_cost", &cli::MapArgs::swing_cost)
      .def_readwrite("tendon_stiffness", &cli::MapArgs::tendon_stiffness)
      .def_readwrite("seed", &cli::MapArgs::seed)
      .def_readwrite("piece_length", &cli::MapArgs::piece_length)
      .def_readwrite("jobs", &cli::MapArgs::jobs)
      .def_readwrite("solver", &cli::MapArgs::solver)
      .def_readwrite("ipopt_options", &cli::MapArgs::ipopt_options)
      .def_readwrite("out_dir", &cli::MapArgs::out_dir)
      .def_readwrite("figures", &cli::MapArgs::figures)
      .def_readwrite("quiet", &cli::MapArgs::quiet);
}

void BindFunctions(py::module_& m) {
  m.def("optimize", &Optimize, py::arg("args"), py::arg("command"));
  m.def("check_gait_file", &CheckGaitFile, py::arg("path"));
  m.def("write_gait", &WriteGait, py::arg("text"), py::arg("path"));
  m.def("simulate", &Simulate, py::arg("args"), py::arg("gait"), py::arg("command"));
  m.def("render", &Render, py::arg("args"), py::arg("gait"));
  m.def("collisional", &Collisional, py::arg("args"));
  m.def("boundaries", &Boundaries, py::arg("args"));
  m.def("map", &Map, py::arg("args"), py::arg("command"));
  m.def("versions", [] { return cli::LibraryVersions().dump(); });
}

}  // namespace
}  // namespace gaitopt::python

PYBIND11_MODULE(_gaitopt, m) {
  using namespace gaitopt::python;
  m.doc() = "gaitopt's C++ core; use the package gaitopt, not this module.";
  TranslateErrors();
  BindOptimizeArgs(m);
  BindReplayArgs(m);
  BindAnalyticArgs(m);
  BindMapArgs(m);
  BindFunctions(m);
}
