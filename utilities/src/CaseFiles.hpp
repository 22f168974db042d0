// The files of an OpenFOAM case that poreMesh and foamPermeability write or clear (private to
// the library): number formatting for dictionaries, the axes across the flow, the dictionary
// writers, and the removal of an earlier run's output.
#pragma once

#include "packfoam/utilities/PoreMesh.hpp"

#include <array>
#include <filesystem>
#include <initializer_list>
#include <string>

namespace packfoam::utilities::detail {

/// "x", "y" or "z".
std::string axisName(int axis);
/// "(x y z)" with 12 significant digits, as every written dictionary prints a point.
std::string vec(const Vec3& v);
/// A number with 12 significant digits.
std::string num(double v);
/// The two axes across the flow, in cyclic order after it.
std::array<int, 2> sideAxes(int flowAxis);

/// system/poreMeshParameters: what foamCase/system/{blockMeshDict,snappyHexMeshDict} include
/// (the mesh box, background cells, patches, surface level, locationInMesh).
std::string poreMeshParameters(const CaseGeometry& g, const PoreMeshSettings& s);
/// system/driveSettings: boundary conditions of the drive and the stopping rule's numbers.
std::string driveSettings(const CaseGeometry& g, const PoreMeshSettings& s);
/// system/packingFaces: the pressure planes just inside the packing's faces (buffers).
std::string packingFaces(const CaseGeometry& g, const PoreMeshSettings& s);
/// system/sideFlowRates (sides cyclic): the flow rate through each side axis's High patch
/// (function objects side<axis>FlowRate), the transverse flux of the tensor's off-diagonal terms.
std::string sideFlowRates(const PoreMeshSettings& s);
/// The function objects a simpleFoam run writes under postProcessing/ (removed before a rerun).
inline constexpr std::initializer_list<const char*> runOutputs = {
    "flowRate", "inletPressure", "outletPressure", "packingInletPressure", "packingOutletPressure", "residuals",
    "steadyFlowRate", "sidexFlowRate", "sideyFlowRate", "sidezFlowRate"};
/// The function object of the flow rate through the cyclic side normal to `axis`.
std::string sideFlowRateName(int axis);
/// constant/fvOptions: the uniform body force of drive bodyForce.
std::string fvOptions(const CaseGeometry& g, const PoreMeshSettings& s);
/// system/decomposeParDict: method simple, `ranks` slabs along the first axis across the flow;
/// with cyclic sides, that axis's side pair preserved on one rank (preservePatches).
std::string decomposeParDict(int ranks, int flowAxis, bool cyclicSides);

/// Removes what a run left in the case: the time folders after 0, the processor folders and
/// postProcessing/<name> of each of `outputs`.
void removeRunOutput(const std::filesystem::path& caseDir, std::initializer_list<const char*> outputs);

} // namespace packfoam::utilities::detail
