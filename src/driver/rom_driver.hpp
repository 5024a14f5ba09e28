// Reduced-order aerodynamics from the CFD (issue 26, docs/rom.md): the
// identification runs of a case file (prescribed designed excitations from the
// converged steady state), the model's JSON file, and the V-g analysis of the
// section with it. The identification itself and the eigenproblem are host
// code in src/structure (rom.hpp, rom_flutter.hpp); this file only runs the
// flow solver and moves plain records and matrices between the two.
#pragma once
#include <string>
#include <vector>

#include "structure/rom.hpp"
#include "structure/rom_flutter.hpp"

namespace osprey {
class Schema;
}

namespace osprey::driver {

// The options of `osprey identify`: a case file's (those of `osprey run`) and [rom].
const Schema& identify_schema();

// One prescribed-excitation CFD run of `case_file` at `mach` (with `sets`, the
// caller's overrides, applied first), its record in the ROM's units: u = (h/b,
// alpha [rad]), y = (C_l - C_l0, C_m - C_m0) about the elastic axis, step
// ds = U* dtau semichords. `dir` (may be empty): response.csv, steps.csv and
// case.toml of the run. A finished run of the same case.toml already in `dir`
// (a stopped search started again) is read back instead of run again.
struct CfdRecord {
  structure::IdentificationRecord record;
  double cl0 = 0.0, cm0 = 0.0;
  double seconds = 0.0;
  long long steps = 0, unconverged_steps = 0;
};
CfdRecord run_excitation(const std::string& case_file, const std::vector<std::string>& sets,
                         double mach, const structure::ExcitationSpec& x, int steps_per_period,
                         const std::string& dir, bool quiet);

// The identification, validation and (rom.linearity_check) linearity runs and
// the model identified from them; each run's folder under `dir` (may be empty).
structure::RomIdentification identify_cfd(const std::string& case_file,
                                          const std::vector<std::string>& sets, double mach,
                                          const structure::RomOptions& o, const std::string& dir,
                                          bool quiet);

// rom.json: the model (A, B, C, D, step, band, Mach, steady loads), the order
// selection, the fit, validation and linearity errors. Read back with the
// file and the key named in every InputError.
void write_rom_json(const std::string& path, const structure::RomIdentification& r,
                    const structure::RomOptions& o, const std::string& source);
structure::StateSpaceRom read_rom_json(const std::string& path);
// The same from the text of such a file (`path` names it in messages).
structure::StateSpaceRom parse_rom_json(const std::string& text, const std::string& path);
// The text write_rom_json writes.
std::string rom_json_text(const structure::RomIdentification& r, const structure::RomOptions& o,
                          const std::string& source);

// CSV of a record beside the model's outputs: s, h_over_b, alpha_deg, dcl, dcm, dcl_model,
// dcm_model.
void write_record_csv(const std::string& path, const structure::IdentificationRecord& r,
                      const Eigen::MatrixXd& model);

// A record written by write_record_csv (the model columns are not read); the
// step from the s column. InputError naming the file and line.
structure::IdentificationRecord read_record_csv(const std::string& path);

// modes.csv of the V-g analysis: every traced root against V_F.
std::string modes_csv(const std::vector<structure::RomModeSample>& samples, double mach);

}  // namespace osprey::driver
