// What foamPermeability's runs share (private to the library; SimpleFoamRuns.cpp): the drive measured from a run's
// output, and simpleFoam run on until the one convergence rule accepts its flow rate.
#pragma once

#include "packfoam/core/Json.hpp"

#include <filesystem>
#include <optional>
#include <string>

namespace packfoam::utilities::detail {

/// NumericalError for a mesh poreMesh refused (mesh.json's `refused`: the fluid it lost, its
/// regions, checkMesh): it is kept for inspection only, k on it would not be the pore space's.
/// IoError for a meshing that did not finish (mesh.json's `unfinished`, written when poreMesh
/// -run starts and replaced when the mesh is checked). No mesh.json: a case meshed by hand.
void requireAcceptedMesh(const std::filesystem::path& caseDir);

/// The pressure side of Darcy's law, in mesh units.
struct DarcyDrive {
    double pressureGradient = 0;
    double pressureDrop = 0;    ///< over darcyLength
    double wholeDomainDrop = 0; ///< over the whole flow length
    double darcyLength = 0;
    bool planes = false;        ///< with buffers: measured between the packing's planes
};

/// The pressure drop over the patches (or, with buffers, over the packing's planes) from the
/// run's last values, or case.json's body force of a periodic cell.
DarcyDrive measureDrive(const std::filesystem::path& caseDir, const Json& caseInfo, const std::filesystem::path& caseJson);

/// Runs simpleFoam (`log`, then log.2, log.3, ... for the passes) until judgeFlowRate accepts
/// the flow rate over `window` or the iteration `maxIterations` is reached. `continueTo`: the
/// run goes on from the case's last state (after a change of drive) to at most that iteration,
/// the judge waiting for a whole window of it; else the case's controlDict starts it. Returns
/// the wall time [s] of the passes.
double runToSteadyFlow(const std::filesystem::path& caseDir, int ranks, const std::string& log, int window,
                       double tolerance, long maxIterations, std::optional<long> continueTo = std::nullopt);

} // namespace packfoam::utilities::detail
