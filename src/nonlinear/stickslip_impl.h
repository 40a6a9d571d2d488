/*
 * stickslip_impl.h — the stepper's state, shared by its two files and by no
 * one else (not installed): stickslip.c (the phases, the start, the step and
 * its events) and stickslip_series.c (the in-step Taylor series of the
 * motion, its map, and the rows of the event functions on it).
 */
#ifndef RFBI_STICKSLIP_IMPL_H
#define RFBI_STICKSLIP_IMPL_H

#include "nonlinear/stickslip.h"

#include <stddef.h>

enum { SEG_MAX = 65, K_MAX = 40 };

/* The largest series' map a phase keeps (series_map_build): 64 KiB, so that
   its product streams from the first- or second-level cache (the building
   of N = 5 at h = 0.01 s, K = 19: 13 KiB; at that K up to N = 12).  Past it
   the recurrence's K products are each long enough to keep the adder busy,
   so the map has less to gain (a judgment, not measured size by size). */
#define MAP_BYTES_MAX 65536.0

struct stickslip {
    size_t n, ns, K;
    double h, fmax, omega_max;
    double *C, *r;                 /* copies, for the energies */
    double *A[2], *b[2], *f[2];    /* the phases (stickslip.h) */
    double *Ab[2];                 /* [n x ns] A's lower half, the accelerations (the
                                      upper half is q' itself, or zero where held) */
    double *S[2];                  /* [ns x (ns + 3)]: Phi, G_0, G_1, G_f side by side */
    double *T[2];                  /* [K n x (ns + 3)] the series' map (NULL: none):
                                      row (k - 1) n + i gives c_k's lower entry i from
                                      u = (x, a, s, d) (series_map_build) */
    double *tl;                    /* [K n] the map's last product, c_1..c_K's lower halves */
    double *tu;                    /* [ns + 3] its u */
    double *te;                    /* [n] q + tau q' (series_map_eval) */
    double pw[K_MAX + 1], pu[K_MAX + 1]; /* tau^k, tau^k / k */
    size_t map_of, map_K;          /* the product's base (SIZE_MAX: none) and order */
    int use_map;                   /* evaluate on the map (stickslip_map_set) */
    double *hx, ha;                /* holding force F = hx . x + ha a */
    double *xbuf;                  /* the state at the start */
    double *x;                     /* the state: xbuf, or a segment's slot */
    double *segx;                  /* [2 SEG_MAX x ns] each segment's x0 and x1 */
    stickslip_segment seg[SEG_MAX];
    size_t nseg;
    double *series;                /* [(K_MAX + 1) x ns] */
    double *force;                 /* [ns] a series term's forcing */
    size_t series_of, series_K;    /* the segment it belongs to (SIZE_MAX: none), its order */
    double *Rv, Rvb[K_MAX + 1], Rvf[K_MAX + 1]; /* rows of q_0' while slipping */
    double *Rh, Rhb[K_MAX + 1], Rhf[K_MAX + 1]; /* rows of the holding force while stuck */
    double *RvT, *RhT;             /* [(K + 1) x ns] the same rows as columns, for
                                      linalg_gemv (event_series) */
    double gp[K_MAX + 1], dgp[K_MAX + 1]; /* an event's series, its derivative */
    double inv[K_MAX + 1], ifact[K_MAX + 1]; /* 1 / k and 1 / k! (the series' factors:
                                      a product is cheaper than a division) */
    double *in, *in2;              /* [ns + 3] the product's input (in: segment 0's x0) */
    double eslope, eslope_s;       /* the event function's slope at the state (and the
                                      ground's slope in it), ... */
    int eslope_ok;                 /* ... when the last step ended without an event */
    double t, F, e_in, e_visc, e_fric, slip_time, t_event, q0_event;
    int phase, dir, energy;
    size_t transitions, steps;     /* t = steps h at a step's end */
    size_t slips;                  /* stick -> slip changes */
};

/* ---- stickslip_series.c, for the step ---- */

/* The least order K with (omega_max tau)^(K+1) / (K+1)! <= DBL_EPSILON /
   1024 (stickslip.h), at least 1. */
size_t stickslip_order_for(const stickslip *w, double tau);

/* Build each phase's series map (w->T) where it fits MAP_BYTES_MAX.
   Errors: RFBI_ENOMEM. */
int stickslip_series_map_build(stickslip *w);

/* The state at tau into segment i (end: from the segment's end state
   backwards) from its series, into x[ns]. */
void stickslip_series_eval_at(stickslip *w, size_t i, int end, double tau, double *x);

/* The same from the segment's start. */
void stickslip_series_eval(stickslip *w, size_t i, double tau, double *x);

/* The series of the event function of segment g (the base velocity while
   slipping, the holding force while stuck) into p[K + 1]. */
void stickslip_event_series(const stickslip *w, const stickslip_segment *g, double *p);

#endif
