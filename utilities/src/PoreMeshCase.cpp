// Writing a poreMesh case: the foamCase/ template copied over what an earlier run left, the
// generated dictionaries, pores.stl in mesh units, locationInMesh from the pore-space analysis
// and postProcessing/poreMesh/case.json (what foamPermeability and the mesh-loss check read).
#include "CaseFiles.hpp"
#include "packfoam/utilities/PoreMeshContacts.hpp"
#include "packfoam/utilities/PoreMeshPreflight.hpp"

#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/core/PoreSpaceMeasures.hpp"
#include "packfoam/core/StlWriter.hpp"
#include "packfoam/pores/SurfaceVoxeliser.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>

namespace packfoam::utilities {

namespace fs = std::filesystem;
using detail::axisName;
using detail::vec;

fs::path defaultTemplateDir()
{
    if (const char* env = std::getenv("PACKFOAM_FOAM_TEMPLATE"); env && *env) return env;
    return PACKFOAM_FOAM_TEMPLATE_DIR;
}

namespace {

void requireTemplate(const fs::path& templateDir, int ranks)
{
    if (!fs::is_regular_file(templateDir / "system" / "controlDict") || !fs::is_directory(templateDir / "0.orig"))
        throw IoError("the template case " + templateDir.string() + " lacks system/controlDict or 0.orig; "
                      "set PACKFOAM_FOAM_TEMPLATE to packFoam's foamCase folder.");
    if (ranks < 1) throw InputError("-parallel " + std::to_string(ranks) + ": the number of ranks must be >= 1.");
}

/// Voxels of the pore-space analysis along the longest edge: fine enough for the narrowest
/// feature (`cellsPerFeature` given) and twice the background, within [32, 240].
int analysisResolution(const PoreMeshSettings& s, double cellsPerFeature)
{
    return std::clamp(std::max(2 * s.background, static_cast<int>(std::ceil(cellsPerFeature))), 32, 240);
}

/// Warnings on the chosen point and the pockets the mesh will leave out.
void warnAboutPoreSpace(const PoreSpace& pores, const PoreMeshSettings& s)
{
    const double dx = 1.0 / s.background;
    if (pores.clearance < 0.5 * dx)
        warning("the widest point of the largest pore is only " + formatNumber(pores.clearance / dx, 3) +
                " background cells from the solid: raise background (now " + std::to_string(s.background) +
                ") so that snappyHexMesh keeps the cell holding locationInMesh.");
    if (pores.isolatedPorosity > 0.01)
        warning(formatNumber(100 * pores.isolatedPorosity, 3) + " % of the box is fluid in pockets that do not join "
                "inlet and outlet; the mesh leaves them out (no flow passes through them; with buffers those that "
                "open onto a face are meshed as dead ends).");
    if (pores.percolatingComponents > 1)
        info("poreMesh: " + std::to_string(pores.percolatingComponents) + " separate pore regions join inlet and outlet; "
             "locationsInMesh holds a point in " + std::to_string(pores.locations.size()) + " of them.");
    if (pores.unmeshedRegions > 0)
        warning(std::to_string(pores.unmeshedRegions) + " of the " + std::to_string(pores.percolatingComponents) +
                " pore regions that join inlet and outlet get no point in locationsInMesh (none of their voxels is "
                "clear of the solid, or more than " + std::to_string(maxMeshedRegions) +
                " regions), so the mesh leaves them out and k misses their flow; raise background.");
}

/// The points snappyHexMesh keeps the pore regions by, each checked outside every sphere and bridge.
void setLocations(CaseGeometry& g, const PoreSpace& pores, const Packing* unit, const ContactTreatment* contacts = nullptr)
{
    g.locationInMesh = pores.location;
    g.locationsInMesh = pores.locations;
    if (!unit) return;
    for (const Vec3& p : g.locationsInMesh) {
        if (solidClearance(*unit, p) <= 0)
            throw NumericalError("locationInMesh " + vec(p) + " lies inside a sphere: it would mesh the solid.");
        if (contacts && bridgeClearance(*unit, *contacts, p) <= 0)
            throw NumericalError("locationInMesh " + vec(p) + " lies inside a bridge: it would mesh the solid.");
    }
}

void warnAboutContacts(const PoreMeshSettings& s)
{
    if (s.contacts == Contacts::shrink || s.contacts == Contacts::grow)
        warning(s.where("contacts") + ": contacts " + std::string(contactsNames.name(s.contacts)) + " " +
                formatNumber(s.contactFactor) + " multiplies every radius: a model change, not a meshing fix "
                "(1 % shrink raised k by about 5 %, 1 % grow lowered it by about 4 %).");
}

/// Snapped meshes read k high by about C (h/r)^2, h the cell at the sphere surfaces: C = 4
/// without prism layers, 2 with them (the simple cubic cell: +11.6 % / +4.3 % at r/h = 6,
/// +2.7 % / +1.5 % at 12; docs/validation.md, "Prism layers"). Says so before the user spends
/// the run, and records the resolution in `extra`.
void warnAboutResolution(double rMin, const PoreMeshSettings& s, Json& extra)
{
    const double dx = 1.0 / s.background;
    extra["minRadiusPerCell"] = rMin / (dx / std::pow(2.0, s.surfaceLevel[1]));
    const double perCell = rMin / (dx / std::pow(2.0, s.surfaceLevel[0]));
    const double coefficient = s.layers > 0 ? 2 : 4;
    const double expectedExcess = coefficient / (perCell * perCell);
    extra["surfaceCellsPerMinRadius"] = perCell;
    // The entry to raise: surfaceLevel where given, else background.
    const std::string at = s.where(s.places.count("surfaceLevel") ? "surfaceLevel" : "background");
    if (perCell < 12)
        warning(at + ": the smallest sphere is " + formatNumber(perCell, 3) + " surface cells in radius (background " +
                std::to_string(s.background) + ", surfaceLevel (" + std::to_string(s.surfaceLevel[0]) + " " +
                std::to_string(s.surfaceLevel[1]) + ")); snapped meshes " + (s.layers > 0 ? "with prism layers" : "without layers") +
                " read k about " + formatNumber(coefficient) + " (h/r)^2 = " + formatNumber(100 * expectedExcess, 2) +
                " % high at that resolution (on dense packs the fluid lost at the contacts pulls the other way). "
                "About 12 cells per radius give 1-2 %: raise surfaceLevel by one (about 4-6x the cells) or background.");
}

/// case.json's record of the castellated prediction.
Json castellatedJson(const CastellatedPrediction& p)
{
    return {{"level", p.level},
            {"cells", {p.cells[0], p.cells[1], p.cells[2]}},
            {"fluidCells", p.fluidCells},
            {"keptCells", p.keptCells},
            {"regions", p.regions},
            {"percolatingRegions", p.percolatingRegions},
            {"predictedLostFraction", p.lostFraction()}};
}

/// The castellated mesh at `level`, predicted; nullopt where its grid is too large to predict.
std::optional<CastellatedPrediction> predictAt(const Packing& unit, const CaseGeometry& g, const PoreMeshSettings& s,
                                               std::array<bool, 3> wrap, int level)
{
    if (castellatedCells(g, level) > maxPredictionCells) return std::nullopt;
    return predictCastellatedMesh(unit, g, wrap, s.flowAxis, level);
}

std::string describe(const CastellatedPrediction& p)
{
    return "the castellated mesh at level " + std::to_string(p.level) + " (" + std::to_string(p.cells[0]) + " x " +
           std::to_string(p.cells[1]) + " x " + std::to_string(p.cells[2]) + " cells) keeps " +
           formatNumber(100 * (1 - p.lostFraction()), 3) + " % of its fluid cells";
}

/// The castellated mesh predicted at the spheres' surface level (CastellatedMesh.cpp). Where it
/// would lose more than maxPredictedLoss of the fluid: with background and surfaceLevel left at
/// their defaults, surfaceLevel is raised to the first level predicted to keep all but
/// targetPredictedLoss, and said; where either was given, InputError at its line naming the
/// level that would keep the pore space. nullopt where the grid is too large to predict (the
/// voxel analysis' points then serve, as before).
std::optional<CastellatedPrediction> castellatedMesh(const Packing& unit, const CaseGeometry& g, PoreMeshSettings& s,
                                                     std::array<bool, 3> wrap)
{
    // The mesh-loss check refuses a mesh that lost more than 10 % of the fluid; the prediction
    // reads 1-2 points under what snappyHexMesh loses where the loss is small (docs/openfoam.md,
    // "Meshing dense packs").
    constexpr double maxPredictedLoss = 0.10, targetPredictedLoss = 0.07;
    const int level = s.surfaceLevel[0];
    const auto p = predictAt(unit, g, s, wrap, level);
    if (!p) {
        info("poreMesh: the castellated mesh is not predicted (" + std::to_string(castellatedCells(g, level)) +
             " cells at level " + std::to_string(level) + "); the points come from the voxel analysis.");
        return std::nullopt;
    }
    info("poreMesh: " + describe(*p) + " in " + std::to_string(p->locations.size()) + " of its " +
         std::to_string(p->regions) + " regions");
    if (p->lostFraction() <= maxPredictedLoss) return p;

    std::optional<CastellatedPrediction> better;
    int tried = level;
    for (int l = level + 1; l <= std::min(6, level + 3); ++l) {
        const auto q = predictAt(unit, g, s, wrap, l);
        if (!q) break;
        tried = l;
        if (q->lostFraction() <= targetPredictedLoss) {
            better = q;
            break;
        }
    }
    const std::string lost = "is predicted to keep only " + formatNumber(100 * (1 - p->lostFraction()), 3) +
                             " % of the fluid cells in its regions that join inlet and outlet (the throats at and near "
                             "the contacts are under about two cells wide, and snappyHexMesh closes them)";
    const bool defaults = !s.places.count("surfaceLevel") && !s.places.count("background");
    if (better && defaults) {
        warning("the castellated mesh at background " + std::to_string(s.background) + ", surfaceLevel (" +
                std::to_string(s.surfaceLevel[0]) + " " + std::to_string(s.surfaceLevel[1]) + ") " + lost +
                "; poreMesh meshes at surfaceLevel (" + std::to_string(better->level) + " " +
                std::to_string(std::max(better->level, s.surfaceLevel[1])) + "): " + describe(*better) +
                ". Set surfaceLevel or background in poreMeshDict to choose.");
        s.surfaceLevel = {better->level, std::max(better->level, s.surfaceLevel[1])};
        return better;
    }
    const std::string key = s.places.count("surfaceLevel") ? "surfaceLevel" : "background";
    // shrink opens the throats by changing the solid, not the mesh: offered last, with its cost in k.
    const std::string shrinkAsLastResort =
        " (contacts shrink F opens the throats too, but changes the model: 1 % shrink raises k by about 5 %, "
        "docs/openfoam.md)";
    const std::string fix =
        better ? "surfaceLevel (" + std::to_string(better->level) + " " + std::to_string(better->level) + ") is predicted to keep " +
                     formatNumber(100 * (1 - better->lostFraction()), 3) + " %; raise surfaceLevel to it (or background about " +
                     std::to_string(1 << (better->level - level)) + " times, a far larger mesh)"
               : tried == level ? "a finer level's castellated mesh has more cells than the prediction takes on (" +
                                          std::to_string(castellatedCells(g, level + 1)) + "); raise surfaceLevel or background" + shrinkAsLastResort
                                : "no surfaceLevel up to " + std::to_string(tried) + " is predicted to keep all but " +
                                      formatNumber(100 * targetPredictedLoss) +
                                      " %; raise background" + shrinkAsLastResort;
    const std::string at = "background " + std::to_string(s.background) + ", surfaceLevel (" +
                           std::to_string(s.surfaceLevel[0]) + " " + std::to_string(s.surfaceLevel[1]) + ")";
    s.fail(key, "gives a mesh too coarse for the pore space: at " + at + " the castellated mesh " + lost + "; " + fix + ".");
}

/// The packing in units of the longest box edge.
Packing scaledPacking(const Packing& packing, double lengthScale)
{
    Packing unit = packing;
    const double inv = 1.0 / lengthScale;
    unit.box.length = unit.box.length * inv;
    unit.container = unit.container.scaled(inv);
    for (auto& sp : unit.spheres) {
        sp.centre = sp.centre * inv;
        sp.radius *= inv;
    }
    return unit;
}

/// The effective packing in units of the longest box edge.
Packing packingInMeshUnits(const Packing& packing, const PoreMeshSettings& s, double lengthScale)
{
    return scaledPacking(effectivePacking(packing, s), lengthScale);
}

/// case.json's contactTreatment: what the contacts setting did, its solid volumes [m^3] and the
/// porosity of the packing's container before and after.
Json contactTreatmentJson(const ContactTreatment& t, const PoreMeshSettings& s, const Packing& unit, double lengthScale)
{
    const double volume = unit.volume();
    const double cube = std::pow(lengthScale, 3);
    const double before = 1 - t.solidBefore / volume, after = 1 - t.solidAfter / volume;
    Json j = {{"mode", std::string(contactsNames.name(s.contacts))},
              {"contacts", t.contacts},
              {"solidVolumeBefore", t.solidBefore * cube},
              {"solidVolumeAfter", t.solidAfter * cube},
              {"porosityBefore", before},
              {"porosityAfter", after},
              {"porosityChange", after - before},
              {"volumes", "exact: sphere volumes less each overlap's lens once (no point in three spheres), "
                          "caps and bridges in closed form (a bridge at a wall: the wall as its tangent plane)"}};
    if (s.contacts == Contacts::shrink || s.contacts == Contacts::grow) j["factor"] = s.contactFactor;
    if (s.contacts == Contacts::bridges || s.contacts == Contacts::caps || s.contacts == Contacts::gap)
        j["size"] = s.contactSize;
    if (s.contacts == Contacts::bridges) j["bridges"] = t.bridges.size();
    if (s.contacts == Contacts::caps) j["caps"] = t.caps.size();
    return j;
}

/// Results of an earlier mesh go: time folders, processor folders, the old polyMesh, the record
/// of it (mesh.json) and the solver's output.
void removeEarlierResults(const fs::path& caseDir)
{
    detail::removeRunOutput(caseDir, detail::runOutputs);
    fs::remove_all(caseDir / "postProcessing" / "foamPermeability");
    fs::remove_all(caseDir / "flowCurve");
    fs::remove_all(caseDir / "constant" / "polyMesh");
    fs::remove(caseDir / "postProcessing" / "poreMesh" / "mesh.json");
}

/// Which axes the pore-space regions connect through: cyclic sides, and the flow for bodyForce.
std::array<bool, 3> wrapAxes(const CaseGeometry& g, const PoreMeshSettings& s)
{
    std::array<bool, 3> wrap{false, false, false};
    const auto sides = detail::sideAxes(s.flowAxis);
    if (s.sides == Sides::cyclic) wrap[sides[0]] = wrap[sides[1]] = true;
    if (g.drive == Drive::bodyForce) wrap[s.flowAxis] = true;
    return wrap;
}

/// The template's 0.orig, constant and system over the case, and 0 afresh from 0.orig.
void copyTemplate(const fs::path& caseDir, const fs::path& templateDir)
{
    for (const char* part : {"0.orig", "constant", "system"})
        fs::copy(templateDir / part, caseDir / part, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    fs::remove_all(caseDir / "0");
    fs::copy(caseDir / "0.orig", caseDir / "0", fs::copy_options::recursive);
}

/// Writes `text` to `file`, or removes `file` when it is not wanted (a stale one must go).
void writeOrRemove(const fs::path& file, bool wanted, const std::function<std::string()>& text)
{
    if (wanted)
        writeTextFile(file, text());
    else
        fs::remove(file);
}

void writeDictionaries(const fs::path& caseDir, const CaseGeometry& g, const PoreMeshSettings& s, int ranks)
{
    writeTextFile(caseDir / "system" / "poreMeshParameters", detail::poreMeshParameters(g, s));
    writeTextFile(caseDir / "system" / "driveSettings", detail::driveSettings(g, s));
    writeTextFile(caseDir / "system" / "decomposeParDict", detail::decomposeParDict(std::max(ranks, 2), s.flowAxis, s.sides == Sides::cyclic));
    writeOrRemove(caseDir / "system" / "packingFaces", s.buffer > 0, [&] { return detail::packingFaces(g, s); });
    writeOrRemove(caseDir / "system" / "sideFlowRates", s.sides == Sides::cyclic, [&] { return detail::sideFlowRates(s); });
    writeOrRemove(caseDir / "constant" / "fvOptions", g.drive == Drive::bodyForce, [&] { return detail::fvOptions(g, s); });
}

/// case.json: everything foamPermeability and the mesh-loss check need, `extra` merged in.
Json caseJson(const CaseGeometry& g, const PoreSpace& pores, const PoreMeshSettings& s, std::size_t triangles,
              double solidBoxVolume, const Json& extra)
{
    const double dx = 1.0 / s.background;
    const double meshBoxVolume = g.flowLength * g.crossSection;
    Json j;
    j["lengthScale"] = g.lengthScale;
    j["flowDirection"] = axisName(s.flowAxis);
    j["sides"] = std::string(sidesNames.name(s.sides));
    j["drive"] = std::string(driveNames.name(g.drive));
    j["pressureDrop"] = g.pressureDrop;
    j["bodyForce"] = g.bodyForce;
    j["flowLength"] = g.flowLength;
    j["crossSection"] = g.crossSection;
    j["meshBoxVolume"] = meshBoxVolume;
    j["boxLength"] = {g.upper.x - g.lower.x, g.upper.y - g.lower.y, g.upper.z - g.lower.z};
    j["porosity"] = g.porosity;
    // The fluid of the voxelised solid, buffers added: what the mesh should hold (pockets included).
    // Bridges and caps are not in the voxels of the spheres: their exact volume is.
    j["voxelPorosity"] = 1 - ((1 - pores.porosity) * solidBoxVolume + g.unseenSolid) / meshBoxVolume;
    j["buffer"] = s.buffer;
    j["packingLength"] = g.packingLength;
    if (s.buffer > 0) j["packingPlanes"] = {g.packingPlanes[0], g.packingPlanes[1]};
    j["background"] = s.background;
    j["backgroundCells"] = {g.cells[0], g.cells[1], g.cells[2]};
    j["surfaceLevel"] = {s.surfaceLevel[0], s.surfaceLevel[1]};
    j["layers"] = s.layers;
    j["layerThickness"] = s.layerThickness;
    j["contacts"] = std::string(contactsNames.name(s.contacts));
    j["contactFactor"] = s.contactFactor;
    j["contactSize"] = s.contactSize;
    j["triangles"] = triangles;
    j["locationInMesh"] = {g.locationInMesh.x, g.locationInMesh.y, g.locationInMesh.z};
    Json locations = Json::array();
    for (const Vec3& p : g.locationsInMesh) locations.push_back({p.x, p.y, p.z});
    j["locationsInMesh"] = locations;
    j["locationClearance"] = pores.clearance;
    // The voxels of the solid's own box (buffers left out), regions 6-connected as the mesh's cells.
    j["poreSpace"] = {{"voxels", {pores.voxels[0], pores.voxels[1], pores.voxels[2]}},
                      {"components", pores.components},
                      {"largestFraction", pores.largestFraction},
                      {"pocketFraction", pores.pocketFraction},
                      {"porosity", pores.porosity},
                      {"connectedPorosity", pores.connectedPorosity},
                      {"isolatedPorosity", pores.isolatedPorosity},
                      {"clusters", pores.components},
                      {"percolatingClusters", pores.percolatingComponents},
                      {"unmeshedClusters", pores.unmeshedRegions}};
    j["flowRateEstimate"] = g.flowRateEstimate;
    j["flowRateTolerance"] = s.flowRateTolerance;
    j["flowRateWindow"] = s.flowRateWindow;
    j["maxIterations"] = s.maxIterations;
    j["finestCell"] = dx / std::pow(2.0, s.surfaceLevel[1]);
    for (const auto& [key, value] : extra.items()) j[key] = value;
    return j;
}

/// The part of writePoreMeshCase shared by packings and surfaces: the template, the dictionaries,
/// pores.stl (`surface`, mesh units) and case.json (`extra` merged in). `solidBoxVolume` is the
/// volume of the solid's own box in mesh units: with the voxel porosity it gives voxelPorosity,
/// the fluid fraction of the whole mesh box (buffers fluid) that the mesh-loss check compares with.
Json writeCaseFiles(const fs::path& caseDir, const CaseGeometry& g, const PoreSpace& pores, const PoreMeshSettings& s,
                    const fs::path& templateDir, int ranks, const TriangleMesh& surface, double solidBoxVolume,
                    const Json& extra, const TriangleMesh* wall = nullptr)
{
    fs::create_directories(caseDir);
    removeEarlierResults(caseDir);
    copyTemplate(caseDir, templateDir);
    writeDictionaries(caseDir, g, s, ranks);
    writeStlBinary(caseDir / "constant" / "triSurface" / "pores.stl", surface, "spheres");
    // Not container.stl: a surface container's own STL is usually that file of the same case.
    const fs::path wallFile = caseDir / "constant" / "triSurface" / "containerWall.stl";
    if (wall)
        writeStlBinary(wallFile, *wall, "container");
    else
        fs::remove(wallFile);
    const Json j = caseJson(g, pores, s, surface.triangles.size(), solidBoxVolume, extra);
    writeJson(caseDir / "postProcessing" / "poreMesh" / "case.json", j);
    return j;
}

} // namespace

Json writePoreMeshCase(const fs::path& caseDir, const Packing& packing, const PoreMeshSettings& given,
                       const fs::path& templateDir, int ranks)
{
    requireTemplate(templateDir, ranks);
    PoreMeshSettings s = given;
    CaseGeometry g = caseGeometry(packing, s);
    warnAboutContacts(s);

    // Work in units of the longest edge: the mesh is O(1) and nu = 1 (minVol trap avoided).
    const Packing unit = packingInMeshUnits(packing, s, g.lengthScale);
    const ContactTreatment contacts = treatContacts(scaledPacking(packing, g.lengthScale), unit, s);
    const std::array<bool, 3> wrap = wrapAxes(g, s);
    const auto mesh = castellatedMesh(unit, g, s, wrap); // may raise surfaceLevel
    if (s.surfaceLevel != given.surfaceLevel) g = caseGeometry(packing, s);
    g.unseenSolid = contacts.unseenSolid;
    g.porosity -= contacts.unseenSolid / (g.flowLength * g.crossSection);
    const double rMin = unit.minRadius();
    const double memoryEstimate = checkPoreMeshInput(unit, g, s).total(); // before anything is allocated or written
    const PoreSpace pores = analysePoreSpace(unit, wrap, s.flowAxis, analysisResolution(s, 6.0 / rMin));
    setLocations(g, pores, &unit, &contacts);
    warnAboutPoreSpace(pores, s);

    Json extra;
    extra["contactTreatment"] = contactTreatmentJson(contacts, s, unit, g.lengthScale);
    if (mesh && !mesh->locations.empty()) {
        // The points from the mesh's own cells: in the regions its castellation keeps.
        g.locationInMesh = mesh->locations.front();
        g.locationsInMesh = mesh->locations;
    }
    if (mesh) extra["castellated"] = castellatedJson(*mesh);
    extra["packingPorosity"] = 1 - unit.solidVolume() / unit.volume();
    extra["memoryEstimate"] = memoryEstimate;
    warnAboutResolution(rMin, s, extra);
    extra["spheres"] = packing.spheres.size();
    extra["sphereRefinement"] = g.sphereRefinement;
    if (s.flowCurve)
        extra["flowCurve"] = {{"reynolds", s.flowCurve->reynolds},
                              {"nu", s.flowCurve->nu},
                              {"rho", s.flowCurve->rho},
                              {"diameter", sauterDiameter(unit)}}; // mesh units
    if (s.flowCurve && unit.container.type == ContainerType::Cylinder)
        extra["flowCurve"]["tubeDiameter"] = 2 * unit.container.outerRadius;
    std::optional<TriangleMesh> wall;
    if (g.containerWall) {
        // Through the buffers and a cell past the mesh box's ends; facets no longer than the finest cell.
        const int f = s.flowAxis;
        const double dx = 1.0 / s.background;
        wall = unit.container.type == ContainerType::Surface
                   ? surfaceWall(unit.container, f, 0, g.packingLength) // its ends on the packing's faces opened
                   : containerWall(unit.container, g.lower[f] - dx, g.upper[f] + dx, dx / std::pow(2.0, s.surfaceLevel[1]));
        extra["container"] = packing.container.header();
        extra["containerTriangles"] = wall->triangles.size();
    }
    const double finest = 1.0 / s.background / std::pow(2.0, s.surfaceLevel[1]);
    return writeCaseFiles(caseDir, g, pores, s, templateDir, ranks,
                          contactSurface(unit, contacts, g.sphereRefinement, finest), unit.volume(), extra,
                          wall ? &*wall : nullptr);
}

Json writePoreMeshCase(const fs::path& caseDir, const SurfaceSolid& solid, const PoreMeshSettings& s,
                       const fs::path& templateDir, int ranks)
{
    requireTemplate(templateDir, ranks);
    if (s.flowCurve)
        s.fail("reynolds", "needs the spheres of a packing: the flow curve's Reynolds number is U d32 / nu with the "
                           "spheres' Sauter diameter, which a surface or an image does not give. Leave reynolds out.");
    // The surface voxelised on the analysis grid (an image's own voxels): locationInMesh, the
    // porosity, the stopping scale.
    const VoxelGrid voxels = solid.voxels ? *solid.voxels
                                          : pores::voxeliseSurface(solid.mesh, solid.box, analysisResolution(s, 0), solid.source);
    CaseGeometry g = caseGeometry(solid, voxels, s);
    const double inv = 1.0 / g.lengthScale;
    const double memoryEstimate = checkPoreMeshMemory(g, surfaceArea(solid.mesh) * inv * inv, s).total();
    Box unitBox = solid.box;
    unitBox.length = unitBox.length * inv;
    VoxelGrid unitVoxels = voxels;
    unitVoxels.spacing *= inv;
    const PoreSpace pores = analysePoreSpace(unitVoxels, unitBox, wrapAxes(g, s), s.flowAxis);
    setLocations(g, pores, nullptr);
    warnAboutPoreSpace(pores, s);

    TriangleMesh unit = solid.mesh;
    for (Vec3& v : unit.vertices) v = v * inv;
    Json extra;
    extra["packingPorosity"] = pores.porosity; // the surface's own box, from its voxels
    extra["memoryEstimate"] = memoryEstimate;
    extra["surface"] = solid.source;
    if (solid.voxels) {
        extra["image"] = solid.source;
        extra["imageVoxels"] = {voxels.cells[0], voxels.cells[1], voxels.cells[2]};
        extra["voxelSize"] = voxels.spacing;
        extra["imageSmoothing"] = s.imageSmoothing;
        // The iso-surface's solid (inside the box and its caps outside) against the voxels', for
        // a surface that crosses no box face the measure of how well it keeps the solid volume.
        extra["surfaceSolidVolume"] = signedVolume(solid.mesh);
        extra["voxelSolidVolume"] = (1 - voxels.porosity()) * solid.box.volume();
    }
    extra["bounds"] = {{solid.lower.x, solid.lower.y, solid.lower.z},
                       {solid.lower.x + solid.box.length.x, solid.lower.y + solid.box.length.y,
                        solid.lower.z + solid.box.length.z}};
    extra["spheres"] = 0;
    return writeCaseFiles(caseDir, g, pores, s, templateDir, ranks, unit, unitBox.volume(), extra);
}

} // namespace packfoam::utilities
