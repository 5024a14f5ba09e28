// Outputs of viscous runs: the wall columns of surface.csv (C_f, y+ of the
// first cell, delta* and theta from the RANS profiles as in the seed's
// (5.2)-(5.3)), the cell fields of flow.h5 (eddy viscosity, nu~, wall
// distance, intermittency) and their restart input.
#pragma once
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "driver/flow_solver.hpp"
#include "io/flow_file.hpp"

namespace osprey::driver {

// Per wall face, in the order of wall_face_data.
//  cf       tau_w . t / q_inf, t the wall tangent in the direction of the outer
//           flow there (negative: reversed flow at the wall, separation);
//  cf_edge  tau_w . t / (rho_e U_e^2 / 2) with the isentropic edge state of
//           the wall pressure (SPEC §10), as AR-138 and the seed's figure 2.9 give C_f;
//  yplus    rho_w u_tau h / mu_w, h the height of the first cell;
//  dstar, theta  (5.2), (5.3): integrals along the grid line from the wall face
//           (trapezoidal rule on the distances of the cell centroids from the
//           wall, wall value U = 0 included) of 1 - rho U / (rho_e U_e) and
//           rho U / (rho_e U_e) (1 - U / U_e), U the velocity component along
//           t, up to the first cell with U >= 0.99 U_e (or, where U does not
//           reach it in the inner three quarters of the line, the cell of
//           largest U in the inner half).
struct ViscousSurface {
  std::vector<double> cf, cf_edge, yplus, dstar, theta, ue;
};
ViscousSurface viscous_surface(FlowSolver& s);

// Cell fields of block b for flow.h5: mu_t / mu_inf, nu~ / nu_inf, rho nu~ (the
// restart variable), wall distance, intermittency (RANS); mu / mu_inf (laminar).
std::vector<std::pair<std::string, std::vector<double>>> viscous_cell_fields(FlowSolver& s, int b);

// Restart: rho nu~ from a file written with viscous_cell_fields (kept at the
// free-stream value when the file has none, e.g. a laminar or Euler start).
void load_viscous_state(FlowSolver& s, const io::FileData& d);

// C_f at x on the first wall segment (linear between face centres), if the
// segment spans x.
std::optional<double> skin_friction_at(FlowSolver& s, double x);

}  // namespace osprey::driver
