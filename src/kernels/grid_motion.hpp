// Rigid motion of the grid of every multigrid level (SPEC §4, §8): rotation
// by theta about a pivot (the elastic axis), followed by a translation d, and
// the grid velocities that go with it,
//     x(t) = R(theta) (x0 - p) + p + d,   u_g(x) = d' + theta' e_z x (x - p - d).
// Every geometric quantity of a level is the image of its reference
// (undeflected) value: node coordinates, face centres and centroids are
// transformed, face and direction vectors rotated, volumes unchanged.
//
// Geometric conservation. The face grid speed is the exact integral of
// u_g . n over the face. For a straight face with midpoint x_f and area vector
// S, u_g is linear in x, so that integral is u_g(x_f) . S =
// d' . S + theta' m, m = (e_z x (x_f0 - p)) . S0 (rotation-invariant, so it is
// stored once per face). On a closed cell the sum of d' . S vanishes because
// the face vectors close, and the sum of m vanishes exactly as well:
// m = -(y_f - p_y) S_x + (x_f - p_x) S_y with S = (dy, -dx) telescopes to
// -sum d(|x - p|^2 / 2) = 0 over the cell's node loop. With the volumes
// constant, d(vol)/dt = sum of face grid speeds = 0 holds to round-off, and a
// uniform flow stays uniform (tests/unit/test_grid_motion.cpp). Coarse levels
// carry the sum of their children's m (agglomeration), so the same closure
// holds on every level and the FAS forcing sees consistent grid fluxes.
#pragma once
#include <vector>

#include "kernels/flow_fields.hpp"

namespace osprey {

// Rigid motion in flow units (lengths in chords, time in c / a_inf).
struct RigidMotion {
  Real px = 0, py = 0;            // pivot in the reference grid
  Real theta = 0, theta_dot = 0;  // rotation, counter-clockwise positive
  Real dx = 0, dy = 0;            // translation of the pivot
  Real vx = 0, vy = 0;            // its velocity
};

// The undeflected geometry of one level, kept to transform from (so errors
// never accumulate over many steps), and the face moments m of the header.
struct ReferenceGeometry {
  Field4 xn, si, sj, fci, fcj, sic, sjc, xc;
  Field3 mi, mj;
  Real px = 0, py = 0;
};

// Copies the current (undeflected) geometry of level `g` and computes its
// face moments about (px, py): from the face midpoints on the finest level,
// as the sum of the two children faces of `finer` on a coarse level.
ReferenceGeometry capture_reference(const Geometry& g, Real px, Real py,
                                    const Geometry* finer = nullptr,
                                    const ReferenceGeometry* finer_ref = nullptr);

// Moves level `g` to the motion `m` (whose pivot must be the reference's)
// and sets the grid velocities of `f`: ug at every cell centroid (ghosts
// included) and the face grid speeds vgi, vgj = u_g . S.
void apply_rigid_motion(const Geometry& g, FlowFields& f, const ReferenceGeometry& ref,
                        const RigidMotion& m);

// Batched ensembles: every block b moves with motion[b] (its case's), in the
// same launches as one motion; apply_rigid_motion is this with one motion
// for every block.
void apply_rigid_motions(const Geometry& g, FlowFields& f, const ReferenceGeometry& ref,
                         const std::vector<RigidMotion>& per_block);

// Moves a further point field of level `ref` (b, 2, j, i), e.g. the viscous
// auxiliary-cell centroids ViscousFields::xv, with the grid: `out` = image of
// its reference copy `ref_points` under `m`, like the nodes and centroids.
void move_points(const Field4& out, const Field4& ref_points, const ReferenceGeometry& ref,
                 const RigidMotion& m);

// Copy of a point field (the reference for move_points).
Field4 copy_points(const Field4& points);

// BDF source of dual time stepping on the finest level (SPEC §7):
//   BDF2:           tsrc = vol (-4 W^n + W^(n-1)) / (2 dt),  time_coef = 3 / (2 dt)
//   backward Euler: tsrc = -vol W^n / dt,                     time_coef = 1 / dt
// Volumes are constant under rigid motion, so vol W is the conserved quantity.
// `nvar` variables: NVAR for the mean flow, 1 for rho nu~ (TurbulenceFields::tsrc).
void bdf_source(const Geometry& g, const Field4& tsrc, const Field4& wn, const Field4& wnm1,
                Real dt, bool bdf2, int nvar = NVAR);
// The same with the real time step of each block (a batch of cases).
void bdf_source(const Geometry& g, const Field4& tsrc, const Field4& wn, const Field4& wnm1,
                const std::vector<Real>& dt_per_block, bool bdf2, int nvar = NVAR);

}  // namespace osprey
