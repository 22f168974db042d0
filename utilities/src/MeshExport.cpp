// poreMesh -export: the mesh in metres for another code (Fluent, STAR, VTK, EnSight) through
// OpenFOAM's converters; the solver's non-dimensional points are put back byte for byte.
#include "CaseFiles.hpp"
#include "SimpleFoamRuns.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/utilities/FoamRunner.hpp"

namespace packfoam::utilities {

namespace fs = std::filesystem;
using detail::num;

namespace {

/// While alive, constant/polyMesh/points is in metres (transformPoints -scale lengthScale); the
/// destructor puts back the exact non-dimensional file the solver uses.
class MetricPoints {
public:
    MetricPoints(const fs::path& caseDir, double lengthScale)
        : points_(caseDir / "constant" / "polyMesh" / "points"), backup_(caseDir / "constant" / ".points.meshUnits")
    {
        if (!fs::is_regular_file(points_))
            throw IoError("no mesh to export: " + points_.string() + " is missing; run poreMesh -run -case " +
                          caseDir.string() + " first.");
        fs::copy_file(points_, backup_, fs::copy_options::overwrite_existing);
        const std::string s = num(lengthScale);
        runFoam(caseDir, {"transformPoints", {"-scale", "(" + s + " " + s + " " + s + ")"}, "", 1});
    }
    ~MetricPoints()
    {
        std::error_code ec;
        fs::copy_file(backup_, points_, fs::copy_options::overwrite_existing, ec);
        if (!ec) fs::remove(backup_, ec);
    }
    MetricPoints(const MetricPoints&) = delete;
    MetricPoints& operator=(const MetricPoints&) = delete;

private:
    fs::path points_, backup_;
};

} // namespace

std::vector<fs::path> exportMesh(const fs::path& caseDir, const std::string& format)
{
    std::string program;
    std::vector<std::string> args;
    if (!fs::is_directory(caseDir))
        throw IoError("case folder " + caseDir.string() + " does not exist; run poreMesh -run -case " + caseDir.string() +
                      " first.");
    // OpenFOAM names fluentInterface/<case>.msh and EnSight/<case>.case after the physical folder.
    const std::string caseName = fs::canonical(caseDir).filename().string();
    const auto known = meshFormatNames.find(format);
    if (!known) {
        const auto words = meshFormatNames.words();
        std::string allowed;
        for (std::size_t i = 0; i < words.size(); ++i)
            allowed += (i == 0 ? "" : i + 1 == words.size() ? " or " : ", ") + std::string(words[i]);
        throw InputError("-export " + format + " is not a known format; use " + allowed + ".");
    }
    std::vector<fs::path> files;
    switch (*known) {
    case MeshFormat::fluent:
        program = "foamMeshToFluent";
        files = {caseDir / "fluentInterface" / (caseName + ".msh")};
        break;
    case MeshFormat::star:
        program = "foamToStarMesh";
        args = {"-scale", "1"}; // metres, like the other exports (its default is millimetres)
        files = {caseDir / "meshExport.cel", caseDir / "meshExport.vrt", caseDir / "meshExport.bnd"};
        break;
    case MeshFormat::vtk:
        program = "foamToVTK";
        args = {"-latestTime"};
        files = {caseDir / "VTK"};
        break;
    case MeshFormat::ensight:
        program = "foamToEnsight";
        args = {"-latestTime"};
        files = {caseDir / "EnSight" / (caseName + ".case"), caseDir / "EnSight" / "geometry"};
        break;
    }
    const fs::path caseJson = caseDir / "postProcessing" / "poreMesh" / "case.json";
    if (!fs::is_regular_file(caseJson))
        throw IoError("no " + caseJson.string() + ": export needs a case meshed by poreMesh; run poreMesh -run -case " +
                      caseDir.string() + " first.");
    detail::requireAcceptedMesh(caseDir); // a refused or unfinished mesh is not exported either
    requireOpenFoam({program, "transformPoints"});
    const double lengthScale = readJson(caseJson).at("lengthScale").get<double>();
    {
        const MetricPoints metres(caseDir, lengthScale);
        runFoam(caseDir, {program, args, "", 1});
    }
    for (const auto& f : files)
        if (!fs::exists(f))
            throw ExternalError(program + " ran but did not write " + f.string() + "; see " +
                                (caseDir / ("log." + program)).lexically_normal().string());
    info("poreMesh: exported the mesh in metres with " + program + " to " + files.front().string() + " (see log." +
         program + ")");
    return files;
}

} // namespace packfoam::utilities
