// `osprey sweep SWEEP.toml [-o DIR] [--group-size N] [--batch K] [--quiet]`: an ensemble of
// cases, each a base case file plus overrides, run by groups of ranks.
//
//   [sweep]
//   base = "case.toml"          # relative to the sweep file
//   group_size = 1              # ranks per case (--group-size overrides)
//   output = "out/sweep"        # -o overrides
//   set = { "run.max_iterations" = 50 }   # overrides of every case (optional)
//   [grid]                      # product of these value lists ...
//   "flow.mach" = [0.5, 0.7]
//   "multigrid.levels" = [1, 2]
//   [[cases]]                   # ... and/or a list, one table of overrides per case
//   "flow.mach" = 0.8
//
// MPI_COMM_WORLD is split into groups of `group_size` consecutive ranks that
// take the cases from a shared queue (driver/ensemble.hpp). Each case runs like
// `osprey run` on its group's communicator (kernels/parallel.hpp) into DIR/case_NNN; its errors are
// caught, written to DIR/case_NNN/error.txt and end only that case. World rank 0 then gathers the
// per-case summary.json / error.txt into DIR/sweep.csv.
#include <toml++/toml.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/config.hpp"
#include "core/error.hpp"
#include "driver/commands.hpp"
#include "driver/ensemble.hpp"
#include "driver/environment.hpp"
#include "driver/steady_batch.hpp"
#include "kernels/parallel.hpp"

namespace osprey::driver {
namespace {

namespace fs = std::filesystem;

struct SweepArgs {
  std::string file;
  std::string out_dir;
  int group_size = 0;  // 0: from the file
  int batch = 1;       // --batch K: up to K steady cases that differ in their free stream at once
  bool quiet = false;
};

// One case: its overrides as (key, TOML value text), in the order given.
struct SweepCase {
  std::vector<std::pair<std::string, std::string>> overrides;
};

struct SweepPlan {
  std::string base;  // absolute path of the base case file
  std::string out;
  int group_size = 1;
  std::vector<std::string> common;  // "key=value" for every case
  std::vector<std::string> keys;    // override keys, table column order
  std::vector<SweepCase> cases;
};

// Shortest decimal text that reads back as the same double (0.6, not 0.59999999999999998).
std::string shortest(double v) {
  char b[40];
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  std::string t = b;
  // Keep it a TOML float (an integer-looking "2" would be read as an integer).
  if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
  return t;
}

// TOML text of a scalar (what `--set key=value` expects).
std::string value_text(const toml::node& n, const std::string& where) {
  std::ostringstream os;
  if (auto s = n.as_string()) {
    os << *s;  // quoted, escaped
  } else if (auto d = n.as_floating_point()) {
    os << shortest(d->get());
  } else if (auto i = n.as_integer()) {
    os << i->get();
  } else if (auto v = n.as_boolean()) {
    os << (v->get() ? "true" : "false");
  } else if (auto a = n.as_array()) {
    os << "[";
    for (size_t k = 0; k < a->size(); ++k) os << (k ? ", " : "") << value_text(*a->get(k), where);
    os << "]";
  } else {
    throw InputError(where + ": an override must be a string, number, boolean or list");
  }
  return os.str();
}

void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (auto&& [k, v] : t) {
    const std::string key =
        prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (auto sub = v.as_table())
      flatten(*sub, key, out);
    else
      out.emplace_back(key, &v);
  }
}

SweepPlan read_plan(const SweepArgs& a) {
  toml::table t;
  try {
    // toml++ recurses once per dotted key part: a key of tens of thousands of
    // parts overflows the stack (tests/fuzz/README.md); refused before it.
    check_toml_key_depth(read_file_bytes(a.file), a.file);
    t = toml::parse_file(a.file);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << a.file << ": " << e.description() << " (line " << e.source().begin.line << ")";
    throw InputError(os.str());
  }
  const std::string src = a.file;
  SweepPlan p;
  const toml::table* sw = t["sweep"].as_table();
  if (!sw) throw InputError(src + ": missing [sweep] table");
  for (auto&& [k, v] : *sw) {
    const std::string key(k.str());
    if (key != "base" && key != "group_size" && key != "output" && key != "set")
      throw InputError(src + ": unknown key sweep." + key +
                       " (expected base, group_size, output, set)");
  }
  auto base = (*sw)["base"].value<std::string>();
  if (!base) throw InputError(src + ": sweep.base (the base case file) is required");
  fs::path bp(*base);
  if (bp.is_relative()) bp = fs::path(a.file).parent_path() / bp;
  if (!fs::exists(bp)) throw InputError(src + ": sweep.base: no file " + bp.string());
  p.base = fs::absolute(bp).lexically_normal().string();
  p.group_size = static_cast<int>((*sw)["group_size"].value_or<int64_t>(1));
  if (a.group_size > 0) p.group_size = a.group_size;
  if (p.group_size < 1) throw InputError(src + ": sweep.group_size must be at least 1");
  p.out = a.out_dir.empty()
              ? (*sw)["output"].value_or<std::string>("out/" + fs::path(a.file).stem().string())
              : a.out_dir;
  if (auto set = (*sw)["set"].as_table()) {
    std::vector<std::pair<std::string, const toml::node*>> flat;
    flatten(*set, "", flat);
    for (auto& [k, v] : flat)
      p.common.push_back(k + "=" + value_text(*v, src + ": sweep.set." + k));
  }
  auto add_key = [&](const std::string& k) {
    if (std::find(p.keys.begin(), p.keys.end(), k) == p.keys.end()) p.keys.push_back(k);
  };
  // Grid: the product of the value lists, the last key varying fastest.
  if (auto g = t["grid"].as_table()) {
    std::vector<std::pair<std::string, const toml::node*>> flat;
    flatten(*g, "", flat);
    std::vector<std::pair<std::string, std::vector<std::string>>> axes;
    for (auto& [k, v] : flat) {
      const auto* arr = v->as_array();
      if (!arr || arr->empty())
        throw InputError(src + ": grid." + k + " must be a non-empty list of values");
      std::vector<std::string> vals;
      for (auto&& e : *arr) vals.push_back(value_text(e, src + ": grid." + k));
      axes.emplace_back(k, vals);
      add_key(k);
    }
    if (!axes.empty()) {
      std::vector<size_t> idx(axes.size(), 0);
      while (true) {
        SweepCase c;
        for (size_t d = 0; d < axes.size(); ++d)
          c.overrides.emplace_back(axes[d].first, axes[d].second[idx[d]]);
        p.cases.push_back(c);
        size_t d = axes.size();
        while (d > 0 && ++idx[d - 1] == axes[d - 1].second.size()) idx[--d] = 0;
        if (d == 0) break;
      }
    }
  }
  if (auto list = t["cases"].as_array()) {
    for (size_t n = 0; n < list->size(); ++n) {
      const auto* ct = list->get(n)->as_table();
      if (!ct) throw InputError(src + ": [[cases]] entries must be tables of overrides");
      std::vector<std::pair<std::string, const toml::node*>> flat;
      flatten(*ct, "", flat);
      SweepCase c;
      for (auto& [k, v] : flat) {
        c.overrides.emplace_back(k,
                                 value_text(*v, src + ": cases[" + std::to_string(n) + "]." + k));
        add_key(k);
      }
      p.cases.push_back(c);
    }
  }
  for (auto&& [k, v] : t) {
    const std::string key(k.str());
    if (key != "sweep" && key != "grid" && key != "cases")
      throw InputError(src + ": unknown table [" + key + "] (expected [sweep], [grid], [[cases]])");
  }
  if (p.cases.empty()) throw InputError(src + ": no cases (give a [grid] or [[cases]])");
  return p;
}

std::string case_dir(const SweepPlan& p, size_t k) {
  char b[32];
  std::snprintf(b, sizeof b, "case_%03zu", k);
  return p.out + "/" + b;
}

std::string csv_field(std::string s) {
  for (auto& ch : s)
    if (ch == '\n' || ch == '\r') ch = ' ';
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

std::string json_cell(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v.get<double>());
    return b;
  }
  return v.dump();
}

// DIR/sweep.csv: one row per case with its overrides, status, error and the
// keys of its summary.json (the union over the cases, first-seen order).
void write_table(const SweepPlan& p, const std::vector<int>& group_of) {
  std::vector<nlohmann::json> sums(p.cases.size());
  std::vector<std::string> errors(p.cases.size());
  std::vector<std::string> skeys;
  for (size_t k = 0; k < p.cases.size(); ++k) {
    const std::string d = case_dir(p, k);
    std::ifstream e(d + "/error.txt");
    if (e) {
      std::getline(e, errors[k]);
      continue;
    }
    std::ifstream s(d + "/summary.json");
    if (!s) {
      errors[k] = "no summary.json (the case did not finish)";
      continue;
    }
    try {
      s >> sums[k];
    } catch (const std::exception& x) {
      errors[k] = std::string("unreadable summary.json: ") + x.what();
      continue;
    }
    // The table's own columns win (summary.json's "status" is the run's,
    // the table's says whether the case failed).
    static const std::vector<std::string> own = {"index", "folder", "group", "status", "error"};
    for (auto& [key, v] : sums[k].items())
      if (!v.is_object() && !v.is_array() &&
          std::find(skeys.begin(), skeys.end(), key) == skeys.end() &&
          std::find(own.begin(), own.end(), key) == own.end())
        skeys.push_back(key);
  }
  std::ostringstream os;
  os << "index,folder,group,status";
  for (auto& k : p.keys) os << "," << csv_field(k);
  for (auto& k : skeys) os << "," << csv_field(k);
  os << ",error\n";
  for (size_t k = 0; k < p.cases.size(); ++k) {
    os << k << "," << fs::path(case_dir(p, k)).filename().string() << "," << group_of[k] << ","
       << (errors[k].empty() ? "ok" : "failed");
    std::map<std::string, std::string> ov(p.cases[k].overrides.begin(), p.cases[k].overrides.end());
    for (auto& key : p.keys) {
      std::string v = ov.count(key) ? ov[key] : "";
      if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
      os << "," << csv_field(v);
    }
    for (auto& key : skeys)
      os << "," << (sums[k].contains(key) ? csv_field(json_cell(sums[k][key])) : "");
    os << "," << csv_field(errors[k]) << "\n";
  }
  write_file_atomic(p.out + "/sweep.csv", os.str());
}

int run_sweep(const SweepArgs& a) {
  const SweepPlan p = read_plan(a);
  if (a.batch > 1 && p.group_size > 1)
    throw InputError("--batch: a batch runs on one rank (use groups of one rank: --group-size 1)");
  const bool wroot = Environment::root();
  par::root_only([&] {
    std::error_code ec;
    fs::create_directories(p.out, ec);
    if (ec) throw IoError(p.out + ": cannot create the output folder: " + ec.message());
  });
  std::vector<int> group_of(p.cases.size(), -1);
  Ensemble ens(p.group_size);
  const int group = ens.group();
  if (wroot && !a.quiet)
    std::cout << "osprey sweep " << a.file << ": " << p.cases.size() << " cases, "
              << Environment::size() << " rank(s) in " << ens.groups() << " group(s) of "
              << p.group_size << ", base " << p.base << std::endl;
  std::vector<SweepCaseRun> runs(p.cases.size());
  for (size_t k = 0; k < p.cases.size(); ++k) {
    runs[k] = {p.base, case_dir(p, k), p.common};
    for (auto& [key, v] : p.cases[k].overrides) runs[k].sets.push_back(key + "=" + v);
  }
  // The queue hands out batches: consecutive cases whose options differ only
  // in the free stream, up to --batch of them; any other case alone.
  std::vector<std::vector<size_t>> batches;
  std::string prev;
  for (size_t k = 0; k < runs.size(); ++k) {
    const std::string key = a.batch > 1 ? steady_batch_key(runs[k]) : std::string();
    if (!key.empty() && key == prev && static_cast<int>(batches.back().size()) < a.batch)
      batches.back().push_back(k);
    else
      batches.push_back({k});
    prev = key;
  }
  if (wroot && !a.quiet && a.batch > 1)
    std::cout << "--batch " << a.batch << ": " << batches.size() << " batch(es)" << std::endl;
  std::vector<int> mine;
  for (long b = ens.next(); b < static_cast<long>(batches.size()); b = ens.next()) {
    const std::vector<size_t>& bk = batches[b];
    if (ens.group_root())
      for (size_t k : bk) {
        fs::create_directories(runs[k].out);
        fs::remove(runs[k].out + "/error.txt");
      }
    std::vector<std::string> err(bk.size());
    try {
      const Ensemble::OnGroup on(ens);
      if (bk.size() == 1) {
        run_case_file(p.base, runs[bk[0]].out, runs[bk[0]].sets, true);
      } else {
        std::vector<SweepCaseRun> these;
        for (size_t k : bk) these.push_back(runs[k]);
        err = run_steady_batch(these, true);
      }
    } catch (const std::exception& e) {
      for (auto& x : err) x = e.what();
    }
    for (size_t q = 0; q < bk.size(); ++q) {
      const size_t k = bk[q];
      if (ens.group_root()) {
        if (!err[q].empty()) write_file_atomic(runs[k].out + "/error.txt", err[q] + "\n");
        if (!a.quiet) {
          std::ostringstream l;
          l << "case " << k << " (group " << group;
          if (bk.size() > 1) l << ", batch of " << bk.size();
          l << "):";
          for (auto& [key, v] : p.cases[k].overrides) l << " " << key << "=" << v;
          l << (err[q].empty() ? "  ok" : "  FAILED: " + err[q]) << "\n";
          std::cout << l.str() << std::flush;
        }
      }
      mine.push_back(static_cast<int>(k));
    }
  }
  // Which group ran which case, for the table (group leaders' lists to rank 0).
  for (int k : mine) group_of[k] = group;
#ifdef OSPREY_HAVE_MPI
  std::vector<int> all(p.cases.size(), -1);
  MPI_Reduce(group_of.data(), all.data(), static_cast<int>(group_of.size()), MPI_INT, MPI_MAX, 0,
             MPI_COMM_WORLD);
  group_of = all;
#endif
  int failed = 0;
  par::root_only([&] {
    write_table(p, group_of);
    for (size_t k = 0; k < p.cases.size(); ++k) failed += fs::exists(case_dir(p, k) + "/error.txt");
    if (!a.quiet)
      std::cout << "sweep done: " << p.cases.size() - failed << " ok, " << failed
                << " failed; table " << p.out << "/sweep.csv" << std::endl;
  });
#ifdef OSPREY_HAVE_MPI
  MPI_Bcast(&failed, 1, MPI_INT, 0, MPI_COMM_WORLD);
#endif
  // Exit status 5: the sweep ran, but some cases failed (the table says which).
  return failed ? 5 : 0;
}

}  // namespace

void add_sweep_command(CLI::App& app, CommandResult& result) {
  auto args = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand(
      "sweep", "Run an ensemble of cases (a list or grid of overrides) over MPI groups");
  cmd->add_option("sweep", args->file, "Sweep file (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->out_dir,
                  "Output folder (default: sweep.output or out/<sweep>)");
  cmd->add_option("-g,--group-size", args->group_size, "Ranks per case (default: sweep.group_size)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--batch", args->batch,
                  "Run up to K consecutive steady Euler cases that differ only in flow.mach / "
                  "flow.alpha_deg as one batch (docs/batch.md)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("-q,--quiet", args->quiet, "No progress output");
  cmd->callback([args, &result]() { result.exit_code = run_sweep(*args); });
}

}  // namespace osprey::driver
