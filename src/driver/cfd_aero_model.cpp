#include "driver/cfd_aero_model.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "driver/case_options.hpp"
#include "driver/ensemble.hpp"
#include "driver/unsteady_run.hpp"
#include "kernels/parallel.hpp"
#include "mesh/grid_options.hpp"
#include "structure/structure_options.hpp"

namespace osprey::driver {
namespace st = osprey::structure;

namespace {
std::string exact(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// The bytes of one finished evaluation of a batch, for the exchange between
// groups: its index, the evaluation (the response bit for bit) or the error.
class Packer {
 public:
  template <class T>
  void put(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void put(const std::vector<double>& v) {
    put(static_cast<long long>(v.size()));
    out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  }
  void put(const std::string& v) {
    put(static_cast<long long>(v.size()));
    out_ += v;
  }
  std::string& bytes() { return out_; }

 private:
  std::string out_;
};

class Unpacker {
 public:
  explicit Unpacker(const std::string& b) : b_(b) {}
  bool done() const { return at_ >= b_.size(); }
  template <class T>
  void get(T& v) {
    need(sizeof v);
    std::memcpy(&v, b_.data() + at_, sizeof v);
    at_ += sizeof v;
  }
  void get(std::vector<double>& v) {
    long long n = 0;
    get(n);
    need(static_cast<size_t>(n) * sizeof(double));
    v.resize(static_cast<size_t>(n));
    if (n > 0) std::memcpy(v.data(), b_.data() + at_, v.size() * sizeof(double));
    at_ += v.size() * sizeof(double);
  }
  void get(std::string& v) {
    long long n = 0;
    get(n);
    need(static_cast<size_t>(n));
    v = b_.substr(at_, static_cast<size_t>(n));
    at_ += v.size();
  }

 private:
  void need(size_t n) const {
    if (at_ + n > b_.size()) throw std::logic_error("flutter-boundary: truncated batch results");
  }
  const std::string& b_;
  size_t at_ = 0;
};

// What went wrong in a run, so that every rank rethrows the same kind of error.
enum class Failure : int { None, Input, Divergence, Io, Other };

[[noreturn]] void rethrow(Failure f, const std::string& what) {
  switch (f) {
    case Failure::Input:
      throw InputError(what);
    case Failure::Divergence:
      throw DivergenceError(what);
    case Failure::Io:
      throw IoError(what);
    default:
      throw std::runtime_error(what);
  }
}

void pack(Packer& p, long index, const st::StabilityEvaluation& e, Failure f,
          const std::string& error) {
  p.put(index);
  p.put(static_cast<int>(f));
  p.put(error);
  p.put(e.mach), p.put(e.vf), p.put(e.free_from), p.put(e.has_response);
  const st::ResponseSeries& r = e.response;
  p.put(r.has_eta), p.put(r.has_loads);
  for (const auto* v : {&r.tau, &r.h_over_b, &r.alpha_deg, &r.eta1, &r.eta2, &r.cl, &r.cm, &r.cd})
    p.put(*v);
}

long unpack(Unpacker& u, st::StabilityEvaluation& e, Failure& f, std::string& error) {
  long index = 0;
  int fi = 0;
  u.get(index);
  u.get(fi);
  f = static_cast<Failure>(fi);
  u.get(error);
  u.get(e.mach), u.get(e.vf), u.get(e.free_from), u.get(e.has_response);
  st::ResponseSeries& r = e.response;
  u.get(r.has_eta), u.get(r.has_loads);
  for (auto* v : {&r.tau, &r.h_over_b, &r.alpha_deg, &r.eta1, &r.eta2, &r.cl, &r.cm, &r.cd})
    u.get(*v);
  return index;
}

}  // namespace

CfdAeroModel::CfdAeroModel(std::string case_file, const st::SectionParams& section,
                           std::string out_dir, bool quiet, std::vector<std::string> extra_sets,
                           int group_size)
    : case_file_(std::move(case_file)),
      section_(section),
      out_dir_(std::move(out_dir)),
      quiet_(quiet),
      extra_(std::move(extra_sets)),
      ensemble_(std::make_unique<Ensemble>(group_size)),
      runs_per_group_(ensemble_->groups(), 0) {}

CfdAeroModel::~CfdAeroModel() = default;

int CfdAeroModel::groups() const {
  return ensemble_->groups();
}

std::vector<st::StabilityEvaluation> CfdAeroModel::evaluate_all(
    const std::vector<st::MachVf>& points) {
  Ensemble& ens = *ensemble_;
  ens.restart();
  Packer mine;
  const long n = static_cast<long>(points.size());
  for (long k = ens.next(); k < n; k = ens.next()) {
    st::StabilityEvaluation e;
    Failure f = Failure::None;
    std::string err;
    try {
      const Ensemble::OnGroup on(ens);
      e = evaluate(points[k].mach, points[k].vf);
    } catch (const InputError& x) {
      f = Failure::Input, err = x.what();
    } catch (const DivergenceError& x) {
      f = Failure::Divergence, err = x.what();
    } catch (const IoError& x) {
      f = Failure::Io, err = x.what();
    } catch (const std::exception& x) {
      f = Failure::Other, err = x.what();
    }
    // The group's root speaks for the group (its ranks hold the same response).
    if (ens.group_root()) pack(mine, k, e, f, err);
  }
  std::vector<st::StabilityEvaluation> out(points.size());
  std::vector<int> seen(points.size(), 0);
  Failure first = Failure::None;
  long first_k = n;
  std::string first_error;
  const std::vector<std::string> all = ens.all_gather(mine.bytes());
  for (size_t r = 0; r < all.size(); ++r) {
    Unpacker u(all[r]);
    while (!u.done()) {
      st::StabilityEvaluation e;
      Failure f = Failure::None;
      std::string err;
      const long k = unpack(u, e, f, err);
      if (k < 0 || k >= n || seen[k]++) throw std::logic_error("flutter-boundary: bad batch index");
      runs_per_group_[r / ens.group_size()] += 1;  // world rank r leads group r / group_size
      if (f != Failure::None && k < first_k) {
        char where[96];
        std::snprintf(where, sizeof where, "coupled run at M %.6g, V_F %.6g: ", points[k].mach,
                      points[k].vf);
        first = f, first_k = k, first_error = where + err;
      }
      out[k] = std::move(e);
    }
  }
  for (long k = 0; k < n; ++k)
    if (!seen[k]) throw std::logic_error("flutter-boundary: an evaluation of the batch is missing");
  // Every rank throws the error of the batch's first failed run, so all leave
  // the search together, as the serial search leaves at its first failed run.
  if (first != Failure::None) rethrow(first, first_error);
  return out;
}

st::StabilityEvaluation CfdAeroModel::evaluate(double mach, double vf) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> sets = extra_;
  const std::vector<std::string> own = {
      "case.type=aeroelastic",
      "flow.mach=" + exact(mach),
      "structure.vf=" + exact(vf),
      "structure.a=" + exact(section_.a),
      "structure.x_alpha=" + exact(section_.x_alpha),
      "structure.r_alpha2=" + exact(section_.r_alpha2),
      "structure.omega_ratio=" + exact(section_.omega_ratio),
      "structure.mu=" + exact(section_.mu),
      "structure.damping=[" + exact(section_.damping[0]) + "," + exact(section_.damping[1]) + "]"};
  sets.insert(sets.end(), own.begin(), own.end());
  Schema schema;
  declare_case_options(schema);
  const Config cfg = Config::load(schema, case_file_, sets);
  const st::TypicalSection section(st::section_from_config(cfg));
  const st::MotionSpec motion = st::motion_from_config(cfg);
  const RunControl rc = run_control(cfg);
  const mesh::Grid grid = mesh::build_grid(cfg);
  FlowSolver solver(grid, solver_options(cfg));
  UnsteadyRun run(solver, section, motion, st::start_from_config(cfg), unsteady_settings(cfg));
  solver.full_multigrid_start();
  run.start(rc.max_iterations, rc.target_drop);
  while (run.steps_done() < run.total_steps()) run.step();
  st::StabilityEvaluation e;
  e.mach = mach;
  e.vf = vf;
  e.has_response = true;
  e.response = run.response();
  e.free_from = run.free_from();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!out_dir_.empty() && par::root()) {
    char name[96];
    std::snprintf(name, sizeof name, "/m%.4f_vf%.6f", mach, vf);
    const std::string dir = out_dir_ + name;
    std::filesystem::create_directories(dir);
    st::write_response_csv(dir + "/response.csv", e.response);
    write_file_atomic(dir + "/steps.csv", run.steps_csv());
  }
  if (!quiet_ && par::root()) {
    const st::ResponseSummary a = run.analyze();
    std::cout << "  cfd run M " << mach << " V_F " << vf << ": growth rate " << a.growth_rate
              << ", omega/omega_alpha " << a.frequency_ratio << ", " << run.steps_done()
              << " steps, " << run.total_cycles() << " cycles, " << s << " s" << std::endl;
  }
  return e;
}

}  // namespace osprey::driver
