// Collision operators on one node's populations, stored as deviations d_i = f_i - w_i from
// the rest state (rho0 = 1): TRT (Ginzburg, Verhaeghe & d'Humières 2008) with BGK as the special
// case omega+ = omega-, and Guo, Zheng & Shi (2002) forcing split into its even and odd parts.
#pragma once

#include "packfoam/lbm/D3Q19.hpp"

#include <array>

namespace packfoam::lbm {

/// Relaxation rates and body force of one run, in lattice units.
template <class R>
struct CollisionParameters {
    R omegaPlus = 1;  ///< even (viscous) rate, 1/tau
    R omegaMinus = 1; ///< odd rate; TRT: 1/omega- = 1/2 + Lambda/(tau - 1/2)
    std::array<R, 3> force{0, 0, 0}; ///< body force density
};

/// Density deviation and velocity u = (sum f c + F/2)/rho of one node (Guo et al. 2002, Eq. 19).
template <class R>
inline void computeMoments(const std::array<R, 19>& d, const std::array<R, 3>& force, R& rhoDev,
                           std::array<R, 3>& u)
{
    R r = 0, jx = 0, jy = 0, jz = 0;
    #pragma GCC unroll 19
    for (int i = 0; i < 19; ++i) {
        r += d[i];
        jx += R(D3Q19::c[i][0]) * d[i];
        jy += R(D3Q19::c[i][1]) * d[i];
        jz += R(D3Q19::c[i][2]) * d[i];
    }
    const R inv = R(1) / (R(1) + r);
    rhoDev = r;
    u = {(jx + R(0.5) * force[0]) * inv, (jy + R(0.5) * force[1]) * inv, (jz + R(0.5) * force[2]) * inv};
}

/// TRT collision in place on deviations d_i = f_i - w_i:
/// d_i += -w+ (d+_i - e+_i) - w- (d-_i - e-_i) + (1 - w+/2) S+_i + (1 - w-/2) S-_i,
/// with the quadratic equilibrium and Guo's source S_i = w_i [3 (c_i - u) + 9 (c_i.u) c_i].F.
template <class R>
inline void collideTrt(std::array<R, 19>& d, const CollisionParameters<R>& p)
{
    R rhoDev;
    std::array<R, 3> u;
    computeMoments(d, p.force, rhoDev, u);
    const R rho = R(1) + rhoDev;
    const R usq = u[0] * u[0] + u[1] * u[1] + u[2] * u[2];
    const R uF = u[0] * p.force[0] + u[1] * p.force[1] + u[2] * p.force[2];
    const R sp = R(1) - R(0.5) * p.omegaPlus;
    const R sm = R(1) - R(0.5) * p.omegaMinus;
    {
        const R w0 = R(D3Q19::w[0]);
        const R eq = w0 * (rhoDev - R(1.5) * rho * usq);                  // e_0 - w_0
        d[0] += -p.omegaPlus * (d[0] - eq) + sp * w0 * (R(-3) * uF);     // S_0 = -3 w_0 u.F
    }
    #pragma GCC unroll 19
    for (int i = 1; i < 19; i += 2) {
        const R wi = R(D3Q19::w[i]);
        const R cu = R(D3Q19::c[i][0]) * u[0] + R(D3Q19::c[i][1]) * u[1] + R(D3Q19::c[i][2]) * u[2];
        const R cF = R(D3Q19::c[i][0]) * p.force[0] + R(D3Q19::c[i][1]) * p.force[1] +
                     R(D3Q19::c[i][2]) * p.force[2];
        const R eqPlus = wi * (rhoDev + rho * (R(4.5) * cu * cu - R(1.5) * usq)); // even part of e_i - w_i
        const R eqMinus = wi * rho * R(3) * cu;                                  // odd part
        const R fPlus = R(0.5) * (d[i] + d[i + 1]);
        const R fMinus = R(0.5) * (d[i] - d[i + 1]);
        const R even = -p.omegaPlus * (fPlus - eqPlus) + sp * wi * (R(9) * cu * cF - R(3) * uF);
        const R odd = -p.omegaMinus * (fMinus - eqMinus) + sm * wi * R(3) * cF;
        d[i] += even + odd;
        d[i + 1] += even - odd;
    }
}

/// The same TRT collision on W nodes at once, d[i][lane]: every statement is a loop over lanes,
/// so the compiler vectorises across nodes. Must agree with collideTrt (tested).
template <class R, int W>
inline void collideTrtLanes(R (&d)[19][W], const CollisionParameters<R>& p)
{
    R rhoDev[W], rho[W], ux[W], uy[W], uz[W], usq[W], uF[W];
#pragma omp simd
    for (int l = 0; l < W; ++l) {
        R r = 0, jx = 0, jy = 0, jz = 0;
        #pragma GCC unroll 19
        for (int i = 0; i < 19; ++i) {
            r += d[i][l];
            jx += R(D3Q19::c[i][0]) * d[i][l];
            jy += R(D3Q19::c[i][1]) * d[i][l];
            jz += R(D3Q19::c[i][2]) * d[i][l];
        }
        const R inv = R(1) / (R(1) + r);
        rhoDev[l] = r;
        rho[l] = R(1) + r;
        ux[l] = (jx + R(0.5) * p.force[0]) * inv;
        uy[l] = (jy + R(0.5) * p.force[1]) * inv;
        uz[l] = (jz + R(0.5) * p.force[2]) * inv;
        usq[l] = ux[l] * ux[l] + uy[l] * uy[l] + uz[l] * uz[l];
        uF[l] = ux[l] * p.force[0] + uy[l] * p.force[1] + uz[l] * p.force[2];
    }
    const R sp = R(1) - R(0.5) * p.omegaPlus;
    const R sm = R(1) - R(0.5) * p.omegaMinus;
    const R w0 = R(D3Q19::w[0]);
#pragma omp simd
    for (int l = 0; l < W; ++l) {
        const R eq = w0 * (rhoDev[l] - R(1.5) * rho[l] * usq[l]);
        d[0][l] += -p.omegaPlus * (d[0][l] - eq) + sp * w0 * (R(-3) * uF[l]);
    }
    #pragma GCC unroll 19
    for (int i = 1; i < 19; i += 2) {
        const R wi = R(D3Q19::w[i]);
        const R cx = R(D3Q19::c[i][0]), cy = R(D3Q19::c[i][1]), cz = R(D3Q19::c[i][2]);
        const R cF = cx * p.force[0] + cy * p.force[1] + cz * p.force[2];
#pragma omp simd
        for (int l = 0; l < W; ++l) {
            const R cu = cx * ux[l] + cy * uy[l] + cz * uz[l];
            const R eqPlus = wi * (rhoDev[l] + rho[l] * (R(4.5) * cu * cu - R(1.5) * usq[l]));
            const R eqMinus = wi * rho[l] * R(3) * cu;
            const R fPlus = R(0.5) * (d[i][l] + d[i + 1][l]);
            const R fMinus = R(0.5) * (d[i][l] - d[i + 1][l]);
            const R even = -p.omegaPlus * (fPlus - eqPlus) + sp * wi * (R(9) * cu * cF - R(3) * uF[l]);
            const R odd = -p.omegaMinus * (fMinus - eqMinus) + sm * wi * R(3) * cF;
            d[i][l] += even + odd;
            d[i + 1][l] += even - odd;
        }
    }
}

/// BGK collision (single relaxation time 1/omega): TRT with omega- = omega+.
template <class R>
inline void collideBgk(std::array<R, 19>& d, R omega, const std::array<R, 3>& force)
{
    collideTrt(d, CollisionParameters<R>{omega, omega, force});
}

/// TRT's odd rate for a given tau and magic parameter Lambda = (tau - 1/2)(1/omega- - 1/2).
/// Lambda = 3/16 places the halfway bounce-back wall exactly midway between nodes for straight
/// walls and makes the permeability independent of viscosity (Ginzburg et al. 2008).
inline double trtOmegaMinus(double tau, double magic) { return 1.0 / (0.5 + magic / (tau - 0.5)); }

} // namespace packfoam::lbm
