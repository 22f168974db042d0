// The dictionaries poreMesh and foamPermeability write into a case: system/poreMeshParameters
// (what the template's blockMeshDict and snappyHexMeshDict include), driveSettings,
// packingFaces, decomposeParDict and constant/fvOptions; and the removal of a run's output.
// Settings follow docs/openfoam.md, "OpenFOAM v1912 as packaged by Debian".
#include "CaseFiles.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>

namespace packfoam::utilities::detail {

namespace {

std::string header(const std::string& location, const std::string& object)
{
    return "/*--------------------------------*- C++ -*----------------------------------*\\\n"
           "  Written by poreMesh (packFoam) from constant/packing.csv and system/poreMeshDict.\n"
           "\\*---------------------------------------------------------------------------*/\n"
           "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       dictionary;\n"
           "    location    \"" + location + "\";\n    object      " + object + ";\n}\n\n";
}

// Faces of the hex (0 1 2 3 4 5 6 7) on the low and high side of each axis, outward.
const char* hexFace(int axis, bool high)
{
    static const char* faces[3][2] = {{"(0 4 7 3)", "(2 6 5 1)"}, {"(1 5 4 0)", "(3 7 6 2)"}, {"(0 3 2 1)", "(4 5 6 7)"}};
    return faces[axis][high ? 1 : 0];
}

/// The blockMesh patches: inlet and outlet (a cyclic pair for a body force), the sides.
std::string boundaryPatches(const CaseGeometry& g, const PoreMeshSettings& s)
{
    std::ostringstream o;
    const int f = s.flowAxis;
    const bool flowCyclic = g.drive == Drive::bodyForce;
    auto patch = [&](const std::string& name, const std::string& type, const std::string& faces,
                     const std::string& neighbour) {
        o << "    " << name << "\n    {\n        type " << type << ";\n";
        if (!neighbour.empty()) o << "        neighbourPatch " << neighbour << ";\n";
        o << "        faces (" << faces << ");\n    }\n";
    };
    patch("inlet", flowCyclic ? "cyclic" : "patch", hexFace(f, false), flowCyclic ? "outlet" : "");
    patch("outlet", flowCyclic ? "cyclic" : "patch", hexFace(f, true), flowCyclic ? "inlet" : "");
    const auto sides = sideAxes(f);
    if (s.sides == Sides::cyclic) {
        for (int ax : sides) {
            const std::string lo = "side" + axisName(ax) + "Low", hi = "side" + axisName(ax) + "High";
            patch(lo, "cyclic", hexFace(ax, false), hi);
            patch(hi, "cyclic", hexFace(ax, true), lo);
        }
    } else {
        std::string faces;
        for (int ax : sides) faces += std::string(hexFace(ax, false)) + " " + hexFace(ax, true) + " ";
        faces.pop_back();
        patch("sides", std::string(sidesNames.name(s.sides)), faces, "");
    }
    return o.str();
}

} // namespace

std::string axisName(int axis) { return std::string(axisNames.name(axis)); }

std::string vec(const Vec3& v)
{
    std::ostringstream s;
    s.precision(12);
    s << '(' << v.x << ' ' << v.y << ' ' << v.z << ')';
    return s.str();
}

std::string num(double v)
{
    std::ostringstream s;
    s.precision(12);
    s << v;
    return s.str();
}

std::array<int, 2> sideAxes(int flowAxis) { return {(flowAxis + 1) % 3, (flowAxis + 2) % 3}; }

std::string poreMeshParameters(const CaseGeometry& g, const PoreMeshSettings& s)
{
    std::ostringstream o;
    o << header("system", "poreMeshParameters");
    o << "// Rewritten by poreMesh on every run: change system/poreMeshDict, not this file.\n"
      << "// Included by system/blockMeshDict and system/snappyHexMeshDict.\n\n"
      << "// Background mesh: the box in units of the longest edge (" << num(g.lengthScale) << " m),\n"
      << "// " << s.background << " cells along the longest edge.\n";
    for (int a = 0; a < 3; ++a) o << axisName(a) << "Min " << num(g.lower[a]) << ";\n";
    for (int a = 0; a < 3; ++a) o << axisName(a) << "Max " << num(g.upper[a]) << ";\n";
    o << "backgroundCells (" << g.cells[0] << ' ' << g.cells[1] << ' ' << g.cells[2] << ");\n\n"
      << "boundaryPatches\n(\n" << boundaryPatches(g, s) << ");\n\n"
      << "// Refinement levels (min max) at the sphere surfaces.\n"
      << "surfaceLevel (" << s.surfaceLevel[0] << ' ' << s.surfaceLevel[1] << ");\n\n"
      << "// Prism layers on the sphere surfaces (poreMeshDict layers, layerThickness: each layer's\n"
      << "// thickness over the surface cell size).\n"
      << "addSurfaceLayers " << (s.layers > 0 ? "true" : "false") << ";\n"
      << "surfaceLayers " << std::max(s.layers, 1) << ";\n"
      << "layerThickness " << num(s.layerThickness) << ";\n\n"
      << "// The container's wall (constant/triSurface/containerWall.stl, a tube's or a closed surface's): its own wall\n"
      << "// patch, at the spheres' levels and layers; empty for a box, whose faces bound the mesh.\n";
    if (g.containerWall)
        o << "containerGeometry { containerWall.stl { type triSurfaceMesh; name container; } }\n"
          << "containerSurface { container { level (" << s.surfaceLevel[0] << ' ' << s.surfaceLevel[1]
          << "); patchInfo { type wall; } } }\n"
          << "containerLayers { container { nSurfaceLayers " << std::max(s.layers, 1) << "; } }\n\n";
    else
        o << "containerGeometry { }\ncontainerSurface { }\ncontainerLayers { }\n\n";
    o << "// Chosen by poreMesh in the largest connected pore, checked outside every sphere.\n"
      << "locationInMesh " << vec(g.locationInMesh) << ";\n\n"
      << "// The same and a point in every other pore region that joins inlet and outlet, all unzoned\n"
      << "// (cellZone none): snappyHexMesh keeps every region holding one.\n"
      << "locationsInMesh\n(\n";
    const auto& points = g.locationsInMesh.empty() ? std::vector<Vec3>{g.locationInMesh} : g.locationsInMesh;
    for (const Vec3& p : points) o << "    (" << vec(p) << " none)\n";
    o << ");\n";
    return o.str();
}

std::string driveSettings(const CaseGeometry& g, const PoreMeshSettings& s)
{
    std::ostringstream o;
    o << header("system", "driveSettings");
    o << "// Included by 0/U, 0/p and system/controlDict.\n";
    if (g.drive == Drive::pressure) {
        o << "// Pressure drive: kinematic pressure " << num(g.pressureDrop) << " at the inlet, 0 at the outlet.\n"
          << "inletU  { type zeroGradient; }\noutletU { type zeroGradient; }\n"
          << "inletP  { type fixedValue; value uniform " << num(g.pressureDrop) << "; }\n"
          << "outletP { type fixedValue; value uniform 0; }\n";
    } else {
        o << "// Body-force drive: inlet and outlet are a cyclic pair; constant/fvOptions applies the\n"
          << "// kinematic pressure gradient " << num(g.bodyForce) << " along " << axisName(s.flowAxis) << ".\n"
          << "inletU  { type cyclic; }\noutletU { type cyclic; }\n"
          << "inletP  { type cyclic; }\noutletP { type cyclic; }\n";
    }
    o << "\n// The run ends when the outlet flow rate changes by less than flowRateTolerance (absolute:\n"
      << "// " << num(s.flowRateTolerance) << " relative times the Kozeny-Carman estimate "
      << num(g.flowRateEstimate) << ") against its mean over flowRateWindow iterations.\n"
      << "flowRateTolerance " << num(s.flowRateTolerance * g.flowRateEstimate) << ";\n"
      << "flowRateWindow    " << s.flowRateWindow << ";\n"
      << "maxIterations     " << s.maxIterations << ";\n";
    return o.str();
}

// Area-averaged pressure on two planes just inside the packing's inlet and outlet faces, so
// that k with buffers is the packing's own (the empty buffers' pressure drop left out).
std::string packingFaces(const CaseGeometry& g, const PoreMeshSettings& s)
{
    std::ostringstream o;
    o << "// Included by system/controlDict's functions (#includeIfPresent): pressure on planes at "
      << axisName(s.flowAxis) << " = " << num(g.packingPlanes[0]) << " and " << num(g.packingPlanes[1]) << ",\n"
      << "// just inside the packing's faces (the buffers lie outside them).\n";
    Vec3 normal;
    normal[s.flowAxis] = 1;
    const char* names[2] = {"packingInletPressure", "packingOutletPressure"};
    for (int i = 0; i < 2; ++i) {
        Vec3 point = 0.5 * (g.lower + g.upper);
        point[s.flowAxis] = g.packingPlanes[i];
        o << names[i] << "\n{\n    type            surfaceFieldValue;\n    libs            (fieldFunctionObjects);\n"
          << "    regionType      sampledSurface;\n    name            " << (i == 0 ? "packingInlet" : "packingOutlet")
          << ";\n    sampledSurfaceDict\n    {\n        type        cuttingPlane;\n        planeType   pointAndNormal;\n"
          << "        pointAndNormalDict { point " << vec(point) << "; normal " << vec(normal) << "; }\n"
          << "        interpolate false;\n    }\n    operation       areaAverage;\n    fields          (p);\n"
          << "    writeFields     false;\n    log             false;\n    writeControl    timeStep;\n"
          << "    writeInterval   1;\n}\n\n";
    }
    return o.str();
}

std::string sideFlowRateName(int axis) { return "side" + axisName(axis) + "FlowRate"; }

std::string sideFlowRates(const PoreMeshSettings& s)
{
    std::ostringstream o;
    o << "// Included by system/controlDict's functions (#includeIfPresent): the volumetric flow rate\n"
      << "// through the High patch of each cyclic side pair (outward normal +axis), every iteration:\n"
      << "// the transverse flux of a run, the off-diagonal terms of the permeability tensor.\n";
    for (int axis : sideAxes(s.flowAxis))
        o << sideFlowRateName(axis) << "\n{\n    $flowRate;\n    name            side" << axisName(axis) << "High;\n}\n\n";
    return o.str();
}

std::string fvOptions(const CaseGeometry& g, const PoreMeshSettings& s)
{
    Vec3 force;
    force[s.flowAxis] = g.bodyForce;
    std::ostringstream o;
    o << header("constant", "fvOptions");
    o << "// Uniform kinematic body force = the mean pressure gradient of the periodic cell.\n"
      << "pressureGradient\n{\n    type            vectorSemiImplicitSource;\n    active          yes;\n"
      << "    selectionMode   all;\n    volumeMode      specific;\n    injectionRateSuSp\n    {\n"
      << "        U           (" << vec(force) << " 0);\n    }\n}\n";
    return o.str();
}

std::string decomposeParDict(int ranks, int flowAxis, bool cyclicSides)
{
    const int axis = sideAxes(flowAxis)[0];
    std::array<int, 3> n{1, 1, 1};
    n[axis] = ranks;
    std::ostringstream o;
    o << header("system", "decomposeParDict");
    o << "// Geometric decomposition (scotch, metis and kahip are stubs in Debian's v1912).\n"
      << "numberOfSubdomains " << ranks << ";\n\nmethod          simple;\n\ncoeffs\n{\n    n               ("
      << n[0] << ' ' << n[1] << ' ' << n[2] << ");\n    delta           0.001;\n}\n";
    if (cyclicSides)
        // The slabs would put the two halves of this cyclic pair on different ranks, which leaves
        // the pair without faces (its flow rate's function object then stops simpleFoam).
        o << "\n// Keep each face of the cyclic side pair across the slabs on one rank with its partner.\n"
          << "preservePatches (side" << axisName(axis) << "Low side" << axisName(axis) << "High);\n";
    return o.str();
}

void removeRunOutput(const std::filesystem::path& caseDir, std::initializer_list<const char*> outputs)
{
    namespace fs = std::filesystem;
    for (const auto& e : fs::directory_iterator(caseDir)) {
        const std::string name = e.path().filename().string();
        char* end = nullptr;
        const double t = std::strtod(name.c_str(), &end);
        const bool timeFolder = end != name.c_str() && *end == '\0' && t > 0;
        if (e.is_directory() && (timeFolder || name.rfind("processor", 0) == 0)) fs::remove_all(e.path());
    }
    for (const char* output : outputs) fs::remove_all(caseDir / "postProcessing" / output);
}

} // namespace packfoam::utilities::detail
