// Meshing a poreMesh case with OpenFOAM's programs: blockMesh, snappyHexMesh (serial, or on N
// ranks with decomposePar and reconstructParMesh), checkMesh and its log, and the mesh-loss
// report against the voxel porosity of the solid (postProcessing/poreMesh/mesh.json).
#include "CaseFiles.hpp"

#include "packfoam/core/PermeabilityRecord.hpp"
#include "packfoam/core/Numbers.hpp"
#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/utilities/FoamOutput.hpp"
#include "packfoam/utilities/FoamRunner.hpp"

#include <algorithm>
#include <cmath>
#include <regex>

namespace packfoam::utilities {

namespace fs = std::filesystem;

namespace {

struct MeshingRuns {
    FoamRunResult blockMesh, snappyHexMesh;
};

/// blockMesh, then snappyHexMesh: serial, or decomposed on `ranks` ranks and reassembled in
/// constant/polyMesh (checkMesh and the exports read it there).
MeshingRuns runMeshers(const fs::path& caseDir, int ranks, int flowAxis)
{
    MeshingRuns runs;
    runs.blockMesh = runFoam(caseDir, {"blockMesh", {}, "", 1});
    if (ranks == 1) {
        runs.snappyHexMesh = runFoam(caseDir, {"snappyHexMesh", {"-overwrite"}, "", 1});
        return runs;
    }
    for (const auto& e : fs::directory_iterator(caseDir))
        if (e.is_directory() && e.path().filename().string().rfind("processor", 0) == 0) fs::remove_all(e.path());
    // No preservePatches here: snappyHexMesh fails on cyclic cases in parallel with or without it.
    writeTextFile(caseDir / "system" / "decomposeParDict", detail::decomposeParDict(ranks, flowAxis, false));
    runFoam(caseDir, {"decomposePar", {"-force"}, "", 1});
    try {
        runs.snappyHexMesh = runFoam(caseDir, {"snappyHexMesh", {"-overwrite"}, "", ranks});
    } catch (const ExternalError& e) {
        // OpenFOAM v1912's parallel snapping and layer addition can lose the face order of a
        // processor boundary that meets cyclic patches (seen on a periodic bed of 277 spheres).
        std::string log;
        try {
            log = readTextFile(caseDir / "log.snappyHexMesh");
        } catch (const IoError&) {
            throw e;
        }
        if (log.find("face ordering problem") == std::string::npos &&
            log.find("Cannot match vectors to faces") == std::string::npos)
            throw;
        throw ExternalError(std::string(e.what()) + ": on " + std::to_string(ranks) +
                            " ranks snappyHexMesh lost the order of the faces on the boundary between ranks (a "
                            "limitation of OpenFOAM v1912's parallel snapping and layer addition next to cyclic "
                            "patches). Mesh this case serially: poreMesh -case " + caseDir.string() +
                            " -run without -parallel (foamPermeability -run -parallel " + std::to_string(ranks) +
                            " can still run simpleFoam on " + std::to_string(ranks) + " ranks).");
    }
    runFoam(caseDir, {"reconstructParMesh", {"-constant"}, "", 1});
    return runs;
}

/// The pore regions the mesh keeps apart at most: one per point of locationsInMesh (older cases
/// have only locationInMesh). Buffers may join some of them into one.
int meshedRegions(const Json& caseInfo)
{
    const auto it = caseInfo.find("locationsInMesh");
    return it == caseInfo.end() ? 1 : std::max(1, static_cast<int>(it->size()));
}

/// mesh.json: the cells, the mesh's fluid fraction against the voxel porosity, the pockets.
Json meshReport(const CheckMeshSummary& summary, const Json& caseInfo, const MeshingRuns& runs, int ranks)
{
    const double boxVolume = caseInfo.at("meshBoxVolume").get<double>();
    // The voxel porosity of the solid: right for overlapping spheres and surfaces alike (the
    // summed sphere volumes count overlaps twice); older cases have only the summed one.
    const double porosity = caseInfo.value("voxelPorosity", caseInfo.at("porosity").get<double>());
    const double meshFraction = summary.totalVolume / boxVolume;
    Json r;
    r["cells"] = summary.cells;
    r["meshFluidFraction"] = meshFraction;
    r["porosity"] = porosity;
    r["lostFraction"] = porosity - meshFraction;
    r["regions"] = summary.regions;
    r["pocketsRemoved"] = caseInfo.at("poreSpace").at("components").get<int>() - meshedRegions(caseInfo);
    r["checkMesh"] = summary.ok ? "Mesh OK" : "failed " + std::to_string(summary.failedChecks) + " checks";
    r["blockMeshTime"] = runs.blockMesh.wallSeconds;
    r["snappyHexMeshTime"] = runs.snappyHexMesh.wallSeconds;
    r["ranks"] = ranks;
    if (const auto layers = parseLayerSummary(readTextFile(runs.snappyHexMesh.log))) {
        r["layersRequested"] = caseInfo.value("layers", 0);
        r["layersMean"] = layers->meanLayers;
        r["layerThicknessPercent"] = layers->thicknessPercent;
    }
    return r;
}

/// A point inside a sphere meshes the solid and checkMesh still says OK: catch it by volume;
/// then more regions than the points of locationsInMesh, then checkMesh's own verdict.
void requireSoundMesh(const Json& r, const CheckMeshSummary& summary, int maxRegions, const std::string& checkLog,
                      const std::string& snappyLog)
{
    const double porosity = r["porosity"].get<double>(), meshFraction = r["meshFluidFraction"].get<double>();
    if (std::abs(porosity - meshFraction) > 0.1 * porosity)
        throw NumericalError("the mesh holds fluid fraction " + formatNumber(meshFraction, 4) + " but the voxel porosity is " +
                             formatNumber(porosity, 4) + ": snappyHexMesh meshed the wrong region or lost much of the "
                             "pore space; see " + snappyLog + " and raise background.");
    if (summary.regions > maxRegions)
        throw NumericalError("the mesh has " + std::to_string(summary.regions) + " disconnected regions where the pore "
                             "space has " + std::to_string(maxRegions) + " that join inlet and outlet; see " + checkLog +
                             "; raise background or surfaceLevel so that the pore throats are resolved.");
    if (!summary.ok)
        throw NumericalError("checkMesh rejects the mesh (" + std::to_string(summary.failedChecks) + " failed checks); see " +
                             checkLog + "; raise background or surfaceLevel, or check constant/triSurface/pores.stl.");
}

} // namespace

Json runPoreMeshing(const fs::path& caseDir, int ranks)
{
    if (ranks < 1) throw InputError("-parallel " + std::to_string(ranks) + ": the number of ranks must be >= 1.");
    const fs::path caseJson = caseDir / "postProcessing" / "poreMesh" / "case.json";
    if (!fs::is_regular_file(caseJson))
        throw IoError("no " + caseJson.string() + ": the case was not written by poreMesh; run poreMesh -case " +
                      caseDir.string() + " first.");
    requireOpenFoam(ranks > 1 ? std::vector<std::string>{"blockMesh", "decomposePar", "snappyHexMesh", "reconstructParMesh",
                                                         "checkMesh", "mpirun"}
                              : std::vector<std::string>{"blockMesh", "snappyHexMesh", "checkMesh"});
    const Json caseInfo = readJson(caseJson);
    // Until the mesh is checked, mesh.json says it is not done: a meshing that fails or is stopped
    // half-way leaves no mesh that foamPermeability would take for this case's.
    writeJson(caseDir / "postProcessing" / "poreMesh" / "mesh.json",
              Json{{"unfinished", "poreMesh -run did not finish meshing this case (see its log.blockMesh, "
                                  "log.snappyHexMesh and log.checkMesh)."}});
    takeFoamStages(); // only this meshing's programs below
    const MeshingRuns runs = runMeshers(caseDir, ranks, caseJsonEnum(caseInfo, "flowDirection", axisNames, caseJson));
    const auto check = runFoam(caseDir, {"checkMesh", {}, "", 1});
    const CheckMeshSummary summary = parseCheckMeshLog(readTextFile(check.log));
    const std::string checkLog = check.log.lexically_normal().string();
    if (summary.cells == 0 || summary.totalVolume <= 0)
        throw ExternalError("checkMesh printed no cell count or volume; see " + checkLog);

    Json r = meshReport(summary, caseInfo, runs, ranks);
    r["stages"] = stagesJson(takeFoamStages()); // blockMesh, (decomposePar,) snappyHexMesh, ..., checkMesh [s]
    const double porosity = r["porosity"].get<double>(), meshFraction = r["meshFluidFraction"].get<double>();
    info("poreMesh: " + std::to_string(summary.cells) + " cells; fluid fraction of the mesh " +
         formatNumber(meshFraction, 5) + " against the voxel porosity " + formatNumber(porosity, 5) + " (" +
         formatNumber(100 * (porosity - meshFraction) / porosity, 3) + " % of the fluid lost); " +
         std::to_string(r["pocketsRemoved"].get<int>()) + " isolated pockets left out; checkMesh: " +
         r["checkMesh"].get<std::string>() + "; snappyHexMesh " + formatNumber(runs.snappyHexMesh.wallSeconds, 3) + " s");
    try {
        requireSoundMesh(r, summary, meshedRegions(caseInfo), checkLog, runs.snappyHexMesh.log.lexically_normal().string());
    } catch (const NumericalError& e) {
        // The mesh stays for a look in ParaView; mesh.json says why no solver may run on it.
        Json refused = r;
        refused["refused"] = e.what();
        writeJson(caseDir / "postProcessing" / "poreMesh" / "mesh.json", refused);
        throw;
    }
    writeJson(caseDir / "postProcessing" / "poreMesh" / "mesh.json", r); // accepted: replaces "unfinished"
    return r;
}

} // namespace packfoam::utilities
