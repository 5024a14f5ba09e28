// Fuzz target: the case file of `osprey run` with its --set overrides: the
// schema of the command (driver::declare_case_options), Config::parse (toml++
// and the checks of every key), and the option readers the command calls
// before it builds the grid (run control, solver, unsteady, structure, grid
// and airfoil settings), which check combinations of keys.
// Input: the TOML text, then the overrides ("section.key=value"), each after
// a NUL byte (TOML text has none).
// Check on an accepted case: the run record (Config::dump, written to
// out/<case>/case.toml) reads back to the same values.
#include <cstring>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "driver/case_options.hpp"
#include "driver/unsteady_options.hpp"
#include "fuzz_target.hpp"
#include "mesh/flat_plate.hpp"
#include "mesh/grid_options.hpp"
#include "structure/structure_options.hpp"

using namespace osprey;

namespace {

const Schema& case_schema() {
  static const Schema s = [] {
    Schema r;
    driver::declare_case_options(r);
    return r;
  }();
  return s;
}

bool same_values(const Schema& schema, const Config& a, const Config& b) {
  for (const OptionSpec& o : schema.options()) {
    // The record holds every effective value, defaults included.
    const bool in_a = a.has(o.key) || o.def, in_b = b.has(o.key) || o.def;
    if (in_a != in_b) return false;
    if (!in_a) continue;
    bool eq = true;
    switch (o.type) {
      case OptType::Bool:
        eq = a.boolean(o.key) == b.boolean(o.key);
        break;
      case OptType::Int:
        eq = a.integer(o.key) == b.integer(o.key);
        break;
      case OptType::Real: {
        const double x = a.real(o.key), y = b.real(o.key);
        eq = std::memcmp(&x, &y, sizeof x) == 0;
        break;
      }
      case OptType::String:
      case OptType::Choice:
        eq = a.string(o.key) == b.string(o.key);
        break;
      case OptType::File:
        eq = a.file(o.key) == b.file(o.key);
        break;
      case OptType::RealList: {
        const auto x = a.reals(o.key), y = b.reals(o.key);
        eq = x.size() == y.size() &&
             (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0);
        break;
      }
      case OptType::IntList:
        eq = a.integers(o.key) == b.integers(o.key);
        break;
      case OptType::StringList:
        eq = a.strings(o.key) == b.strings(o.key);
        break;
    }
    if (!eq) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string in = fuzz::text(data, size);
  const size_t end = std::min(in.find('\0'), in.size());
  const std::string toml = in.substr(0, end);
  std::vector<std::string> sets;
  for (size_t at = end; at < in.size();) {
    const size_t next = std::min(in.find('\0', at + 1), in.size());
    sets.push_back(in.substr(at + 1, next - at - 1));
    at = next;
  }
  fuzz::expect_reader_errors([&] {
    const Schema& schema = case_schema();
    const Config c = Config::parse(schema, toml, "case.toml", sets);
    driver::run_control(c);
    driver::solver_options(c);
    if (c.string("case.type") != "steady") {
      driver::unsteady_settings(c);
      structure::section_from_config(c);
      structure::motion_from_config(c);
      structure::start_from_config(c);
    }
    const std::string src = c.string("grid.source");
    if (src == "flatplate") {
      mesh::flat_plate_spec_from(c);
    } else if (src != "plot3d") {
      mesh::cgrid_spec_from(c);
      if (src != "file") mesh::airfoil_from(c);  // a file would be read from disk
    }
    const Config back = fuzz::must_accept("the run record reads back", [&] {
      return Config::parse(schema, c.dump(), "case.toml (dump)");
    });
    FUZZ_CHECK(same_values(schema, c, back),
               "the run record reads back to other values:\n" + c.dump() + "\n---\n" + back.dump());
  });
  return 0;
}
