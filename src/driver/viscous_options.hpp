// Case-file options of the viscous models: [flow] model, Reynolds number,
// temperature, Prandtl numbers and viscosity law; [turbulence] (SA variant,
// far-field nu~, implicit step); [transition] (forced transition); the
// matrix-dissipation keys of [numerics]. Declared into the `osprey run`
// schema by declare_case_options.
#pragma once
#include "core/config.hpp"
#include "driver/viscous_model.hpp"

namespace osprey::driver {

// Declares [flow] viscous keys (flow.model itself is declared with [flow]),
// [turbulence] and [transition].
void declare_viscous_options(Schema& s);

// numerics.dissipation_type and the matrix-dissipation limits (declared here
// with the viscous keys because boundary layers are what they are for).
void matrix_dissipation_options(const Config& c, DissipationParams& d);

// The viscous options of a validated case (mach and gamma from [flow]).
// Throws InputError naming the key when a viscous model lacks flow.reynolds.
ViscousOptions viscous_options(const Config& c, double mach, double gamma);

// The [transition] keys into o.transition (after o.model is set): the mode,
// forced x_tr or trips, and the free-transition model and coupling. Throws
// InputError naming the key for a key that does not fit the mode.
void transition_options(const Config& c, ViscousOptions& o);

}  // namespace osprey::driver
