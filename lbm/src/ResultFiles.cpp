// lbmPermeability's result files: permeability.json (the keys are in docs/lbm.md) and the
// sample's fields as VTK ImageData (fields.vti, for ParaView).
#include "ResultFiles.hpp"

#include "packfoam/core/PoreSpaceMeasures.hpp"
#include "packfoam/core/VtkWriter.hpp"
#include "packfoam/lbm/D3Q19.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace packfoam::lbm {

Json permeabilityJson(const PermeabilityResult& r, const LbmSettings& s)
{
    Json j;
    j["method"] = "lbm";
    j["permeability"] = r.permeability;
    j["permeabilityMilliDarcy"] = milliDarcy(r.permeability);
    j["porosity"] = r.porosity;
    j["connectedPorosity"] = r.connectedPorosity;
    j["isolatedPorosity"] = r.isolatedPorosity;
    j["clusters"] = r.clusters;
    j["percolatingClusters"] = r.percolatingClusters;
    j["converged"] = r.percolating ? r.lattice.converged : true;
    j["interrupted"] = r.lattice.interrupted;
    j["percolating"] = r.percolating;
    if (!r.note.empty()) j["note"] = r.note;
    j["wallTime"] = r.lattice.wallTime;
    j["mlups"] = r.lattice.mlups;
    j["steps"] = r.lattice.steps;
    // An image sets the lattice, one node per voxel: its cells along the longest edge, as the
    // resolution of a packing counts them (lbmDict's resolution is not read then).
    j["resolution"] = s.image ? std::max({r.cells[0], r.cells[1], r.cells[2]}) : s.resolution;
    j["cells"] = {r.cells[0], r.cells[1], r.cells[2]};
    j["physDx"] = r.physDx;
    j["tau"] = s.solver.tau;
    j["collision"] = collisionNames.name(s.solver.collision);
    if (withCollision(s.solver.collision, [](auto policy) { return decltype(policy)::usesMagic; }))
        j["magic"] = s.solver.magic;
    j["precision"] = precisionNames.name(s.solver.precision);
    j["drive"] = driveNames.name(s.solver.drive);
    j["boundary"] = boundaryNames.name(s.interpolation);
    if (s.image) j["image"] = s.image->string();
    if (s.surface) {
        j["surface"] = s.surface->string();
        j["bounds"] = {{s.boundsLower.x, s.boundsLower.y, s.boundsLower.z}, {s.boundsUpper.x, s.boundsUpper.y, s.boundsUpper.z}};
    }
    j["sides"] = sidesNames.name(s.wallSides);
    j["flowDirection"] = axisNames.name(s.solver.flowAxis);
    j["tortuosity"] = r.lattice.tortuosity; // hydraulic: <|u|> / <u_flow>
    if (r.conduction) {
        const ConductionResult& c = *r.conduction;
        // null where no face-connected path conducts along the flow (F infinite).
        const bool conducts = std::isfinite(c.formationFactor);
        j["formationFactor"] = conducts ? Json(c.formationFactor) : Json(nullptr);
        j["electricalTortuosity"] = conducts ? Json(c.electricalTortuosity) : Json(nullptr);
        if (c.archieExponent) j["archieExponent"] = *c.archieExponent;
        else j["archieExponent"] = nullptr;
        j["conductionIterations"] = c.iterations;
        j["conductionConverged"] = c.converged;
    }
    j["Re"] = r.reynolds;
    j["Mach"] = r.lattice.mach;
    j["latticePermeability"] = r.lattice.latticePermeability;
    if (s.solver.drive == Drive::Pressure && r.percolating) {
        // Nothing hidden: the whole lattice's value (buffers included, between the density planes).
        j["permeabilityWholeDomain"] = r.physDx * r.physDx * r.lattice.wholeDomainPermeability;
        j["buffer"] = s.buffer;
        j["bufferCells"] = r.lattice.bufferCells;
        j["buffers"] = bufferFillNames.name(r.lattice.periodicBuffers);
        // Flow coordinates from the sample's inlet face [m]: the planes k is measured on (the
        // sample's faces) and the density planes (at the buffers' outer ends).
        j["measuringPlanes"] = {r.lattice.planes[0] * r.physDx, r.lattice.planes[1] * r.physDx};
        j["densityPlanes"] = {-r.lattice.bufferCells * r.physDx, (r.cells[s.solver.flowAxis] + r.lattice.bufferCells) * r.physDx};
    }
    // Not known before the second check (a run stopped at its first one).
    if (std::isfinite(r.lattice.relativeChange)) j["relativeChange"] = r.lattice.relativeChange;
    else j["relativeChange"] = nullptr;
    j["tolerance"] = s.solver.tolerance;
    j["fluidNodes"] = r.lattice.fluidNodes;
    j["bytesPerNode"] = r.lattice.bytesPerNode;
    return j;
}

Json permeabilityTensorJson(const PermeabilityTensorResult& r, const LbmSettings& s)
{
    // The keys every run shares, from the run along x; what differs per run goes under `axes`.
    LbmSettings alongX = s;
    alongX.solver.flowAxis = 0;
    Json j = permeabilityJson(r.axes[0], alongX);
    const PermeabilityTensor& t = r.tensor;
    j["flowDirection"] = "all";
    // The tensor's keys, `permeability` the mean of its diagonal (core/PermeabilityTensor.hpp).
    writeTensorKeys(j, t);
    j["converged"] = r.converged();
    j["interrupted"] = r.interrupted();
    j["percolating"] = r.percolating();
    j.erase("note");
    // Each run's own measures: the keys of a single-axis run that belong to one run.
    static constexpr const char* perRun[] = {"permeability", "permeabilityMilliDarcy", "converged", "interrupted",
                                             "percolating", "note", "steps", "relativeChange", "Mach", "Re",
                                             "tortuosity", "latticePermeability", "wallTime", "mlups",
                                             "permeabilityWholeDomain", "bufferCells", "measuringPlanes",
                                             "densityPlanes", "fluidNodes", "formationFactor", "electricalTortuosity",
                                             "archieExponent", "conductionIterations", "conductionConverged"};
    Json axes = Json::object();
    double wallTime = 0;
    long steps = 0;
    double mach = 0;
    for (int a = 0; a < 3; ++a) {
        LbmSettings along = s;
        along.solver.flowAxis = a;
        const Json run = permeabilityJson(r.axes[a], along);
        Json entry = Json::object();
        for (const char* key : perRun)
            if (run.contains(key)) entry[key] = run[key];
        axes[std::string(axisNames.name(a))] = entry;
        wallTime += r.axes[a].lattice.wallTime;
        steps += r.axes[a].lattice.steps;
        mach = std::max(mach, r.axes[a].lattice.mach);
    }
    j["axes"] = axes;
    // Totals over the three runs (steps, wall time, the largest Mach number); the per-run values
    // that have no total are left to `axes`.
    for (const char* key : {"relativeChange", "Re", "tortuosity", "latticePermeability", "mlups", "permeabilityWholeDomain",
                            "bufferCells", "measuringPlanes", "densityPlanes", "fluidNodes"})
        j.erase(key);
    j["wallTime"] = wallTime;
    j["steps"] = steps;
    j["Mach"] = mach;
    return j;
}

void writeFields(const std::filesystem::path& file, const VoxelGrid& grid, const PermeabilityResult& r, const Vec3& origin)
{
    const std::size_t cells = grid.cellCount();
    // The nodes are the fluid cells of the lattice the run stepped, the isolated pores left out.
    const std::vector<std::uint8_t>& stepped = r.latticeSolid.size() == cells ? r.latticeSolid : grid.solid;
    std::vector<float> velocity(3 * cells, 0.0f), pressure(cells, 0.0f);
    std::vector<std::uint8_t> isolated(cells, 0);
    const double U = r.lattice.superficialVelocity != 0 ? r.lattice.superficialVelocity : 1.0;
    std::size_t node = 0;
    for (std::size_t c = 0; c < cells; ++c) {
        if (stepped[c]) {
            if (!grid.solid[c]) isolated[c] = 1;
            continue;
        }
        for (int a = 0; a < 3; ++a) velocity[3 * c + a] = static_cast<float>(r.lattice.velocity[3 * node + a] / U);
        pressure[c] = static_cast<float>(D3Q19::cs2 * (r.lattice.density[node] - 1.0));
        ++node;
    }
    std::vector<VtkArray> arrays;
    arrays.push_back({"velocityOverDarcyVelocity", 3, std::move(velocity)});
    arrays.push_back({"latticePressure", 1, std::move(pressure)});
    arrays.push_back({"solid", 1, grid.solid});
    arrays.push_back({"isolatedPore", 1, std::move(isolated)});
    writeVti(file, grid.cells, {grid.spacing, grid.spacing, grid.spacing}, origin, arrays);
}

} // namespace packfoam::lbm
