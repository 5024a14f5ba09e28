// `osprey ibl INPUT.csv --mach M --reynolds Re --ncrit N [-o DIR]`: stand-alone
// transition prediction (SPEC §10) on a surface given as x, y and either the
// edge speed ue = U_e/U_inf (signed as in an XFOIL DUMP, or a magnitude; used as
// given) or the pressure coefficient cp (converted by the isentropic
// relation). The rows must run from one trailing edge around the leading edge
// to the other (check_surface_order); a C_p above the stagnation value is
// clipped and reported within kCpStagnationTolerance, refused beyond it.
// Writes DIR/bl.csv, DIR/summary.json and DIR/bl.png.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "driver/commands.hpp"
#include "driver/environment.hpp"
#include "driver/plotting.hpp"
#include "kernels/parallel.hpp"
#include "transition/surface_csv.hpp"
#include "transition/transition.hpp"

namespace osprey::driver {
namespace {

using nlohmann::json;
namespace tr = osprey::transition;

struct IblOptions {
  std::string file, out;
  double mach = 0.0, reynolds = 0.0, ncrit = 9.0;
  std::string model = "xfoil", closure, envelope, viscosity = "sutherland";
  std::string laminar_separation = "transition";
  double tw_te = 0.0;  // 0: adiabatic wall
  double recovery = std::sqrt(0.72);
  double t_inf = 288.15, gamma = 1.4;
  std::optional<double> xtr_upper, xtr_lower;
  bool no_plots = false, quiet = false;
};

const char* kind_name(tr::TransitionKind k) {
  switch (k) {
    case tr::TransitionKind::Free:
      return "free";
    case tr::TransitionKind::Forced:
      return "forced";
    case tr::TransitionKind::LaminarSeparation:
      return "laminar_separation";
    default:
      return "none";
  }
}

json opt(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

tr::TransitionOptions build_options(const IblOptions& o) {
  tr::TransitionOptions t;
  tr::BoundaryLayerModel& m = t.model;
  // Presets; --closure and --envelope override their half.
  if (o.model == "xfoil") {
    m.closure = tr::ClosureModel::Xfoil699;
    m.envelope = tr::EnvelopeModel::Xfoil699;
  } else if (o.model == "drela1987") {
    m.closure = tr::ClosureModel::DrelaGiles1987;
    m.envelope = tr::EnvelopeModel::DrelaGiles1987;
  } else {  // sturdza: the seed's variant of the published model
    m.closure = tr::ClosureModel::DrelaGiles1987;
    m.envelope = tr::EnvelopeModel::Sturdza;
  }
  if (o.closure == "xfoil") m.closure = tr::ClosureModel::Xfoil699;
  if (o.closure == "drela1987") m.closure = tr::ClosureModel::DrelaGiles1987;
  if (o.envelope == "xfoil") m.envelope = tr::EnvelopeModel::Xfoil699;
  if (o.envelope == "drela1987") m.envelope = tr::EnvelopeModel::DrelaGiles1987;
  if (o.envelope == "sturdza") m.envelope = tr::EnvelopeModel::Sturdza;
  m.viscosity =
      o.viscosity == "xfoil" ? tr::ViscosityLaw::XfoilSqrtT : tr::ViscosityLaw::Sutherland;
  m.n_crit = o.ncrit;
  m.tw_te = o.tw_te;
  m.recovery = o.recovery;
  m.laminar_bubbles = o.laminar_separation == "bubble";
  t.forced_xtr_upper = o.xtr_upper;
  t.forced_xtr_lower = o.xtr_lower;
  return t;
}

json surface_json(const tr::SurfaceResult& s) {
  json j;
  j["transition"] = kind_name(s.kind);
  j["x_tr"] = s.x_tr;
  j["s_tr"] = s.s_tr;
  j["n_tr"] = s.n_tr;
  j["re_theta_tr"] = s.re_theta_tr;
  j["re_x_tr"] = s.re_x_tr;
  j["separation"] = opt(s.x_separation);
  j["separation_kind"] =
      s.x_separation ? json(s.separation_laminar ? "laminar" : "turbulent") : json(nullptr);
  j["stations"] = s.faces.size();
  j["newton_failures"] = s.bl.newton_failures;
  j["inverse_stations"] = s.bl.inverse_stations;
  return j;
}

void run_ibl(const IblOptions& o) {
  namespace fs = std::filesystem;
  const auto t0 = std::chrono::steady_clock::now();
  tr::FreeStream free;
  free.mach = o.mach;
  free.reynolds = o.reynolds;
  free.gamma = o.gamma;
  free.t_inf = o.t_inf;
  free.p_inf = 1.0 / o.gamma;
  const tr::SurfaceTable table = tr::read_surface_csv(o.file);
  tr::CpClipping clip;
  tr::WallSurface wall = tr::wall_surface_from_table(table, free, &clip);
  const bool cp_input = table.quantity == tr::SurfaceQuantity::PressureCoefficient;
  if (cp_input && clip.clipped > 0 && !o.quiet) {
    std::cerr << "warning: " << o.file << ": " << clip.clipped << " cp value"
              << (clip.clipped > 1 ? "s" : "") << " above the stagnation value C_p0 = " << clip.cp0
              << " (M " << o.mach << ") by at most " << clip.max_excess << " (line "
              << clip.max_excess_line << "), within the tolerance " << clip.tolerance
              << ": clipped to C_p0 (U_e = 0)\n";
  }
  const tr::TransitionOptions topt = build_options(o);
  tr::TransitionResult r;
  try {
    r = tr::predict_transition(wall, topt);
  } catch (const InputError& e) {
    const std::string what = e.what();
    throw InputError(o.file + ": " + what +
                     (what.find("face") != std::string::npos
                          ? " (faces are the data rows in file order, numbered from 0)"
                          : ""));
  }
  const double solve_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::string out =
      o.out.empty() ? "out/" + fs::path(o.file).stem().string() + "_ibl" : o.out;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw IoError(out + ": cannot create the output folder: " + ec.message());

  write_file_atomic(out + "/bl.csv", tr::format_bl_csv(r));
  const tr::BoundaryLayerModel& m = topt.model;
  json j;
  j["source"] = o.file;
  j["input"] = cp_input ? "cp" : "ue";
  // Never silent: how many C_p were clipped to the stagnation value, by how much, where.
  j["cp_above_stagnation"] =
      cp_input
          ? json{{"cp0", clip.cp0},
                 {"tolerance", clip.tolerance},
                 {"clipped", clip.clipped},
                 {"max_excess", clip.clipped > 0 ? json(clip.max_excess) : json(nullptr)},
                 {"max_excess_line", clip.clipped > 0 ? json(clip.max_excess_line) : json(nullptr)}}
          : json(nullptr);
  j["mach"] = o.mach;
  j["reynolds"] = o.reynolds;
  j["ncrit"] = o.ncrit;
  j["xtr_upper"] = r.upper.x_tr;
  j["xtr_lower"] = r.lower.x_tr;
  j["separation_upper"] = opt(r.upper.x_separation);
  j["separation_lower"] = opt(r.lower.x_separation);
  j["transition_upper"] = kind_name(r.upper.kind);
  j["transition_lower"] = kind_name(r.lower.kind);
  j["upper"] = surface_json(r.upper);
  j["lower"] = surface_json(r.lower);
  j["stagnation"] = {{"x", r.stagnation.x},
                     {"y", r.stagnation.y},
                     {"s", r.stagnation.s},
                     {"from_sign_change", r.stagnation.signed_input}};
  j["model"] = {{"closure", m.closure == tr::ClosureModel::Xfoil699 ? "xfoil" : "drela1987"},
                {"envelope", m.envelope == tr::EnvelopeModel::Xfoil699         ? "xfoil"
                             : m.envelope == tr::EnvelopeModel::DrelaGiles1987 ? "drela1987"
                                                                               : "sturdza"},
                {"viscosity", o.viscosity},
                {"tw_te", o.tw_te > 0.0 ? json(o.tw_te) : json("adiabatic")},
                {"recovery", o.recovery},
                {"laminar_separation", o.laminar_separation},
                {"forced_xtr_upper", opt(o.xtr_upper)},
                {"forced_xtr_lower", opt(o.xtr_lower)}};
  j["solve_time_s"] = solve_s;
  write_file_atomic(out + "/summary.json", j.dump(2) + "\n");

  if (!o.quiet) {
    auto sep = [](const tr::SurfaceResult& s) {
      return s.x_separation ? std::to_string(*s.x_separation) : std::string("none");
    };
    std::cout << "x_tr upper " << r.upper.x_tr << " (" << kind_name(r.upper.kind) << "), lower "
              << r.lower.x_tr << " (" << kind_name(r.lower.kind) << "); separation upper "
              << sep(r.upper) << ", lower " << sep(r.lower) << "\n"
              << "wrote " << out << "/bl.csv, " << out << "/summary.json\n";
    if (r.upper.bl.newton_failures + r.lower.bl.newton_failures > 0) {
      std::cerr << "warning: " << r.upper.bl.newton_failures + r.lower.bl.newton_failures
                << " stations did not converge (kept the previous state)\n";
    }
  }
  if (!o.no_plots)
    run_plot_script("plot_bl.py", {out + "/bl.csv", out + "/summary.json", out + "/bl.png"},
                    o.quiet);
}

}  // namespace

void add_ibl_command(CLI::App& app, CommandResult& result) {
  auto o = std::make_shared<IblOptions>();
  auto* cmd = app.add_subcommand(
      "ibl",
      "Transition prediction on a surface: compressible integral boundary layer and e^N envelope "
      "(XFOIL 6.99 closure by default), Cebeci intermittency");
  cmd->add_option(
         "input", o->file,
         "INPUT.csv with a header and columns x,y,ue (U_e/U_inf, signed or magnitude) or "
         "x,y,cp; rows from the upper trailing edge over the leading edge to the lower one (x "
         "falling to the leading edge, then rising; either direction), cp at most 0.001 above "
         "the stagnation value")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--mach", o->mach, "free-stream Mach number")
      ->required()
      ->check(CLI::Range(0.0, 0.99));
  cmd->add_option("--reynolds", o->reynolds, "Reynolds number on the chord")
      ->required()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--ncrit", o->ncrit, "critical amplification N_crit (default 9)")
      ->check(CLI::Range(0.1, 30.0));
  cmd->add_option("-o,--output", o->out, "output folder (default out/<stem>_ibl)");
  cmd->add_option("--model", o->model,
                  "xfoil (XFOIL 6.99 closure and envelope, default) | drela1987 (Drela & Giles "
                  "1987 published forms) | sturdza (drela1987 with Sturdza's T_w/T_e factors)")
      ->check(CLI::IsMember({"xfoil", "drela1987", "sturdza"}));
  cmd->add_option("--closure", o->closure, "override the preset's closure: xfoil | drela1987")
      ->check(CLI::IsMember({"xfoil", "drela1987"}));
  cmd->add_option("--envelope", o->envelope,
                  "override the preset's envelope: xfoil | drela1987 | sturdza")
      ->check(CLI::IsMember({"xfoil", "drela1987", "sturdza"}));
  cmd->add_option("--tw-te", o->tw_te,
                  "Sturdza envelope: fixed wall/edge temperature ratio T_w/T_e (default: adiabatic "
                  "wall from --recovery)")
      ->check(CLI::Range(0.2, 5.0));
  cmd->add_option("--recovery", o->recovery,
                  "recovery factor of the adiabatic wall (default sqrt(0.72))")
      ->check(CLI::Range(0.0, 1.5));
  cmd->add_option(
         "--viscosity", o->viscosity,
         "mu(T) in Re_theta: sutherland (default) | xfoil (mu ~ T^0.5, XFOIL 6.99's solver)")
      ->check(CLI::IsMember({"sutherland", "xfoil"}));
  cmd->add_option("--t-inf", o->t_inf, "free-stream temperature in K (Sutherland's law)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--gamma", o->gamma, "ratio of specific heats")->check(CLI::Range(1.01, 1.99));
  cmd->add_option("--xtr-upper", o->xtr_upper, "forced transition x/c on the upper surface");
  cmd->add_option("--xtr-lower", o->xtr_lower, "forced transition x/c on the lower surface");
  cmd->add_option("--laminar-separation", o->laminar_separation,
                  "transition (set transition at laminar separation, the seed's direct method, "
                  "default) | bubble (march on through a laminar bubble as XFOIL does)")
      ->check(CLI::IsMember({"transition", "bubble"}));
  cmd->add_flag("--no-plots", o->no_plots, "skip the PNG");
  cmd->add_flag("--quiet", o->quiet, "print nothing but errors");
  cmd->callback([o, &result]() {
    par::root_only([&] { run_ibl(*o); });  // its error on every rank
    result.exit_code = 0;
  });
}

}  // namespace osprey::driver
