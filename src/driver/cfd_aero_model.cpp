#include "driver/cfd_aero_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/checksum.hpp"
#include "core/error.hpp"
#include "driver/batch_run.hpp"
#include "driver/case_options.hpp"
#include "driver/ensemble.hpp"
#include "driver/interrupt.hpp"
#include "driver/unsteady_run.hpp"
#include "kernels/host_partitions.hpp"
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

// What went wrong in a run, so that every rank rethrows the same kind of error.
enum class Failure : int { None, Input, Divergence, Io, Other, Interrupt };

[[noreturn]] void rethrow(Failure f, const std::string& what, int sig) {
  switch (f) {
    case Failure::Input:
      throw InputError(what);
    case Failure::Divergence:
      throw DivergenceError(what);
    case Failure::Io:
      throw IoError(what);
    case Failure::Interrupt:
      throw Interrupted(sig, what);
    default:
      throw std::runtime_error(what);
  }
}

// One finished evaluation of a batch, for the exchange between groups: its
// index, the failure or the evaluation in the exact state text (the response
// bit for bit).
nlohmann::json pack(long index, const st::StabilityEvaluation& e, Failure f,
                    const std::string& error, int sig = 0) {
  st::StateWriter w;
  w.put("mach", e.mach);
  w.put("vf", e.vf);
  w.put("free_from", e.free_from);
  w.put("steps", e.steps);
  w.put("unconverged_steps", e.unconverged_steps);
  w.put("has_response", static_cast<long long>(e.has_response));
  st::write_response_state(w, e.response);
  return {{"index", index}, {"failure", static_cast<int>(f)}, {"signal", sig},
          {"error", error}, {"stopped", e.stopped},           {"state", w.str()}};
}

long unpack(const nlohmann::json& j, st::StabilityEvaluation& e, Failure& f, std::string& error) {
  f = static_cast<Failure>(j.at("failure").get<int>());
  error = j.at("error").get<std::string>();
  st::StateReader r(j.at("state").get<std::string>(), "flutter-boundary batch");
  e.mach = r.real("mach");
  e.vf = r.real("vf");
  e.free_from = r.real("free_from");
  e.steps = r.integer("steps");
  e.unconverged_steps = r.integer("unconverged_steps");
  e.has_response = r.integer("has_response") != 0;
  e.response = st::read_response_state(r);
  e.stopped = j.at("stopped").get<std::string>();
  return j.at("index").get<long>();
}

}  // namespace

bool CaseOverride::applies_at(double m) const {
  return !mach || std::abs(*mach - m) <= 1e-9;
}

std::vector<CaseOverride> every_run(const std::vector<std::string>& sets) {
  std::vector<CaseOverride> r;
  for (const std::string& s : sets) r.push_back({s, std::nullopt});
  return r;
}

CfdAeroModel::CfdAeroModel(std::string case_file, const st::SectionParams& section,
                           std::string out_dir, bool quiet, std::vector<CaseOverride> overrides,
                           int group_size)
    : case_file_(std::move(case_file)),
      section_(section),
      out_dir_(std::move(out_dir)),
      quiet_(quiet),
      overrides_(std::move(overrides)),
      ensemble_(std::make_unique<Ensemble>(group_size)),
      runs_per_group_(ensemble_->groups(), 0) {}

CfdAeroModel::~CfdAeroModel() = default;

int CfdAeroModel::groups() const {
  return ensemble_->groups();
}

std::vector<std::string> CfdAeroModel::case_sets(double mach) const {
  std::vector<std::string> r;
  for (const CaseOverride& o : overrides_)
    if (o.applies_at(mach)) r.push_back(o.set);
  return r;
}

std::vector<st::StabilityEvaluation> CfdAeroModel::evaluate_all(
    const std::vector<st::MachVf>& points) {
  Ensemble& ens = *ensemble_;
  ens.restart();
  nlohmann::json mine = nlohmann::json::array();
  const long n = static_cast<long>(points.size());
  // One run of the queue (or a point of a batch to be run on its own): its
  // evaluation or failure; false when it was interrupted.
  auto run_one = [&](long k, const st::StabilityEvaluation* done) {
    st::StabilityEvaluation e;
    Failure f = Failure::None;
    std::string err;
    int sig = 0;
    try {
      const Ensemble::OnGroup on(ens);
      e = done ? *done : evaluate_at_step(points[k].mach, points[k].vf, points[k].dtau);
    } catch (const Interrupted& x) {
      f = Failure::Interrupt, err = x.what(), sig = x.signal();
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
    if (ens.group_root()) mine.push_back(pack(k, e, f, err, sig));
    return f != Failure::Interrupt;
  };
  if (batch_ <= 1) {
    for (long k = ens.next(); k < n; k = ens.next())
      if (!run_one(k, nullptr)) break;  // no further runs from the queue
  } else {
    if (ens.group_size() > 1)
      throw InputError("--batch: a batch runs on one rank; use --group-size 1");
    // Batches: the points of one Mach number and real step (one grid, one
    // flow), in the order of the list, up to batch_ at a time; the queue
    // hands out whole batches.
    std::vector<std::vector<long>> batches;
    std::vector<std::pair<double, double>> keys;
    std::vector<long> open;  // the batch each key fills now
    for (long k = 0; k < n; ++k) {
      const std::pair<double, double> key{points[k].mach, points[k].dtau};
      std::size_t q = 0;
      while (q < keys.size() && keys[q] != key) ++q;
      if (q == keys.size()) keys.push_back(key), open.push_back(-1);
      if (open[q] < 0 || static_cast<int>(batches[open[q]].size()) >= batch_) {
        open[q] = static_cast<long>(batches.size());
        batches.emplace_back();
      }
      batches[open[q]].push_back(k);
    }
    const long nbatch = static_cast<long>(batches.size());
    const bool partitioned = [&] {  // asked on the group's communicator, as the batches
      const Ensemble::OnGroup on(ens);
      return batch_partitions(batch_) > 1;
    }();
    bool go = true;
    for (long q = ens.next(); go && q < nbatch; q = ens.next()) {
      const std::vector<long>& ks = batches[q];
      std::vector<st::MachVf> pts;
      for (long k : ks) pts.push_back(points[k]);
      std::vector<st::StabilityEvaluation> evs;
      std::vector<char> failed;
      bool whole = false;
      try {
        const Ensemble::OnGroup on(ens);
        evs = evaluate_batch(pts, failed);
        whole = true;
      } catch (const Interrupted& x) {
        // As a single run's: the point reports it and the queue stops.
        if (ens.group_root())
          mine.push_back(
              pack(ks[0], st::StabilityEvaluation{}, Failure::Interrupt, x.what(), x.signal()));
        go = false;
        break;
      } catch (const std::exception&) {
        // A batch that fails as a whole (its steady start, its set-up): each
        // point on its own, which reports the error its own run meets.
      }
      // The points run on their own (a batch of one, a case that broke in
      // its batch) run on one thread where the batches run on host
      // partitions of one thread, so every run of the search sums as a run
      // on one thread (the same bits as the serial search on one thread).
      for (std::size_t p = 0; go && p < ks.size(); ++p) {
        const st::StabilityEvaluation* done = whole && !failed[p] ? &evs[p] : nullptr;
        if (done || !partitioned)
          go = run_one(ks[p], done);
        else
          run_on_one_thread([&] { go = run_one(ks[p], nullptr); });
      }
    }
  }
  std::vector<st::StabilityEvaluation> out(points.size());
  std::vector<int> seen(points.size(), 0);
  Failure first = Failure::None;
  long first_k = n;
  std::string first_error;
  int first_signal = 0;
  bool interrupted = false;
  const std::vector<std::string> all = ens.all_gather(
      ens.group_root() ? mine.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace)
                       : std::string());
  for (size_t r = 0; r < all.size(); ++r) {
    if (all[r].empty()) continue;  // not a group leader
    for (const nlohmann::json& item : nlohmann::json::parse(all[r])) {
      st::StabilityEvaluation e;
      Failure f = Failure::None;
      std::string err;
      const long k = unpack(item, e, f, err);
      if (k < 0 || k >= n || seen[k]++) throw std::logic_error("flutter-boundary: bad batch index");
      runs_per_group_[r / ens.group_size()] += 1;  // world rank r leads group r / group_size
      if (f == Failure::Interrupt && !interrupted) {
        // Before any run's error: the search stops where it is, to be resumed.
        interrupted = true;
        first = f, first_k = k, first_error = err;
        first_signal = item.at("signal").get<int>();
      }
      if (f != Failure::None && !interrupted && k < first_k) {
        char where[96];
        std::snprintf(where, sizeof where, "coupled run at M %.6g, V_F %.6g: ", points[k].mach,
                      points[k].vf);
        first = f, first_k = k, first_error = where + err;
      }
      out[k] = std::move(e);
    }
  }
  if (interrupted) rethrow(first, first_error, first_signal);
  for (long k = 0; k < n; ++k)
    if (!seen[k]) throw std::logic_error("flutter-boundary: an evaluation of the batch is missing");
  // Every rank throws the error of the batch's first failed run, so all leave
  // the search together, as the serial search leaves at its first failed run.
  if (first != Failure::None) rethrow(first, first_error, 0);
  return out;
}

st::StabilityEvaluation CfdAeroModel::evaluate(double mach, double vf) {
  return evaluate_at_step(mach, vf, 0.0);
}

void CfdAeroModel::check_case(double mach) const {
  const Config cfg = case_config(mach, 1.0, 0.0);
  // A record that ends before the release does holds no free response to
  // analyse: refuse it here, not after every run of the search. The release
  // and the record are periods of in-vacuo modes: the same for every V_F.
  const st::MotionSpec motion = st::motion_from_config(cfg);
  if (motion.kind != st::MotionKind::Release) return;
  const st::TypicalSection section(st::section_from_config(cfg));
  const RunTiming t = unsteady_timing(section, motion, unsteady_settings(cfg));
  const double end = t.dtau * static_cast<double>(t.total_steps);
  const double free = st::free_response_start(section, motion);
  if (!(free < end)) {
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "key 'unsteady.periods' (flutter.periods) %g: each coupled run ends at tau "
                  "%.4g, before its free response starts at tau %.4g (motion.release_periods "
                  "%g): give more periods than the release has",
                  cfg.real("unsteady.periods"), end, free, motion.release.periods);
    throw InputError(msg);
  }
}

Config CfdAeroModel::case_config(double mach, double vf, double dtau) const {
  std::vector<std::string> sets = case_sets(mach);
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
  if (dtau > 0) sets.push_back("unsteady.dtau=" + exact(dtau));
  // A Config refers to its schema: one that outlives every run's.
  static const Schema schema = [] {
    Schema s;
    declare_case_options(s);
    return s;
  }();
  return Config::load(schema, case_file_, sets);
}

std::string CfdAeroModel::run_dir(double mach, double vf, double dtau) const {
  // A rerun at a step the search set keeps the first run's folder beside it.
  char name[128];
  if (dtau > 0)
    std::snprintf(name, sizeof name, "/m%.4f_vf%.6f_dtau%.6f", mach, vf, dtau);
  else
    std::snprintf(name, sizeof name, "/m%.4f_vf%.6f", mach, vf);
  return out_dir_ + name;
}

Config CfdAeroModel::run_config(double mach, double vf) const {
  return case_config(mach, vf, 0.0);
}

CfdAeroModel::RunSetup CfdAeroModel::run_setup(double mach, double vf, double dtau) const {
  const Config cfg = case_config(mach, vf, dtau);
  RunSetup r;
  const mesh::BuiltGrid g = mesh::build_grid_detailed(cfg);
  for (const mesh::Block& b : g.grid.blocks)
    r.grid += (r.grid.empty() ? "" : "+") + std::to_string(b.ni) + " x " + std::to_string(b.nj);
  r.cells = g.grid.cells();
  r.grid_description = g.description;
  r.flow_model = cfg.string("flow.model");
  const UnsteadySettings us = unsteady_settings(cfg);
  r.dtau = us.dtau;
  r.steps_per_period = us.steps_per_period;
  r.inner_min = us.inner_min;
  r.inner_max = us.inner_max;
  r.inner_drop = us.inner_drop;
  r.dir = out_dir_.empty() ? "" : run_dir(mach, vf, dtau);
  return r;
}

bool CfdAeroModel::resumed(const std::string& dir, const std::string& key, const Config& cfg,
                           double mach, double vf, st::StabilityEvaluation& e) const {
  if (!resume_ || dir.empty()) return false;
  {
    // The group's rank 0 reads; every rank of the group gets the same answer.
    std::string saved;
    par::root_only([&] {
      if (std::filesystem::exists(dir + "/evaluation.json"))
        saved = read_file_bytes(dir + "/evaluation.json");
    });
    par::broadcast(saved);
    if (!saved.empty()) {
      bool same = false;
      std::string theirs;
      ResolvedCaseDiff diff;
      bool have_case = false;
      par::every_rank([&] {
        try {
          const nlohmann::json j = nlohmann::json::parse(saved);
          theirs = j.value("case_crc32", "");
          same = theirs == key;
          if (!same && j.contains("case")) {
            have_case = true;
            diff = diff_resolved_cases(j.at("case").get<std::string>(), cfg);
            same = diff.same_but_added_defaults();
          }
          Failure f = Failure::None;
          std::string err;
          if (same) unpack(j.at("evaluation"), e, f, err);
        } catch (const nlohmann::json::exception& x) {
          throw IoError(dir + "/evaluation.json: damaged (" + std::string(x.what()) + ")");
        }
      });
      auto list = [](const std::vector<std::string>& v) {
        std::string s;
        for (size_t i = 0; i < v.size() && i < 6; ++i) s += (i ? ", " : "") + v[i];
        if (v.size() > 6) s += ", ... (" + std::to_string(v.size()) + ")";
        return s;
      };
      if (same) {
        if (!quiet_ && par::root()) {
          std::cout << "  cfd run M " << mach << " V_F " << vf << ": resumed from " << dir
                    << "/evaluation.json";
          if (theirs != key)
            std::cout << " (written by a build without " << list(diff.added_default)
                      << ", at their defaults here)";
          std::cout << std::endl;
        }
        return true;
      }
      // Never silently: the folder's run is of another resolved case (its keys,
      // or the defaults of the build that wrote it), so this one runs again.
      if (!quiet_ && par::root()) {
        std::cout << "  cfd run M " << mach << " V_F " << vf << ": " << dir
                  << "/evaluation.json is of another resolved case (case_crc32 " << theirs
                  << ", this run's " << key;
        if (!have_case)
          std::cout << ": changed keys, or the defaults of another build";
        else {
          if (!diff.changed.empty()) std::cout << "; changed: " << list(diff.changed);
          if (!diff.removed.empty()) std::cout << "; not in this build: " << list(diff.removed);
          if (!diff.added_given.empty())
            std::cout << "; given here, unknown to the build that wrote it: "
                      << list(diff.added_given);
        }
        std::cout << "): running it again" << std::endl;
      }
    }
  }
  return false;
}

void CfdAeroModel::write_run(const std::string& dir, const std::string& key, const Config& cfg,
                             const st::StabilityEvaluation& e, const std::string& response_csv,
                             const std::string& steps_csv) const {
  if (dir.empty()) return;
  const std::string ckpt = dir + "/checkpoint.bin", ckpt_key = dir + "/checkpoint.case_crc32";
  par::root_only([&] {
    std::filesystem::create_directories(dir);
    write_file_atomic(dir + "/response.csv", response_csv);
    write_file_atomic(dir + "/steps.csv", steps_csv);
    // The resolved case itself too, so that a later build can tell options it
    // added (at their defaults) from a changed case.
    const nlohmann::json j{
        {"case_crc32", key}, {"case", cfg.dump()}, {"evaluation", pack(0, e, Failure::None, "")}};
    write_file_atomic(dir + "/evaluation.json", j.dump(1) + "\n");
    // The evaluation supersedes the run's checkpoint.
    std::error_code ec;
    std::filesystem::remove(ckpt, ec);
    std::filesystem::remove(ckpt_key, ec);
  });
}

// Resuming (resume_): a run folder holds the finished evaluation
// (evaluation.json) or, for a run that was stopped, its checkpoint.bin; both
// carry the CRC-32 of the run's resolved case (its case.toml text), so a
// folder of another case or set-up is never taken for this run's.
st::StabilityEvaluation CfdAeroModel::evaluate_at_step(double mach, double vf, double dtau) {
  const auto t0 = std::chrono::steady_clock::now();
  const Config cfg = case_config(mach, vf, dtau);
  const std::string dir = out_dir_.empty() ? "" : run_dir(mach, vf, dtau);
  const std::string key = hex32(crc32(cfg.dump()));
  {
    st::StabilityEvaluation e;
    if (resumed(dir, key, cfg, mach, vf, e)) return e;
  }
  const st::TypicalSection section(st::section_from_config(cfg));
  const st::MotionSpec motion = st::motion_from_config(cfg);
  const RunControl rc = run_control(cfg);
  const UnsteadySettings us = unsteady_settings(cfg);
  const mesh::Grid grid = mesh::build_grid(cfg);
  FlowSolver solver(grid, solver_options(cfg));
  UnsteadyRun run(solver, section, motion, st::start_from_config(cfg), us);
  const std::string ckpt = dir.empty() ? "" : dir + "/checkpoint.bin";
  const std::string ckpt_key = dir.empty() ? "" : dir + "/checkpoint.case_crc32";
  int have_ckpt = 0;
  if (resume_ && !dir.empty())
    par::root_only([&] {
      if (!std::filesystem::exists(ckpt)) return;
      have_ckpt = std::filesystem::exists(ckpt_key) && read_file_bytes(ckpt_key) == key ? 1 : 0;
      if (!have_ckpt && !quiet_)
        std::cout << "  cfd run M " << mach << " V_F " << vf << ": " << ckpt
                  << " is of another resolved case (or has no case_crc32 beside it): starting "
                     "afresh"
                  << std::endl;
    });
  have_ckpt = par::max(have_ckpt);
  if (!dir.empty()) par::root_only([&] { std::filesystem::create_directories(dir); });
  if (have_ckpt) {
    run.read_checkpoint(ckpt);
    if (!quiet_ && par::root())
      std::cout << "  cfd run M " << mach << " V_F " << vf << ": continued from " << ckpt
                << " at real step " << run.steps_done() << std::endl;
  } else {
    solver.full_multigrid_start();
    run.start(rc.max_iterations, rc.target_drop);
  }
  auto checkpoint = [&] {
    if (ckpt.empty()) return;
    run.write_checkpoint(ckpt);
    par::root_only([&] { write_file_atomic(ckpt_key, key); });
  };
  const bool decomposed = solver.decomposition() != nullptr;
  // A viscous coupled run takes 10-40 minutes: a line every tenth of the steps
  // shows in a log that it progresses and how its inner iterations converge.
  const long tenth = std::max(1L, run.total_steps() / 10);
  st::StabilityEvaluation e;
  try {
    while (!run.done()) {
      const StepReport r = run.step();
      if (!quiet_ && par::root() && r.retries > 0)
        std::cout << "  cfd run M " << mach << " V_F " << vf << ": " << run.retry_note(r)
                  << std::endl;
      if (!quiet_ && par::root() && r.step % tenth == 0)
        std::cout << "  cfd run M " << mach << " V_F " << vf << ": " << run.progress() << ", "
                  << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
                  << " s" << std::endl;
      if (us.checkpoint_interval > 0 && r.step % us.checkpoint_interval == 0) checkpoint();
      if (run.done()) break;
      if (const int sig = stop_signal(decomposed)) {
        checkpoint();
        throw Interrupted(sig, signal_name(sig) + " in the coupled run at M " + exact(mach) +
                                   ", V_F " + exact(vf) + " after real step " +
                                   std::to_string(run.steps_done()) +
                                   (ckpt.empty() ? "" : " (checkpoint " + ckpt + ")"));
      }
    }
  } catch (const DivergenceError& x) {
    // A flow that breaks once the structure moves freely (an unstable response
    // grown to large motions) ends this evaluation, not the search: the peaks
    // up to the last good step are its growth rate (invalid with too few).
    // One that breaks earlier (steady start, forced phase) is a set-up error.
    const auto& tau = run.response().tau;
    if (tau.empty() || !(tau.back() > run.free_from())) throw;
    e.stopped = x.what();
  }
  e.mach = mach;
  e.vf = vf;
  e.has_response = true;
  e.response = run.response();
  e.free_from = run.free_from();
  e.steps = run.steps_done();
  e.unconverged_steps = run.unconverged_steps();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_run(dir, key, cfg, e, run.response_csv(), run.steps_csv());
  if (!quiet_ && par::root()) {
    const st::ResponseSummary a = run.analyze();
    std::cout << "  cfd run M " << mach << " V_F " << vf << ": growth rate " << a.growth_rate
              << ", omega/omega_alpha " << a.frequency_ratio << " (" << a.steps_per_period
              << " steps per period, dtau " << run.dtau() << "), " << run.steps_done() << " steps ("
              << run.unconverged_steps() << " with unconverged inner iterations"
              << (run.retried_steps() > 0
                      ? ", " + std::to_string(run.retried_steps()) + " redone at a smaller CFL"
                      : std::string())
              << "), " << run.total_cycles() << " cycles, " << s << " s";
    if (!e.stopped.empty())
      std::cout << " (diverged after the release: " << e.stopped << "; fitted up to there)";
    std::cout << std::endl;
  }
  return e;
}

std::vector<st::StabilityEvaluation> CfdAeroModel::evaluate_batch(
    const std::vector<st::MachVf>& points, std::vector<char>& failed) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = points.size();
  std::vector<st::StabilityEvaluation> out(n);
  failed.assign(n, 0);
  std::vector<Config> cfgs;
  std::vector<std::string> dirs, keys;
  std::vector<std::size_t> todo;  // the points not taken from a stopped search's folders
  for (std::size_t k = 0; k < n; ++k) {
    const st::MachVf& p = points[k];
    cfgs.push_back(case_config(p.mach, p.vf, p.dtau));
    dirs.push_back(out_dir_.empty() ? "" : run_dir(p.mach, p.vf, p.dtau));
    keys.push_back(hex32(crc32(cfgs.back().dump())));
    if (!resumed(dirs[k], keys[k], cfgs[k], p.mach, p.vf, out[k])) todo.push_back(k);
  }
  if (todo.empty()) return out;
  if (todo.size() == 1) {  // no batch of one: the run on its own
    failed[todo[0]] = 1;
    return out;
  }
  // The points differ in structure.vf only (one Mach number, one real step):
  // the grid, the flow options and the run control of the first are all's.
  const Config& c0 = cfgs[todo[0]];
  const RunControl rc = run_control(c0);
  const mesh::Grid grid = mesh::build_grid(c0);
  const SolverOptions so = solver_options(c0);
  std::vector<BatchCase> cases;
  for (std::size_t k : todo)
    cases.push_back({st::TypicalSection(st::section_from_config(cfgs[k])),
                     st::motion_from_config(cfgs[k]), st::start_from_config(cfgs[k]),
                     unsteady_settings(cfgs[k])});
  // On the host back-ends the batch is split over the threads' partitions
  // (each core its own cases), on a device one batch (batch_run.hpp).
  PartitionedBatch run(grid, so, cases);
  if (const int sig = run.run(rc.max_iterations, rc.target_drop, [] { return stop_signal(false); }))
    throw Interrupted(sig, signal_name(sig) + " in a batch of " + std::to_string(todo.size()) +
                               " coupled runs at M " + exact(points[todo[0]].mach) +
                               " after real step " + std::to_string(run.steps()) +
                               " (no checkpoints: a resumed search runs the batch again)");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (std::size_t q = 0; q < todo.size(); ++q) {
    const std::size_t k = todo[q];
    const int c = static_cast<int>(q);
    if (run.failed(c)) {  // run again on its own (its fault, its evaluation)
      failed[k] = 1;
      continue;
    }
    st::StabilityEvaluation& e = out[k];
    e.mach = points[k].mach;
    e.vf = points[k].vf;
    e.has_response = true;
    e.response = run.response(c);
    e.free_from = run.free_from(c);
    e.steps = run.steps_done(c);
    e.unconverged_steps = run.unconverged_steps(c);
    write_run(dirs[k], keys[k], cfgs[k], e, st::response_csv_text(e.response), run.steps_csv(c));
    if (!quiet_ && par::root()) {
      const st::ResponseSummary a = run.analyze(c);
      std::cout << "  cfd run M " << e.mach << " V_F " << e.vf << ": growth rate " << a.growth_rate
                << ", omega/omega_alpha " << a.frequency_ratio << " (" << a.steps_per_period
                << " steps per period, dtau " << run.dtau(c) << "), " << e.steps << " steps ("
                << e.unconverged_steps << " with unconverged inner iterations), "
                << run.total_cycles(c) << " cycles, " << s << " s (batch of " << todo.size()
                << (run.partitions() > 1
                        ? " on " + std::to_string(run.partitions()) + " host partitions"
                        : std::string())
                << ")" << std::endl;
    }
  }
  return out;
}

}  // namespace osprey::driver
