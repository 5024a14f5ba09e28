// Multigrid transfer kernels between a level and the next coarser one (2x2
// agglomeration, SPEC §6): volume-weighted restriction of the state, summed
// restriction of residuals, the FAS forcing function, and bilinear
// prolongation of corrections.
#pragma once
#include "kernels/flow_fields.hpp"

namespace osprey {

// coarse(W) = sum(vol_f W_f) / vol_c over the four fine cells, nvar variables.
void restrict_volume_weighted(const Geometry& fine, const Field4& wf, const Geometry& coarse,
                              const Field4& wc, int nvar);

// coarse = sum of the four fine values (residuals are extensive).
void restrict_sum(const Geometry& coarse, const Field4& rf, const Field4& rc, int nvar);

// P_c = restricted fine residual - R_c(W_c^0), both already computed: forcing = rsum - res.
void forcing_function(const Geometry& coarse, const Field4& rsum, const Field4& res_coarse,
                      const Field4& forcing);

// Bilinear prolongation weights (b, 4, j, i) of every fine interior cell from the
// four nearest coarse centroids (its parent and the parent's neighbours towards
// it). Where the quadrilateral of those centroids has an aspect ratio up to
// `max_ar` and contains the fine centroid, the weights come from the inverse
// bilinear map, so linear fields are reproduced exactly; elsewhere (high
// aspect-ratio cells, where that map is ill-conditioned) they are the
// index-space weights 9/16, 3/16, 3/16, 1/16 (exact on affine grids).
Field4 prolongation_weights(const Geometry& fine, const Geometry& coarse, Real max_ar = 4.0);

// wf += sum_k weight_k dwc(k) over fine interior cells (dwc has its ghosts filled).
void prolong_add(const Geometry& fine, const Field4& weights, const Field4& dwc, const Field4& wf,
                 int nvar);

// wf = bilinear interpolation of wc (full-multigrid start: the solution, not a correction).
void prolong_copy(const Geometry& fine, const Field4& weights, const Field4& wc, const Field4& wf,
                  int nvar);

// d = a - b over the interior cells (the coarse-grid correction W_H - I W_h).
void difference(const Geometry& g, const Field4& a, const Field4& b, const Field4& d, int nvar);

// w += theta d over the interior cells, with theta = 1 unless that would take the
// density or pressure of a cell below `keep` times its current value; then the
// largest theta in 1, 1/2, 1/4, ... (down to 2^-10) that keeps both is used.
// A safeguard for the transients of an impulsive start on grids with extreme
// aspect ratios: converged corrections are small and never limited.
// `active` (FlowFields::active, empty: every block): blocks with 0 keep w.
void add_correction(const Geometry& g, const Field4& d, const Field4& w, const Gas& gas,
                    Real keep = 0.5, const IntView1& active = IntView1());

// w = c in every cell, ghosts included.
void set_uniform(const Geometry& g, const Field4& w, const Cons& c);
// The same on the blocks [b0, b1) only (one case of a batch).
void set_uniform(const Geometry& g, const Field4& w, const Cons& c, int b0, int b1);

}  // namespace osprey
