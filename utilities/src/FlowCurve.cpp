// The flow curve of a packed bed with simpleFoam: after the creeping run, the steady flow at each
// Reynolds number of poreMeshDict's `reynolds`, each from the one before, in the case's
// flowCurve/ folder (the mesh linked, the creeping state copied), and Forchheimer's law fitted
// to all of them (core/FlowCurve.hpp). In mesh units nu = 1 and the length unit is the box edge
// L, so Re_p = U d32 is the same number in both frames; a velocity is U nu / L and a kinematic
// pressure gradient G rho nu^2 / L^3 in SI.
#include "packfoam/utilities/FoamPermeability.hpp"

#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Dictionary.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/FlowCurve.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/utilities/FoamRunner.hpp"
#include "packfoam/utilities/PoreMesh.hpp"

#include "CaseFiles.hpp"
#include "SimpleFoamRuns.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace packfoam::utilities {

namespace fs = std::filesystem;

namespace {

/// The latest time folder of a case (the creeping run's last state); IoError without one.
fs::path latestTime(const fs::path& caseDir)
{
    fs::path best;
    double bestTime = 0;
    for (const auto& e : fs::directory_iterator(caseDir)) {
        if (!e.is_directory()) continue;
        const std::string name = e.path().filename().string();
        char* end = nullptr;
        const double t = std::strtod(name.c_str(), &end);
        if (end == name.c_str() || *end != '\0' || t <= 0) continue;
        if (best.empty() || t > bestTime) {
            best = e.path();
            bestTime = t;
        }
    }
    if (best.empty())
        throw IoError(caseDir.string() + " has no time folder after 0: the creeping run left no state to start the "
                      "flow curve from; run foamPermeability -run.");
    return best;
}

/// Removes the time folders before the latest (each point's start), which only take disk space.
void removeEarlierTimes(const fs::path& dir)
{
    const fs::path keep = latestTime(dir);
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        char* end = nullptr;
        const double t = std::strtod(name.c_str(), &end);
        if (e.is_directory() && end != name.c_str() && *end == '\0' && t > 0 && e.path() != keep) fs::remove_all(e.path());
    }
}

/// flowCurve/: the case's system and constant (the mesh as a link), its poreMesh records and
/// the creeping run's last state, so that each point continues from the one before while the
/// case itself keeps the creeping run.
fs::path setUpFlowCurveCase(const fs::path& caseDir)
{
    const fs::path dir = caseDir / "flowCurve";
    fs::remove_all(dir);
    fs::create_directories(dir / "constant");
    fs::copy(caseDir / "system", dir / "system", fs::copy_options::recursive);
    for (const auto& e : fs::directory_iterator(caseDir / "constant")) {
        if (e.path().filename() == "polyMesh") continue;
        fs::copy(e.path(), dir / "constant" / e.path().filename(), fs::copy_options::recursive);
    }
    fs::create_directory_symlink(fs::absolute(caseDir / "constant" / "polyMesh"), dir / "constant" / "polyMesh");
    const fs::path last = latestTime(caseDir);
    fs::copy(last, dir / last.filename(), fs::copy_options::recursive);
    fs::create_directories(dir / "postProcessing" / "poreMesh");
    for (const char* f : {"case.json", "mesh.json"})
        if (fs::is_regular_file(caseDir / "postProcessing" / "poreMesh" / f))
            fs::copy_file(caseDir / "postProcessing" / "poreMesh" / f, dir / "postProcessing" / "poreMesh" / f);
    return dir;
}

/// The case's geometry and settings as far as the drive files need them, from case.json.
struct DriveFiles {
    CaseGeometry g;
    PoreMeshSettings s;
};

DriveFiles driveFiles(const Json& c, const fs::path& caseJson)
{
    DriveFiles d;
    d.s.flowAxis = caseJsonEnum(c, "flowDirection", axisNames, caseJson);
    d.g.drive = caseJsonEnum(c, "drive", driveNames, caseJson);
    d.g.pressureDrop = c.at("pressureDrop");
    d.g.bodyForce = c.at("bodyForce");
    d.g.flowRateEstimate = c.at("flowRateEstimate");
    d.s.flowRateTolerance = c.at("flowRateTolerance");
    d.s.flowRateWindow = c.at("flowRateWindow");
    d.s.maxIterations = c.at("maxIterations");
    return d;
}

/// Writes the drive `scale` times the creeping run's (and the stopping tolerance scaled with the
/// flow rate expected, `flowScale` times the creeping one).
void writeDrive(const fs::path& dir, const DriveFiles& base, double scale, double flowScale)
{
    DriveFiles d = base;
    d.g.pressureDrop *= scale;
    d.g.bodyForce *= scale;
    d.g.flowRateEstimate *= flowScale;
    writeTextFile(dir / "system" / "driveSettings", detail::driveSettings(d.g, d.s));
    if (d.g.drive == Drive::bodyForce) writeTextFile(dir / "constant" / "fvOptions", detail::fvOptions(d.g, d.s));
}

/// What every point of a flow curve is run with: the case (its folder, case.json and the drive
/// the creeping run had) and the stopping rule.
struct FlowCurveRun {
    fs::path dir, caseJson;
    Json c;
    DriveFiles base;
    int ranks = 1, window = 100;
    double tolerance = 1e-6;
    long perPoint = 20000;
    double nu = 1, d = 1, area = 1, kMesh = 1, creepingGradient = 1, creepingVelocity = 1;
};

/// Point i of the flow curve (Re_p `target`), run from the state the one before left; adds its
/// wall time to `wall`.
FlowCurvePoint runFlowCurvePoint(const FlowCurveRun& run, std::size_t i, std::size_t count, double target, double drive, double& wall)
{
    const fs::path& dir = run.dir;
    const double u = target * run.nu / run.d;
    const double scale = drive / run.creepingGradient;
    writeDrive(dir, run.base, scale, u / run.creepingVelocity);
    Json ci = run.c;
    ci["bodyForce"] = run.base.g.bodyForce * scale;
    // The iteration the state was written at: the last point's end, or the creeping run's.
    const long from = i > 0 ? std::lround(readFunctionObjectSeries(dir, "flowRate", "surfaceFieldValue.dat").time.back())
                            : std::lround(std::stod(latestTime(dir).filename().string()));
    const std::string log = "log.simpleFoam.re" + std::to_string(i + 1);
    info("foamPermeability: flow curve point " + std::to_string(i + 1) + " of " + std::to_string(count) +
         ": Re_p " + formatNumber(target, 3) + ", drive " + formatNumber(scale, 4) + " x the creeping run's (" +
         (dir / log).string() + ")");
    wall += detail::runToSteadyFlow(dir, run.ranks, log, run.window, run.tolerance, from + run.perPoint, from);
    const TimeSeries q = readFunctionObjectSeries(dir, "flowRate", "surfaceFieldValue.dat");
    const FlowRateVerdict verdict = judgeFlowRate(q, run.window, run.tolerance);
    FlowCurvePoint p;
    p.targetReynolds = target;
    p.velocity = q.last() / run.area;
    p.gradient = detail::measureDrive(dir, ci, run.caseJson).pressureGradient;
    p.reynolds = p.velocity * run.d / run.nu;
    p.iterations = std::lround(q.time.back()) - from;
    p.converged = verdict.steady && std::isfinite(p.velocity) && p.velocity > 0 && p.gradient > 0;
    if (run.ranks == 1) removeEarlierTimes(dir);
    if (!p.converged)
        warning("flow curve point " + std::to_string(i + 1) + " (Re_p " + formatNumber(target, 3) +
                ") did not converge in " + std::to_string(p.iterations) + " iterations (flow-rate change " +
                formatNumber(verdict.change, 3) + " over " + std::to_string(run.window) +
                "); it is written with converged false, left out of the fit, and the points above it are not run. "
                "See " + (dir / log).string() + ".");
    return p;
}

/// flowCurve.json from the points in mesh units: in SI, a velocity unit nu/L and a gradient unit
/// rho nu^2 / L^3 (kinematic p times rho), with the Forchheimer fit (core/FlowCurve.hpp).
Json flowCurveRecord(const std::vector<FlowCurvePoint>& points, const Json& c, const Json& creeping, double nu)
{
    const Json& curve = c.at("flowCurve");
    const double nuPhys = curve.at("nu"), rho = curve.at("rho"), d = curve.at("diameter");
    const double L = c.at("lengthScale");
    const double velocityUnit = nuPhys / (nu * L);
    const double gradientUnit = rho * velocityUnit * velocityUnit / L;
    std::vector<FlowCurvePoint> si;
    for (const FlowCurvePoint& p : points)
        si.push_back({p.targetReynolds, p.reynolds, p.velocity * velocityUnit, p.gradient * gradientUnit, p.iterations,
                      p.converged});
    FlowCurveBed bed;
    bed.fluid.nu = nuPhys;
    bed.fluid.rho = rho;
    bed.diameter = d * L;
    bed.porosity = c.at("poreSpace").at("porosity");
    if (curve.contains("tubeDiameter")) bed.tubeDiameter = curve.at("tubeDiameter").get<double>() * L;
    bed.creepingPermeability = creeping.at("permeability");
    Json j = flowCurveJson(si, bed);
    if (j.contains("forchheimer")) {
        const Json& f = j["forchheimer"];
        info("foamPermeability: Forchheimer fit: k " + formatNumber(f["permeability"].get<double>(), 5) + " m^2 (creeping run " +
             formatNumber(bed.creepingPermeability, 5) + ", " +
             formatNumber(100 * f["permeabilityDeviation"].get<double>(), 3) + " %), beta " +
             formatNumber(f["beta"].get<double>(), 4) + " 1/m, largest relative residual " +
             formatNumber(f["maxRelativeResidual"].get<double>(), 3));
    } else {
        warning("the flow curve has fewer than two converged points: no Forchheimer fit is written.");
    }
    return j;
}

} // namespace

Json runFlowCurve(const fs::path& caseDir, int ranks, const Json& creeping)
{
    FlowCurveRun run;
    run.caseJson = caseDir / "postProcessing" / "poreMesh" / "case.json";
    run.c = readJson(run.caseJson);
    const Json& c = run.c;
    const Json& curve = c.at("flowCurve");
    const std::vector<double> targets = curve.at("reynolds").get<std::vector<double>>();
    run.d = curve.at("diameter"); // in mesh units
    run.nu = Dictionary::readFile(caseDir / "constant" / "transportProperties").getScalar("nu", Range::positive());
    run.area = c.at("crossSection");
    const double porosity = c.at("poreSpace").at("porosity");
    run.ranks = ranks;
    run.window = c.value("flowRateWindow", 100);
    run.tolerance = c.value("flowRateTolerance", 1e-6);
    run.perPoint = c.value("maxIterations", 20000L);

    // The creeping run: k and the drive every point is scaled from.
    run.kMesh = creeping.at("permeabilityPerLengthScale2");
    run.creepingGradient = creeping.at("pressureGradient");
    std::vector<FlowCurvePoint> points; // mesh units until the record
    run.creepingVelocity = creeping.at("flowRate").get<double>() / run.area;
    points.push_back({0, run.creepingVelocity * run.d / run.nu, run.creepingVelocity, run.creepingGradient,
                      creeping.at("iterations"), creeping.at("converged")});

    run.dir = setUpFlowCurveCase(caseDir);
    run.base = driveFiles(c, run.caseJson);
    if (ranks > 1) {
        writeTextFile(run.dir / "system" / "decomposeParDict", detail::decomposeParDict(ranks, run.base.s.flowAxis, caseJsonEnum(c, "sides", sidesNames, run.caseJson) == Sides::cyclic));
        // The creeping run's last state, the only time folder here (decomposePar alone would
        // take the controlDict's startTime 0, which flowCurve/ does not have).
        runFoam(run.dir, {"decomposePar", {"-force", "-latestTime"}, "", 1});
    }
    const double ergun = ergunInertialCoefficient(porosity, run.d); // until two points fit their own
    double wall = 0;
    for (std::size_t i = 0; i < targets.size(); ++i) {
        const double u = targets[i] * run.nu / run.d;
        const double g = run.nu * u / run.kMesh + nextInertialCoefficient(points, run.nu, ergun) * u * u;
        points.push_back(runFlowCurvePoint(run, i, targets.size(), targets[i], g, wall));
        if (!points.back().converged) break;
    }
    if (ranks > 1) runFoam(run.dir, {"reconstructPar", {"-latestTime"}, "", 1});
    Json j = flowCurveRecord(points, c, creeping, run.nu);
    j["wallTime"] = wall;
    writeJson(run.dir / "postProcessing" / "foamPermeability" / "flowCurve.json", j);
    return j;
}
} // namespace packfoam::utilities
