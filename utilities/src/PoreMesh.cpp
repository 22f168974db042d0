// poreMesh: the application. Reads system/poreMeshDict and the solid (constant/packing.csv, a
// closed STL or a voxel image's iso-surface), writes the case (PoreMeshCase.cpp), meshes it with
// -run (PoreMeshRun.cpp) and exports it with -export (MeshExport.cpp).
#include "packfoam/foam/PoreMesh.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"

namespace packfoam::foam {

namespace fs = std::filesystem;

namespace {

/// The voxel porosity, connected and isolated, and the regions, where some pores are isolated.
std::string porosityDetail(const Json& pores)
{
    if (!(pores.at("isolatedPorosity").get<double>() > 0)) return "";
    return "; voxel porosity " + formatNumber(pores.at("porosity").get<double>(), 4) + " (connected " +
           formatNumber(pores.at("connectedPorosity").get<double>(), 4) + ", isolated " +
           formatNumber(pores.at("isolatedPorosity").get<double>(), 3) + "; " +
           std::to_string(pores.at("percolatingClusters").get<int>()) + " of " +
           std::to_string(pores.at("clusters").get<int>()) + " regions percolate)";
}

} // namespace

void poreMesh(const PoreMeshOptions& options)
{
    const fs::path caseDir = options.caseOptions.caseDir;
    if (!options.exports.empty() && !options.run) {
        // Export only: the existing mesh as it is (rewriting the case would delete it).
        if (!fs::exists(caseDir / "constant" / "polyMesh" / "owner"))
            throw InputError("-export without -run exports an existing mesh, but " +
                             (caseDir / "constant" / "polyMesh").string() + " holds none; add -run.");
        for (const auto& format : options.exports) exportMesh(caseDir, format);
        return;
    }
    const Dictionary dict = Dictionary::readFile(options.caseOptions.dictPath("poreMeshDict"));
    const PoreMeshSettings settings = readPoreMeshSettings(dict);
    const fs::path templateDir = options.templateDir.empty() ? defaultTemplateDir() : options.templateDir;
    const Json c = settings.image     ? writePoreMeshCase(caseDir, readImageSolid(caseDir, settings), settings, templateDir,
                                                          options.parallel)
                   : settings.surface ? writePoreMeshCase(caseDir, readSurfaceSolid(caseDir, settings), settings, templateDir,
                                                          options.parallel)
                                      : writePoreMeshCase(caseDir, readPackingCsv(caseDir / "constant" / "packing.csv"), settings,
                                                          templateDir, options.parallel);
    const std::string solid = settings.image   ? "iso-surface of the image " + c["image"].get<std::string>()
                              : settings.surface ? "surface " + c["surface"].get<std::string>()
                                                 : std::to_string(c["spheres"].get<std::size_t>()) + " spheres";
    info("poreMesh: wrote " + (caseDir / "system").string() +
         "/{poreMeshParameters,driveSettings} (included by the template's blockMeshDict, snappyHexMeshDict and "
         "controlDict) and constant/triSurface/pores.stl (" + solid + ", " +
         std::to_string(c["triangles"].get<std::size_t>()) + " triangles); drive " + c["drive"].get<std::string>() +
         "; locationInMesh (" + formatNumber(c["locationInMesh"][0].get<double>(), 4) + " " +
         formatNumber(c["locationInMesh"][1].get<double>(), 4) + " " + formatNumber(c["locationInMesh"][2].get<double>(), 4) +
         "), clearance " + formatNumber(c["locationClearance"].get<double>(), 3) + porosityDetail(c["poreSpace"]));
    if (options.run) runPoreMeshing(caseDir, options.parallel);
    for (const auto& format : options.exports) exportMesh(caseDir, format);
}

} // namespace packfoam::foam
