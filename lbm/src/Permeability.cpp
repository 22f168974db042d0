// lbmPermeability: dictionary keys, voxelisation, forcing for the Stokes regime, result files.
// Darcy permeability k = nu U / F (lattice) times dx^2 (Units); Kozeny-Carman (Carman 1937)
// estimates k only to pick the force.
#include "packfoam/lbm/Permeability.hpp"

#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/core/VtkWriter.hpp"
#include "packfoam/core/Voxeliser.hpp"
#include "packfoam/lbm/D3Q19.hpp"
#include "packfoam/lbm/Units.hpp"

#include <algorithm>
#include <cmath>

namespace packfoam::lbm {

LbmSettings readLbmSettings(const Dictionary& d)
{
    LbmSettings s;
    // packing: word or "string"; the packing CSV relative to the case; default constant/packing.csv.
    if (auto p = d.findWord("packing")) s.packing = *p;
    // resolution: integer >= 4; lattice cells along the longest box edge; default 64.
    s.resolution = static_cast<int>(d.getIntOr("resolution", 64, Range::closed(4, 2048)));
    // flowDirection: x | y | z; the axis of the mean flow; default z (the paper).
    const std::string axis = d.getChoice("flowDirection", {"x", "y", "z"}, "z");
    s.solver.flowAxis = axis[0] - 'x';
    // sides: wall | periodic; the four faces parallel to the flow; default wall (the paper's duct).
    s.wallSides = d.getChoice("sides", {"wall", "periodic"}, "wall") == "wall";
    // drive: bodyForce; periodic along the flow with a uniform force (Guo forcing). `pressure`
    // (inlet/outlet density planes) is not available in this version and is refused.
    const std::string drive = d.getChoice("drive", {"bodyForce", "pressure"}, "bodyForce");
    if (drive == "pressure")
        d.fail("drive", "pressure (inlet/outlet density planes) is not available in this version; use "
                        "drive bodyForce, which gives the same Darcy permeability on a periodic flow axis.");
    // collision: BGK | TRT; default TRT (viscosity-independent permeability with magic 3/16).
    const std::string collision = d.getChoice("collision", {"BGK", "TRT", "MRT"}, "TRT");
    if (collision == "MRT") d.fail("collision", "MRT is not available in this version; use TRT (recommended) or BGK.");
    s.solver.collision = collision == "BGK" ? CollisionModel::Bgk : CollisionModel::Trt;
    // tau: relaxation time, > 0.5; nu = (tau - 1/2)/3 lattice units; default 1 (the paper).
    s.solver.tau = d.getScalarOr("tau", 1.0);
    if (!(s.solver.tau > 0.5) || s.solver.tau > 50)
        d.fail("tau", formatNumber(s.solver.tau) + " is not allowed: the lattice viscosity (tau - 1/2)/3 must be "
                      "positive; use 0.5 < tau <= 50 (1 is the paper's choice, 0.6 to 1.5 converge fastest).");
    if (s.solver.tau < 0.51)
        warning(d.where("tau") + ": tau " + formatNumber(s.solver.tau) +
                " is close to 0.5: the viscosity is tiny and the run needs many steps to converge; tau 0.6 to 1.5 is faster.");
    // magic: TRT's Lambda, > 0; default 3/16 = 0.1875 (walls midway, k independent of tau).
    s.solver.magic = d.getScalarOr("magic", 3.0 / 16.0, Range::positive());
    // precision: float | double; default double. Float stores f - w_i and keeps ~7 digits.
    s.solver.precision = d.getChoice("precision", {"float", "double"}, "double") == "float" ? Precision::Float
                                                                                            : Precision::Double;
    // tolerance: relative change of k over checkInterval steps that counts as converged; (0, 1); default 1e-6.
    s.solver.tolerance = d.getScalarOr("tolerance", 1e-6, Range::open(0, 1));
    // maxSteps: integer >= 2; the run stops unconverged after this many steps; default 200000.
    s.solver.maxSteps = d.getIntOr("maxSteps", 200000, Range::closed(2, 1e12));
    // checkInterval: even integer >= 2; steps between convergence checks and progress; default 100.
    s.solver.checkInterval = d.getIntOr("checkInterval", 100, Range::closed(2, 1e9));
    // paperCriterion: bool; also require the paper's sum |u_flow| change < 1e-4 over 50 steps; default false.
    s.solver.paperCriterion = d.getBoolOr("paperCriterion", false);
    // reynolds: target pore Reynolds number <u_pore> d32 / nu that sets the force; (0, 0.1]; default 0.01.
    s.reynolds = d.getScalarOr("reynolds", 0.01, Range{0, 0.1, true, false});
    // latticeForce: optional lattice body force density; overrides reynolds (for experts).
    s.latticeForce = d.findScalar("latticeForce", Range{0, 1e-2, true, false});
    // writeFields: bool; write velocity, pressure and solid as .vti; default true.
    s.writeFields = d.getBoolOr("writeFields", true);
    d.warnUnused({"packing", "resolution", "flowDirection", "sides", "drive", "collision", "tau", "magic", "precision",
                  "tolerance", "maxSteps", "checkInterval", "paperCriterion", "reynolds", "latticeForce", "writeFields"});
    return s;
}

namespace {

/// Sauter mean diameter d32 = sum d^3 / sum d^2 [m]; 0 without spheres.
double sauterDiameter(const Packing& packing)
{
    double s3 = 0, s2 = 0;
    for (const auto& sp : packing.spheres) {
        s3 += std::pow(2 * sp.radius, 3);
        s2 += std::pow(2 * sp.radius, 2);
    }
    return s2 > 0 ? s3 / s2 : 0;
}

} // namespace

PermeabilityResult computePermeability(const Packing& packing, const LbmSettings& settings)
{
    PermeabilityResult r;
    const VoxelGrid grid = voxelise(packing, settings.resolution);
    r.physDx = grid.spacing;
    r.cells = grid.cells;
    const Units units = Units::fromTau(grid.spacing, settings.solver.tau);
    if (!packing.spheres.empty()) {
        const double across = 2 * units.latticeLength(packing.minRadius());
        if (across < 3)
            warning("the smallest sphere is " + formatNumber(across, 3) + " cells across at resolution " +
                    std::to_string(settings.resolution) + "; use a resolution that gives it at least 3 (better 10) cells.");
    }
    const int flow = settings.solver.flowAxis;
    std::array<bool, 3> periodic{};
    for (int a = 0; a < 3; ++a) periodic[a] = a == flow ? true : !settings.wallSides;
    if (!packing.box.periodic[flow])
        warning(std::string("the packing is not periodic along ") + char('x' + flow) +
                "; the body-force drive joins its two end faces as if it were.");
    const LatticeGeometry geometry = LatticeGeometry::fromVoxels(grid, periodic);
    r.porosity = geometry.porosity();
    if (auto why = findPercolationFailure(geometry, flow)) {
        r.percolating = false;
        r.note = "the pore space does not percolate along " + std::string(1, char('x' + flow)) + ": " + *why;
        r.permeability = 0;
        return r;
    }
    SolverSettings solver = settings.solver;
    const double nu = units.latticeNu;
    double d = units.latticeLength(sauterDiameter(packing));
    if (d <= 0) d = *std::min_element(grid.cells.begin(), grid.cells.end());
    if (settings.latticeForce) {
        solver.force = *settings.latticeForce;
    } else {
        // Pick F so that <u_pore> d / nu = reynolds, with k estimated by Kozeny-Carman.
        const double eps = std::clamp(r.porosity, 0.05, 0.999);
        const double kEstimate = eps * eps * eps * d * d / (180 * (1 - eps) * (1 - eps));
        const double poreVelocity = std::min(settings.reynolds * nu / d, 1e-3);
        solver.force = poreVelocity * eps * nu / kEstimate;
    }
    solver.keepFields = settings.writeFields;
    r.lattice = solveLatticePermeability(geometry, solver);
    r.permeability = units.physPermeability(r.lattice.latticePermeability);
    r.reynolds = r.lattice.superficialVelocity / r.porosity * d / nu;
    return r;
}

Json permeabilityJson(const PermeabilityResult& r, const LbmSettings& s)
{
    Json j;
    j["method"] = "lbm";
    j["permeability"] = r.permeability;
    j["porosity"] = r.porosity;
    j["converged"] = r.percolating ? r.lattice.converged : true;
    j["percolating"] = r.percolating;
    if (!r.note.empty()) j["note"] = r.note;
    j["wallTime"] = r.lattice.wallTime;
    j["mlups"] = r.lattice.mlups;
    j["steps"] = r.lattice.steps;
    j["resolution"] = s.resolution;
    j["cells"] = {r.cells[0], r.cells[1], r.cells[2]};
    j["physDx"] = r.physDx;
    j["tau"] = s.solver.tau;
    j["collision"] = toString(s.solver.collision);
    if (s.solver.collision == CollisionModel::Trt) j["magic"] = s.solver.magic;
    j["precision"] = toString(s.solver.precision);
    j["drive"] = "bodyForce";
    j["sides"] = s.wallSides ? "wall" : "periodic";
    j["flowDirection"] = std::string(1, char('x' + s.solver.flowAxis));
    j["tortuosity"] = r.lattice.tortuosity;
    j["Re"] = r.reynolds;
    j["Mach"] = r.lattice.mach;
    j["latticePermeability"] = r.lattice.latticePermeability;
    j["relativeChange"] = r.lattice.relativeChange;
    j["tolerance"] = s.solver.tolerance;
    j["fluidNodes"] = r.lattice.fluidNodes;
    j["bytesPerNode"] = r.lattice.bytesPerNode;
    return j;
}

namespace {

void writeFields(const std::filesystem::path& file, const Packing& packing, const LbmSettings& s,
                 const PermeabilityResult& r)
{
    const VoxelGrid grid = voxelise(packing, s.resolution);
    const std::size_t cells = grid.cellCount();
    std::vector<float> velocity(3 * cells, 0.0f), pressure(cells, 0.0f);
    const double U = r.lattice.superficialVelocity != 0 ? r.lattice.superficialVelocity : 1.0;
    std::size_t node = 0;
    for (std::size_t c = 0; c < cells; ++c) {
        if (grid.solid[c]) continue;
        for (int a = 0; a < 3; ++a) velocity[3 * c + a] = static_cast<float>(r.lattice.velocity[3 * node + a] / U);
        pressure[c] = static_cast<float>(D3Q19::cs2 * (r.lattice.density[node] - 1.0));
        ++node;
    }
    std::vector<VtkArray> arrays;
    arrays.push_back({"velocityOverDarcyVelocity", 3, std::move(velocity)});
    arrays.push_back({"latticePressure", 1, std::move(pressure)});
    arrays.push_back({"solid", 1, grid.solid});
    writeVti(file, grid.cells, {grid.spacing, grid.spacing, grid.spacing}, {0, 0, 0}, arrays);
}

} // namespace

void runLbmPermeability(const CaseOptions& options)
{
    const std::filesystem::path dictPath = options.dictPath("lbmDict");
    const Dictionary dict = Dictionary::readFile(dictPath);
    const LbmSettings settings = readLbmSettings(dict);
    const std::filesystem::path packingPath =
        settings.packing.is_absolute() ? settings.packing : options.caseDir / settings.packing;
    const Packing packing = readPackingCsv(packingPath);
    info("lbmPermeability: " + std::to_string(packing.spheres.size()) + " spheres, resolution " +
         std::to_string(settings.resolution) + ", " + toString(settings.solver.collision) + " tau " +
         formatNumber(settings.solver.tau) + ", " + toString(settings.solver.precision));
    const PermeabilityResult result = computePermeability(packing, settings);
    const std::filesystem::path out = options.caseDir / "postProcessing" / "lbmPermeability";
    if (!result.percolating) warning(result.note + "; permeability 0 is written.");
    else if (!result.lattice.converged)
        warning("not converged after " + std::to_string(result.lattice.steps) + " steps (relative change " +
                formatNumber(result.lattice.relativeChange, 3) + "); raise maxSteps or tolerance.");
    if (result.percolating && settings.writeFields) writeFields(out / "fields.vti", packing, settings, result);
    writeJson(out / "permeability.json", permeabilityJson(result, settings));
    info("permeability " + formatNumber(result.permeability, 5) + " m^2, porosity " + formatNumber(result.porosity, 4) +
         ", Re " + formatNumber(result.reynolds, 3) + ", Mach " + formatNumber(result.lattice.mach, 3) + ", " +
         formatNumber(result.lattice.mlups, 4) + " MLUPS, " + formatNumber(result.lattice.wallTime, 3) + " s");
}

} // namespace packfoam::lbm
