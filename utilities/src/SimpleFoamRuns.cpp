// The simpleFoam driver of foamPermeability -run and its flow curve: the drive measured from a
// run's output, the serial or decomposed run continued until the one convergence rule
// (judgeFlowRate) accepts its flow rate.
#include "packfoam/utilities/FoamPermeability.hpp"

#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/core/Numbers.hpp"
#include "packfoam/utilities/FoamOutput.hpp"
#include "packfoam/utilities/FoamRunner.hpp"
#include "packfoam/utilities/PoreMesh.hpp"

#include "CaseFiles.hpp"
#include "SimpleFoamRuns.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace packfoam::utilities {

namespace fs = std::filesystem;

namespace detail {

void requireAcceptedMesh(const fs::path& caseDir)
{
    const fs::path meshJson = caseDir / "postProcessing" / "poreMesh" / "mesh.json";
    if (!fs::is_regular_file(meshJson)) return;
    const Json mesh = readJson(meshJson);
    if (const auto it = mesh.find("unfinished"); it != mesh.end())
        throw IoError((caseDir / "constant" / "polyMesh").string() + " is not a finished pore mesh: " +
                      it->get<std::string>() + " Run poreMesh -case " + caseDir.string() +
                      " -run again; or, if you have meshed the case by hand since, remove " + meshJson.string() +
                      " first.");
    if (const auto it = mesh.find("refused"); it != mesh.end())
        throw NumericalError("poreMesh refused the mesh in " + (caseDir / "constant" / "polyMesh").string() + " (" +
                             meshJson.string() + "): " + it->get<std::string>() +
                             " It is kept for inspection, not for a permeability; mesh the case again with the fix.");
}

/// The last area-averaged pressure of a surfaceFieldValue function object.
static double lastPressure(const fs::path& caseDir, const std::string& name)
{
    return readFunctionObjectColumn(caseDir, name, "surfaceFieldValue.dat", "areaAverage(p)", 1).last();
}

/// The pressure drop over the patches (or, with buffers, over the packing's planes), or the
/// body force of a periodic cell.
DarcyDrive measureDrive(const fs::path& caseDir, const Json& caseInfo, const fs::path& caseJson)
{
    DarcyDrive d;
    const double length = caseInfo.at("flowLength");
    d.darcyLength = length;
    d.planes = caseInfo.contains("packingPlanes");
    if (caseJsonEnum(caseInfo, "drive", driveNames, caseJson) == Drive::pressure) {
        d.wholeDomainDrop = lastPressure(caseDir, "inletPressure") - lastPressure(caseDir, "outletPressure");
        d.pressureDrop = d.wholeDomainDrop;
        if (d.planes) {
            // Buffers: k of the packing alone, from the pressure on planes just inside its faces.
            d.pressureDrop = lastPressure(caseDir, "packingInletPressure") - lastPressure(caseDir, "packingOutletPressure");
            d.darcyLength = caseInfo.at("packingPlanes")[1].get<double>() - caseInfo.at("packingPlanes")[0].get<double>();
        }
        d.pressureGradient = d.pressureDrop / d.darcyLength;
    } else {
        d.pressureGradient = caseInfo.at("bodyForce");
        d.pressureDrop = d.pressureGradient * length;
        d.wholeDomainDrop = d.pressureDrop;
    }
    return d;
}

} // namespace detail

namespace {

/// The decomposition of a parallel simpleFoam run: slabs across the first side axis, as poreMesh
/// meshes in parallel.
void writeSolverDecomposition(const fs::path& caseDir, int ranks)
{
    const fs::path caseJson = caseDir / "postProcessing" / "poreMesh" / "case.json";
    const Json c = readJson(caseJson);
    const int flowAxis = caseJsonEnum(c, "flowDirection", axisNames, caseJson);
    const bool cyclicSides = caseJsonEnum(c, "sides", sidesNames, caseJson) == Sides::cyclic;
    writeTextFile(caseDir / "system" / "decomposeParDict", detail::decomposeParDict(ranks, flowAxis, cyclicSides));
}

/// system/continueRun (included by controlDict): the next pass starts from the last written
/// state and runs to endTime, its only write time (writeInterval endTime: the iterations of the
/// pass lie between endTime - window and endTime), with the runTimeControl stop held back until
/// then, so that the judge sees a whole new window.
void writeContinuation(const fs::path& caseDir, long endTime, long flowRateStart)
{
    std::ostringstream o;
    o << "// Written by foamPermeability -run: simpleFoam stopped on a flow rate the convergence judge\n"
      << "// did not accept, so the run goes on from its last state. Removed when the run ends.\n"
      << "startFrom       latestTime;\nendTime         " << endTime << ";\nwriteInterval   " << endTime
      << ";\nflowRateStart   " << flowRateStart << ";\n";
    writeTextFile(caseDir / "system" / "continueRun", o.str());
}

} // namespace

namespace detail {

double runToSteadyFlow(const fs::path& caseDir, int ranks, const std::string& log, int window, double tolerance,
                       long maxIterations, std::optional<long> continueFrom)
{
    double wall = 0;
    long endTime = 0;
    // The judge waits for a whole window of the new drive.
    if (continueFrom) writeContinuation(caseDir, maxIterations, *continueFrom + window);
    for (int pass = 1;; ++pass) {
        const std::string name = pass == 1 ? log : log + "." + std::to_string(pass);
        wall += runFoam(caseDir, {"simpleFoam", {}, name, ranks}).wallSeconds;
        // The one rule: the run ends when the judge accepts the flow rate, or at the cap.
        const TimeSeries q = readFunctionObjectColumn(caseDir, "flowRate", "surfaceFieldValue.dat", "sum(phi)", 1);
        const long done = std::lround(q.time.back());
        const FlowRateVerdict v = judgeFlowRate(q, window, tolerance);
        if (v.steady || done >= maxIterations || !std::isfinite(q.last())) break;
        endTime = std::min(maxIterations, done + window);
        info("foamPermeability: simpleFoam stopped at iteration " + std::to_string(done) + " with the flow rate still "
             "moving (change " + formatNumber(v.change, 3) + " over " + std::to_string(window) + " iterations, "
             "extrapolated remaining change " + formatNumber(v.remaining, 3) + "); continuing to " +
             std::to_string(endTime) + " (" + log + "." + std::to_string(pass + 1) + ").");
        writeContinuation(caseDir, endTime, endTime);
    }
    fs::remove(caseDir / "system" / "continueRun");
    return wall;
}

} // namespace detail

double runSimpleFoam(const fs::path& caseDir, int ranks)
{
    if (ranks < 1) throw InputError("-parallel " + std::to_string(ranks) + ": the number of ranks must be >= 1.");
    if (isAllAxesCase(caseDir)) {
        double wall = 0;
        for (int a = 0; a < 3; ++a) wall += runSimpleFoam(axisCase(caseDir, a), ranks);
        return wall;
    }
    if (!fs::is_regular_file(caseDir / "constant" / "polyMesh" / "owner"))
        throw IoError("no mesh in " + (caseDir / "constant" / "polyMesh").string() + "; run poreMesh -run -case " +
                      caseDir.string() + " first.");
    detail::requireAcceptedMesh(caseDir);
    requireOpenFoam(ranks > 1 ? std::vector<std::string>{"simpleFoam", "decomposePar", "reconstructPar", "mpirun"}
                              : std::vector<std::string>{"simpleFoam"});
    // A fresh run: earlier iterations and their function-object output would mix in, and an
    // earlier flow curve started from another creeping state.
    detail::removeRunOutput(caseDir, detail::runOutputs);
    fs::remove_all(caseDir / "flowCurve");
    fs::remove(caseDir / "system" / "continueRun");
    if (!fs::is_directory(caseDir / "0")) fs::copy(caseDir / "0.orig", caseDir / "0", fs::copy_options::recursive);

    const Json info_ = readJson(caseDir / "postProcessing" / "poreMesh" / "case.json");
    const int window = info_.value("flowRateWindow", 100);
    const double tolerance = info_.value("flowRateTolerance", 1e-6);
    const long maxIterations = info_.value("maxIterations", 20000L);
    if (ranks > 1) {
        writeSolverDecomposition(caseDir, ranks);
        runFoam(caseDir, {"decomposePar", {"-force"}, "", 1});
    }
    const double wall = detail::runToSteadyFlow(caseDir, ranks, "log.simpleFoam", window, tolerance, maxIterations);
    if (ranks > 1) runFoam(caseDir, {"reconstructPar", {"-latestTime"}, "", 1});
    return wall;
}

} // namespace packfoam::utilities
