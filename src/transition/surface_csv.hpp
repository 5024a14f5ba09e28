// Text input and output of `osprey ibl`: the surface CSV (x, y and either the
// edge speed ue = U_e/U_inf or the pressure coefficient cp, one row per
// surface point in XFOIL DUMP order) and the per-face boundary-layer table.
//
// Row order (check_surface_order): from one trailing edge around the leading
// edge to the other, i.e. x does not rise from the first row to the row of
// smallest x (the leading edge) and does not fall after it; consecutive rows
// are distinct points; at least kMinFacesPerSide rows on either side of the
// leading-edge row. Either direction (upper or lower trailing edge first); the
// orientation tells the surfaces apart (surface.hpp). Anything else (shuffled
// or sorted rows, each surface from its leading edge, a wake appended) is
// refused: the march would run along another surface and give another answer.
#pragma once
#include <string>
#include <vector>

#include "transition/surface.hpp"
#include "transition/transition.hpp"

namespace osprey::transition {

enum class SurfaceQuantity { EdgeSpeed, PressureCoefficient };

struct SurfaceTable {
  std::string path;
  SurfaceQuantity quantity = SurfaceQuantity::EdgeSpeed;
  std::vector<double> x, y, value;  // value: ue or cp
  std::vector<int> line;            // file line (from 1) of each row, for messages
};

// Reads a CSV with a header line naming the columns (case and spaces
// ignored; others than x, y, ue/cp are skipped). Blank lines and lines
// starting with '#' are skipped. Checks the row order (check_surface_order).
// Throws InputError naming the file, the line, the column and the reason.
SurfaceTable read_surface_csv(const std::string& path);

// Parses CSV text; `name` is used in error messages. Syntax and finite values
// only: read_surface_csv adds check_surface_order.
SurfaceTable parse_surface_csv(const std::string& text, const std::string& name);

// Throws InputError "<path>:<line>: <reason>" unless the rows are in the order
// described above.
void check_surface_order(const SurfaceTable& t);

// Isentropic stagnation pressure coefficient at M_inf:
// C_p0 = 2/(gamma M^2) [(1 + (gamma-1)/2 M^2)^(gamma/(gamma-1)) - 1], 1 at M = 0.
double stagnation_cp(const FreeStream& fs);

// The largest C_p above stagnation_cp that is clipped (to C_p0, U_e = 0) rather
// than refused. It admits the print rounding of C_p and the Karman-Tsien C_p of
// XFOIL's CPWR, whose stagnation value exceeds the isentropic one by 6.7e-5 at
// M 0.16 and 8.7e-4 at M 0.3; a larger excess (a wrong --mach, Karman-Tsien data
// at a higher Mach number, a solver overshoot) does not follow the isentropic
// relation the column is converted with and is an error.
inline constexpr double kCpStagnationTolerance = 1e-3;

// What wall_surface_from_table did with C_p above the stagnation value.
struct CpClipping {
  double cp0 = 1.0;  // stagnation_cp at the free stream
  double tolerance = kCpStagnationTolerance;
  int clipped = 0;          // rows with cp0 < C_p <= cp0 + tolerance
  double max_excess = 0.0;  // largest C_p - cp0 of those
  int max_excess_line = 0;  // its file line (0: none clipped)
};

// A WallSurface from the table: ue as given (no isentropic recomputation),
// cp converted to |U_e|/U_inf by the isentropic relation. C_p above C_p0 by at
// most kCpStagnationTolerance is clipped and counted in `clipping` (when given);
// a larger excess throws InputError naming the file and the line.
WallSurface wall_surface_from_table(const SurfaceTable& t, const FreeStream& fs,
                                    CpClipping* clipping = nullptr);

// Per-face table: surface, s, x, ue, theta, dstar, H, Hk, cf, N, gamma, then y,
// x_c, re_theta, cf_inf, sqrt_ctau, regime, inverse. Upper surface from the
// stagnation point to the trailing edge, then the lower one.
std::string format_bl_csv(const TransitionResult& r);

}  // namespace osprey::transition
