// Case-file options of the structure library, declared once in an
// osprey::Schema (type, default, range, doc) and read back from a validated
// Config. Split by section so other commands reuse what they need:
//   [structure]  the typical section and its integrator (also `osprey run`'s aeroelastic cases)
//   [motion]     excitation: release procedure, free initial state, sinusoidal pitch/heave
//   [flutter]    the V_F search (osprey flutter-boundary)
//   [analytic]   the analytic thin-airfoil model and its time-domain settings
//   [rom]        reduced-order aerodynamics: identification design and use (osprey identify)
#pragma once
#include "core/config.hpp"
#include "structure/flutter.hpp"
#include "structure/rom.hpp"
#include "structure/structural_model.hpp"
#include "structure/typical_section.hpp"

namespace osprey::structure {

void declare_structure_options(Schema& s);
void declare_motion_options(Schema& s);
void declare_flutter_options(Schema& s);  // [flutter] and [analytic]
void declare_rom_options(Schema& s);      // [rom]: identification and use of reduced-order models
// Everything `osprey flutter-boundary` reads.
Schema flutter_boundary_schema();

SectionParams section_from_config(const Config& c);
StartMethod start_from_config(const Config& c);
MotionSpec motion_from_config(const Config& c);
FlutterSearchOptions flutter_search_from_config(const Config& c);
TimeDomainSettings time_domain_from_config(const Config& c);
ThinAirfoilKind thin_airfoil_from_config(const Config& c);
AnalyticAeroModel::Method analytic_method_from_config(const Config& c);
RomOptions rom_options_from_config(const Config& c);

}  // namespace osprey::structure
