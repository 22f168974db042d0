// Electrical conduction through the pore space of a lattice: Laplace's equation for the potential
// in the fluid cells (cell-centred finite volumes, the solid an insulator) under a unit mean
// gradient along the flow, solved by conjugate gradients (on each rank's slab in a parallel run);
// the formation factor F = sigma_fluid / sigma_eff (Archie 1942), the electrical tortuosity
// (F eps)^(1/2) (Epstein 1989) and Archie's m.
#pragma once

#include "packfoam/lbm/Lattice.hpp"

#include <optional>

namespace packfoam::lbm {

struct ConductionSettings {
    int flowAxis = 2;              ///< 0 x, 1 y, 2 z: the axis of the applied gradient
    /// Conjugate gradients stop when |b - A psi| / |b| is below this. F converges faster than the
    /// residual (periodic: it is the solution's energy, quadratic in its error): at 1e-8 it is
    /// settled to 1e-10 (the sphere array at 48^3, periodic and walled; 128^3 periodic).
    double tolerance = 1e-8;
    /// Iteration cap; nullopt = 20 times the whole lattice's cell count along its longest axis, plus 1000.
    std::optional<long> maxIterations;
};

struct ConductionResult {
    /// <j_flow> over the whole sample (solid included) / the applied gradient, sigma_fluid = 1.
    double effectiveConductivity = 0;
    /// sigma_fluid / sigma_eff (Archie 1942); infinite when sigma_eff < 1e-8 (no face-connected
    /// path along the flow: fluid joined only through cell edges or corners conducts nothing).
    double formationFactor = 0;
    /// (F eps)^(1/2): the length ratio of the tortuous conduction paths (Epstein 1989; F eps, its
    /// square, is the tortuosity factor), comparable with the hydraulic <|u|>/<u_flow>.
    double electricalTortuosity = 0;
    /// Archie's cementation exponent m = -ln F / ln eps; nullopt without solid (eps = 1).
    std::optional<double> archieExponent;
    double porosity = 0;
    long iterations = 0;             ///< conjugate-gradient iterations (products A p) taken
    double relativeResidual = 0;     ///< |b - A psi| / |b| at the end
    bool converged = false;
    double wallTime = 0;             ///< [s], the slowest rank's
};

/// Bytes per fluid cell the solve holds at its peak: the conjugate-gradient vectors (solution,
/// residual, search direction, product, inverse diagonal: 5 doubles; the right-hand side is the
/// first residual and the preconditioned residual is formed where it is used) and the six face
/// neighbours (int32). A rank's ghost nodes add a solution and a search direction each.
inline constexpr double conductionBytesPerFluidCell = 5 * 8 + 6 * 4;

/// Solves the conduction problem on `geometry`'s fluid cells. Along the flow axis: a periodic
/// potential with the jump phi(x + L) = phi(x) - L where geometry.periodic says so, else
/// Dirichlet planes phi = L and 0 on the inlet and outlet faces; the other axes are periodic or
/// insulating walls as geometry.periodic says. Collective in a parallel run: each rank solves on
/// the nodes of rankLattice(geometry), its own slab, and every rank returns the same result (the
/// sums over the ranks decide it). Throws InputError without a fluid cell and NumericalError on
/// a non-finite result; a run that does not reach the tolerance returns converged false.
ConductionResult solveConduction(const LatticeGeometry& geometry, const ConductionSettings& settings);

} // namespace packfoam::lbm
