// lbmPermeability's library side: reads system/lbmDict, voxelises constant/packing.csv,
// picks a Stokes-regime forcing, solves and writes permeability.json and fields (.vti).
// Follows the seed paper's Section 5 set-up (D3Q19, flow in z, walls or periodic sides).
#pragma once

#include "packfoam/core/AppArgs.hpp"
#include "packfoam/core/Dictionary.hpp"
#include "packfoam/core/Json.hpp"
#include "packfoam/core/Packing.hpp"
#include "packfoam/lbm/Solver.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace packfoam::lbm {

/// Everything system/lbmDict says (see readLbmSettings for each key).
struct LbmSettings {
    std::filesystem::path packing = "constant/packing.csv";
    int resolution = 64;
    bool wallSides = true;       ///< sides wall (the paper's duct) or periodic
    double reynolds = 0.01;      ///< target pore Reynolds number that sets the forcing
    std::optional<double> latticeForce; ///< forcing given directly (lattice units)
    bool writeFields = true;
    SolverSettings solver;
};

/// Reads an lbmDict; every key is checked and errors name file:line.
LbmSettings readLbmSettings(const Dictionary& dict);

/// The physical result of a run.
struct PermeabilityResult {
    double permeability = 0;     ///< [m^2]
    double porosity = 0;         ///< of the voxelised pore space
    bool percolating = true;
    std::string note;            ///< why k = 0, when the pore space does not percolate
    double reynolds = 0;         ///< <u_pore> d32 / nu
    double physDx = 0;
    std::array<int, 3> cells{0, 0, 0};
    LatticeSolution lattice;
};

/// Voxelises and solves; k = 0 with a note when no fluid path crosses the box.
PermeabilityResult computePermeability(const Packing& packing, const LbmSettings& settings);

/// The permeability.json contents of a result.
Json permeabilityJson(const PermeabilityResult& result, const LbmSettings& settings);

/// The app: -case DIR [-dict FILE]; writes postProcessing/lbmPermeability/.
void runLbmPermeability(const CaseOptions& options);

} // namespace packfoam::lbm
