// Permeability run: Darcy's law k = nu U / F with U the superficial velocity (Guo-corrected
// momentum over all cells) and F the body force, or for the density planes (anti-bounce-back,
// Ginzburg et al. 2008) at the outer ends of buffers the gradient c_s^2 drho / L between
// the sample's own faces (as foamPermeability's packing planes); convergence on the relative
// change of k, stability checks and stop requests at every check.
#include "packfoam/lbm/Solver.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/lbm/Kernel.hpp"

#include "Communicator.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>
#include <sstream>

namespace packfoam::lbm {

void checkSolverSettings(const SolverSettings& s)
{
    if (!(s.tau > 0.5))
        throw InputError("tau " + formatNumber(s.tau) +
                         " is not allowed: the viscosity (tau - 1/2)/3 must be positive; use tau > 0.5 (1 is a good choice).");
    withCollision(s.collision, [&](auto policy) {
        using Policy = decltype(policy);
        for (const auto& c : Policy::coefficients)
            if (const double v = s.collisionCoeffs.of<Policy>().*c.member; !c.allowed.contains(v))
                throw InputError(collisionCoeffsKey(Policy::name) + "." + std::string(c.key) + " " + coefficientRefusal(c, v));
        return true;
    });
    if (!(s.tolerance > 0)) throw InputError("tolerance " + formatNumber(s.tolerance) + " is not allowed; use a value > 0 such as 1e-6.");
    if (s.maxSteps < 2) throw InputError("maxSteps " + std::to_string(s.maxSteps) + " is not allowed; use at least 2.");
    if (s.checkInterval < 2) throw InputError("checkInterval " + std::to_string(s.checkInterval) + " is not allowed; use at least 2.");
    if (s.buffer < 0 || s.buffer > maxBufferCells)
        throw InputError("buffer " + std::to_string(s.buffer) + " cells is not allowed; use 0 (density planes on the "
                         "sample's faces) to " + std::to_string(maxBufferCells) + ".");
    if (s.buffer > 0 && s.drive != Drive::Pressure)
        throw InputError("buffer " + std::to_string(s.buffer) + " is not allowed with the body-force drive, which is "
                         "periodic along the flow and has no inlet or outlet; use buffer 0, or drive pressure.");
    if (s.flowAxis < 0 || s.flowAxis > 2) throw InputError("flow axis " + std::to_string(s.flowAxis) + " is not 0, 1 or 2.");
    if (!(s.force > 0) || !std::isfinite(s.force))
        throw InputError("body force " + formatNumber(s.force) + " is not allowed; it must be a positive lattice force density.");
}

namespace {

std::unique_ptr<Kernel> makeKernel(const LatticeGeometry& g, const std::unique_ptr<SparseLattice>& lattice,
                                   const SolverSettings& s, const CollisionSettings& collision)
{
    if (s.kernel == KernelChoice::Reference) return makeReferenceKernel(g, s.collision, collision);
    if (s.precision == Precision::Float) return makeAaKernel<float>(*lattice, s.collision, collision);
    return makeAaKernel<double>(*lattice, s.collision, collision);
}

/// The geometry with `buffer` layers added before and after it along `axis` (the side walls, or
/// the sides' periodicity, continue through them). A geometry periodic along `axis` continues
/// into them: out layer m holds the sample's layer (m - buffer) mod L, solid and wall cuts alike,
/// so the sample's faces see the periodic medium on both sides. Otherwise they are empty fluid
/// and the cuts of links that now reach them are never consulted. Cells keep their order.
LatticeGeometry withBuffers(const LatticeGeometry& g, int axis, int buffer)
{
    LatticeGeometry out = g;
    out.cells[axis] += 2 * buffer;
    if (out.window) out.window->wholeCells[static_cast<std::size_t>(axis)] += 2 * buffer; // a window is cut normal to the flow
    out.solid.assign(out.cellCount(), 0);
    const int length = g.cells[axis];
    const auto at = [&](std::array<int, 3> p, int layer) {
        p[axis] = layer;
        return out.index(p[0], p[1], p[2]);
    };
    if (!g.periodic[axis]) {
        for (std::size_t c = 0; c < g.cellCount(); ++c) {
            const auto p = g.coordinates(c);
            out.solid[at(p, p[axis] + buffer)] = g.solid[c];
        }
        for (WallCut& cut : out.wallCuts) {
            const auto p = g.coordinates(cut.cell);
            cut.cell = at(p, p[axis] + buffer);
        }
        return out;
    }
    // Every out layer whose wrapped source is the sample's layer k: k + buffer + j L.
    const auto copies = [&](std::array<int, 3> p, auto&& each) {
        for (int m = (p[axis] + buffer) % length; m < out.cells[axis]; m += length)
            each(at(p, m));
    };
    for (std::size_t c = 0; c < g.cellCount(); ++c)
        copies(g.coordinates(c), [&](std::size_t o) { out.solid[o] = g.solid[c]; });
    out.wallCuts.clear();
    for (const WallCut& cut : g.wallCuts)
        copies(g.coordinates(cut.cell), [&](std::size_t o) { out.wallCuts.push_back({o, cut.q, cut.delta}); });
    std::sort(out.wallCuts.begin(), out.wallCuts.end(),
              [](const WallCut& a, const WallCut& b) { return a.cell < b.cell || (a.cell == b.cell && a.q < b.q); });
    return out;
}

/// The sample between the buffers: fluid-averaged density of each node layer normal to the
/// flow, from Kernel::fields, interpolated linearly (layer m centred at m + 1/2) to the planes at
/// the sample's faces, and the superficial velocity and tortuosity over the sample's nodes.
class SampleProbe {
public:
    /// `nodes`: the cells of the kernel's nodes (a rank's own in a parallel run), nullptr for
    /// every fluid cell of `g`; the sums over the layers are taken over all ranks.
    SampleProbe(const LatticeGeometry& g, int axis, int buffer, int sampleLength, std::size_t sampleCells,
                const std::vector<std::int32_t>* nodes)
        : axis_(axis), sampleCells_(static_cast<double>(sampleCells))
    {
        const int length = g.cells[axis];
        count_.assign(static_cast<std::size_t>(length), 0.0);
        const auto add = [&](std::size_t c) {
            const int layer = g.coordinates(c)[axis];
            layerOfNode_.push_back(layer);
            inSample_.push_back(layer >= buffer && layer < buffer + sampleLength);
            count_[static_cast<std::size_t>(layer)] += 1;
        };
        if (nodes)
            for (const std::int32_t c : *nodes) add(static_cast<std::size_t>(c));
        else
            for (std::size_t c = 0; c < g.cellCount(); ++c) // fluid nodes in cell order, as Kernel::fields
                if (!g.solid[c]) add(c);
        comm::sum(count_.data(), count_.size());
        position_ = {double(buffer), double(buffer + sampleLength)};
        for (int p = 0; p < 2; ++p) {
            // The layer below the plane and the weight of the one above (1/2: a face between two layers).
            const double s = position_[p] - 0.5;
            below_[p] = static_cast<int>(std::floor(s));
            above_[p] = s - below_[p];
        }
    }
    /// Lattice pressure gradient -c_s^2 (rho_2 - rho_1) / L between the sample's faces.
    double gradient(const std::vector<double>& density) const
    {
        // Sums of rho - 1, not of rho: the drop between the planes is a small difference of
        // densities near 1, and summed as deviations it keeps its digits whatever the order of
        // the sums (a parallel run splits each layer's sum among the ranks).
        std::vector<double> sum(count_.size(), 0.0);
        for (std::size_t n = 0; n < layerOfNode_.size(); ++n) sum[static_cast<std::size_t>(layerOfNode_[n])] += density[n] - 1.0;
        comm::sum(sum.data(), sum.size());
        std::array<double, 2> deviation{};
        for (int p = 0; p < 2; ++p) {
            const auto lo = static_cast<std::size_t>(below_[p]);
            // Every layer holds fluid: the buffers are empty, and the sample percolates.
            deviation[p] = (1 - above_[p]) * sum[lo] / count_[lo] + above_[p] * sum[lo + 1] / count_[lo + 1];
        }
        return D3Q19::cs2 * (deviation[0] - deviation[1]) / (position_[1] - position_[0]);
    }
    /// The momentum summed over the sample's nodes / the sample's cells (the superficial
    /// velocity, each component), and the sample's tortuosity <|u|> / <u_flow>.
    struct SampleVelocity {
        std::array<double, 3> superficial{0, 0, 0};
        double tortuosity = 1;
    };
    SampleVelocity velocity(const std::vector<double>& velocity, const std::vector<double>& density) const
    {
        std::array<double, 3> momentum{0, 0, 0};
        double speed = 0;
        for (std::size_t n = 0; n < inSample_.size(); ++n) {
            if (!inSample_[n]) continue;
            const double* u = &velocity[3 * n];
            for (int a = 0; a < 3; ++a) momentum[a] += density[n] * u[a];
            speed += std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        }
        std::array<double, 4> total{momentum[0], momentum[1], momentum[2], speed};
        comm::sum(total.data(), total.size());
        momentum = {total[0], total[1], total[2]};
        speed = total[3];
        SampleVelocity out;
        for (int a = 0; a < 3; ++a) out.superficial[a] = momentum[a] / sampleCells_;
        if (momentum[axis_] != 0) out.tortuosity = speed / std::abs(momentum[axis_]);
        return out;
    }
    /// Keeps the sample's nodes of a field with `per` values per node.
    template <class T>
    void keepSample(std::vector<T>& field, int per) const
    {
        std::size_t kept = 0;
        for (std::size_t n = 0; n < inSample_.size(); ++n)
            if (inSample_[n])
                for (int v = 0; v < per; ++v) field[kept++] = field[per * n + static_cast<std::size_t>(v)];
        field.resize(kept);
    }

private:
    int axis_;
    double sampleCells_;
    std::vector<int> layerOfNode_;
    std::vector<bool> inSample_;
    std::vector<double> count_;
    std::array<double, 2> position_{};
    std::array<int, 2> below_{};
    std::array<double, 2> above_{};
};

} // namespace

namespace {

using Clock = std::chrono::steady_clock;

/// The moments of every rank's nodes.
FlowMoments allRanks(FlowMoments m)
{
    if (!comm::distributed()) return m;
    std::array<double, 4> sums{m.momentum[0], m.momentum[1], m.momentum[2], m.sumSpeed};
    comm::sum(sums.data(), sums.size());
    m.momentum = {sums[0], sums[1], sums[2]};
    m.sumSpeed = sums[3];
    m.finite = !comm::any(!m.finite || !std::isfinite(m.maxSpeed));
    m.maxSpeed = comm::max(std::isfinite(m.maxSpeed) ? m.maxSpeed : 0.0);
    return m;
}

/// The layers of the sample (`input`) whose fields this rank keeps: all of them on one rank; in
/// a parallel run its window's own layers (cut normal to the flow, so no buffer among them).
FieldLayers keptLayers(const LatticeGeometry& geometry, const LatticeGeometry& input)
{
    if (!geometry.window) return {2, 0, input.cells[2]};
    const LatticeWindow& w = *geometry.window;
    const int first = w.firstLayer + w.own[0];
    return {w.axis, first, first + w.own[1] - w.own[0]};
}

/// The lattice a run steps: `input` with the pressure drive's buffers added before and after it
/// (the sample's own layers where it is periodic along the flow, else empty) and its density
/// planes on the outer faces; `drho` between the planes (0 for the body force).
LatticeGeometry drivenGeometry(const LatticeGeometry& input, const SolverSettings& s, double& drho)
{
    const bool pressure = s.drive == Drive::Pressure;
    const bool buffered = pressure && s.buffer > 0;
    const bool periodicBuffers = buffered && input.periodic[s.flowAxis];
    LatticeGeometry geometry = buffered ? withBuffers(input, s.flowAxis, s.buffer) : input;
    const double length = geometry.cells[s.flowAxis];
    drho = 0;
    if (pressure) {
        // Density planes on the outer faces, split evenly about rho = 1, so that the sample sees
        // about the gradient `force`: c_s^2 drho / L_sample = force where empty buffers take
        // little of the drop, c_s^2 drho / L_total = force where the buffers continue the sample.
        drho = s.force * (periodicBuffers ? length : input.cells[s.flowAxis]) / D3Q19::cs2;
        geometry.periodic[s.flowAxis] = false;
        geometry.pressurePlanes = PressurePlanes{s.flowAxis, 0.5 * drho, -0.5 * drho};
    }
    return geometry;
}

/// The density deviation (rho - 1) of each node a pressure-driven run starts from, at rest: the
/// steady flow's Darcy-level profile between the planes (1 + drho/2 and 1 - drho/2). Empty
/// buffers, far more permeable than the sample, carry almost none of the drop: the density is the
/// plane's in them and linear across the sample. Buffers that continue a periodic sample, or
/// none, share it linearly over the whole length. From uniform density instead, each plane would
/// send a pressure step into the lattice that rings between them for hundreds of steps.
std::vector<double> restingDensity(const LatticeGeometry& geometry, const LatticeGeometry& input, const SolverSettings& s,
                                   const SparseLattice* lattice, std::size_t nodes, double drho)
{
    const int axis = s.flowAxis;
    const bool emptyBuffers = s.buffer > 0 && !input.periodic[axis]; // as drivenGeometry's drho
    const double from = emptyBuffers ? s.buffer : 0;
    const double to = emptyBuffers ? s.buffer + input.cells[axis] : geometry.cells[axis];
    std::vector<double> deviation;
    deviation.reserve(nodes);
    const auto add = [&](std::size_t cell) { // the kernel's node order, as SampleProbe's
        const double x = geometry.coordinates(cell)[axis] + 0.5;
        deviation.push_back(drho * (0.5 - std::clamp((x - from) / (to - from), 0.0, 1.0)));
    };
    if (lattice)
        for (std::size_t i = 0; i < nodes; ++i) add(static_cast<std::size_t>(lattice->cellOfNode()[i]));
    else
        for (std::size_t c = 0; c < geometry.cellCount(); ++c)
            if (!geometry.solid[c]) add(c);
    return deviation;
}

/// What one check measures on the stepped lattice.
struct Measure {
    const SolverSettings& s;
    double drho;                        ///< between the density planes (pressure drive)
    double length;                      ///< the lattice's length along the flow, buffers included
    double cells;                       ///< the lattice's cells
    double nu;
    const std::optional<SampleProbe>& sample; ///< the sample between buffers, if any
};

/// Darcy's law at one check: out's Mach number, superficial velocity, pressure gradient,
/// tortuosity and k (whole lattice, then the sample's own with buffers). Throws NumericalError,
/// and nothing is written, on NaN or Inf or above the Mach limit.
void measure(Kernel& kernel, const FlowMoments& m, const Measure& w, std::vector<double>& velocity,
             std::vector<double>& density, LatticeSolution& out)
{
    const SolverSettings& s = w.s;
    out.mach = m.maxSpeed / std::sqrt(D3Q19::cs2);
    if (!m.finite)
        throw NumericalError("the lattice Boltzmann run diverged (NaN or Inf) at step " + std::to_string(out.steps) +
                             "; nothing was written. Raise tau towards 1 or lower the forcing.");
    if (out.mach > s.maxMach)
        throw NumericalError("Mach number " + formatNumber(out.mach, 3) + " at step " + std::to_string(out.steps) +
                             " exceeds " + formatNumber(s.maxMach, 3) +
                             ": the flow left the Stokes regime; nothing was written. Lower the body force.");
    for (int a = 0; a < 3; ++a) out.superficialVelocityVector[a] = m.momentum[a] / w.cells;
    out.superficialVelocity = out.superficialVelocityVector[s.flowAxis];
    out.pressureGradient = s.drive == Drive::Pressure ? D3Q19::cs2 * w.drho / w.length : s.force;
    out.wholeDomainPermeability = w.nu * out.superficialVelocity / out.pressureGradient;
    out.tortuosity = m.momentum[s.flowAxis] != 0 ? m.sumSpeed / std::abs(m.momentum[s.flowAxis]) : 1;
    if (w.sample) {
        // The sample's own flux and the pressures on its faces; the buffers left out.
        kernel.fields(velocity, density);
        out.pressureGradient = w.sample->gradient(density);
        const auto sampled = w.sample->velocity(velocity, density);
        out.superficialVelocityVector = sampled.superficial;
        out.superficialVelocity = sampled.superficial[s.flowAxis];
        out.tortuosity = sampled.tortuosity;
    }
    out.latticePermeability = w.nu * out.superficialVelocity / out.pressureGradient;
}

/// The progress line of a check: k, its relative change, the speed and the time left: under the
/// extrapolated rule from its rate (the estimated error shrinking by `rate` a check towards the
/// tolerance), under the change rule from the geometric decay of the change, else from maxSteps.
void reportProgress(const LatticeSolution& out, const SolverSettings& s, const StopCheck& check, long firstStep,
                    double stepSeconds, double previousChange, bool converged, long interval)
{
    const double mlups = static_cast<double>(out.fluidNodes) * (out.steps - firstStep) / stepSeconds * 1e-6;
    std::ostringstream line;
    line << "step " << out.steps << ", k = " << formatNumber(out.latticePermeability, 6)
         << " cells^2, relative change "
         << (std::isfinite(out.relativeChange) ? formatNumber(out.relativeChange, 3) : std::string("-"));
    if (s.stopping == StoppingRule::Extrapolated)
        line << ", estimated error " << (std::isfinite(check.estimatedError) ? formatNumber(check.estimatedError, 3) : std::string("-"));
    line << ", " << formatNumber(mlups, 4) << " MLUPS";
    double stepsLeft = static_cast<double>(s.maxSteps - out.steps);
    const bool extrapolated = s.stopping == StoppingRule::Extrapolated;
    const double ratio = extrapolated ? check.rate : out.relativeChange / previousChange;
    const double measure = extrapolated ? check.estimatedError : out.relativeChange;
    if (ratio > 0 && ratio < 1 && measure > s.tolerance)
        stepsLeft = std::min(stepsLeft, std::ceil(std::log(s.tolerance / measure) / std::log(ratio)) *
                                            static_cast<double>(interval));
    if (converged) stepsLeft = 0;
    line << ", about " << formatNumber(stepsLeft * stepSeconds / (out.steps - firstStep), 3) << " s left";
    info(line.str());
}

/// The sample between the buffers of a buffered pressure drive (a rank's own nodes on a
/// parallel run), and the planes and buffers the solution records.
void setUpSample(const LatticeGeometry& geometry, const LatticeGeometry& input, const SolverSettings& s,
                 const SparseLattice* lattice, double length, std::optional<SampleProbe>& sample, LatticeSolution& out)
{
    const bool pressure = s.drive == Drive::Pressure;
    if (pressure && s.buffer > 0) {
        const bool distributed = comm::distributed();
        std::vector<std::int32_t> own;
        if (distributed) own.assign(lattice->cellOfNode().begin(), lattice->cellOfNode().begin() + static_cast<std::ptrdiff_t>(lattice->nodeCount()));
        sample.emplace(geometry, s.flowAxis, s.buffer, input.cells[s.flowAxis], input.wholeCellCount(), distributed ? &own : nullptr);
        out.planes = {0, double(input.cells[s.flowAxis])};
        out.bufferCells = s.buffer;
        out.periodicBuffers = input.periodic[s.flowAxis];
    } else if (pressure) {
        out.planes = {0, length};
    }
}

/// Steps the kernel `interval` steps at a time from out.steps until `monitor` (fed k at each
/// check; a restart's k already in it) says k has converged, maxSteps, or a stop request (then
/// out.restart holds the state, every rank at the same check); returns the seconds spent stepping.
double stepToSteadyState(Kernel& kernel, const Measure& measuring, long interval, ConvergenceMonitor& monitor,
                         Clock::time_point start, LatticeSolution& out)
{
    const SolverSettings& s = measuring.s;
    std::vector<double> velocity, density;
    double sumPrev = std::nan(""), previousChange = std::nan("");
    const long firstStep = out.steps;
    double stepSeconds = 0;
    auto lastReport = start;
    while (out.steps < s.maxSteps) {
        const auto t0 = Clock::now();
        kernel.advance(interval);
        stepSeconds += std::chrono::duration<double>(Clock::now() - t0).count();
        out.steps += interval;
        const FlowMoments m = allRanks(kernel.moments());
        measure(kernel, m, measuring, velocity, density, out);
        const StopCheck check = monitor.add(out.latticePermeability);
        out.relativeChange = check.relativeChange;
        out.estimatedError = check.estimatedError;
        bool converged = check.converged;
        if (s.paperCriterion) {
            const double sum = std::abs(m.momentum[s.flowAxis]);
            converged = converged && std::abs(sum - sumPrev) / sum < 1e-4;
            sumPrev = sum;
        }
        if (s.onCheck) s.onCheck(out.steps, out.relativeChange, out.latticePermeability);
        const auto now = Clock::now();
        if (s.progress && (converged || std::chrono::duration<double>(now - lastReport).count() > 2.0)) {
            lastReport = now;
            reportProgress(out, s, check, firstStep, stepSeconds, previousChange, converged, interval);
        }
        previousChange = out.relativeChange;
        if (converged) {
            out.converged = true;
            break;
        }
        if (comm::any(s.stopRequested && s.stopRequested())) { // every rank stops at the same check
            out.interrupted = true;
            out.restart = RestartState{kernel.state(), out.steps, out.latticePermeability};
            break;
        }
    }
    return stepSeconds;
}

} // namespace

LatticeSolution solveLatticePermeability(const LatticeGeometry& input, const SolverSettings& s)
{
    checkSolverSettings(s);
    const bool pressure = s.drive == Drive::Pressure;
    if (!pressure && !input.periodic[s.flowAxis])
        throw InputError("the body-force drive needs a periodic flow axis " + std::string(1, char('x' + s.flowAxis)) +
                         "; use drive pressure for an open inlet and outlet.");
    double drho = 0;
    const LatticeGeometry geometry = drivenGeometry(input, s, drho);
    const double length = geometry.cells[s.flowAxis];
    const auto start = Clock::now();

    CollisionSettings collision{s.tau, {0, 0, 0}, s.collisionCoeffs};
    if (!pressure) collision.force[s.flowAxis] = s.force;
    const double nu = (s.tau - 0.5) / 3.0;
    std::unique_ptr<SparseLattice> lattice;
    const bool distributed = comm::distributed();
    if (distributed && s.kernel == KernelChoice::Reference)
        throw InputError("kernel reference runs on one rank only; run it without mpirun and -parallel, or use the AA kernel.");
    // Each rank steps its slab; the nodes one link beyond it are ghosts (Lattice.hpp).
    if (distributed || s.kernel == KernelChoice::Aa) lattice = std::make_unique<SparseLattice>(rankLattice(geometry));
    auto kernel = makeKernel(geometry, lattice, s, collision);

    LatticeSolution out;
    out.latticeNu = nu;
    out.fluidNodes = comm::sum(std::uint64_t{kernel->nodeCount()});
    out.rankNodes = kernel->nodeCount();
    out.bytesPerNode = kernel->bytesPerNode();
    const long interval = s.paperCriterion ? 50 : s.checkInterval + s.checkInterval % 2;
    // Changes below a precision's rounding of k stop either rule (float keeps ~7 digits).
    const double noiseFloor = std::min(s.tolerance, s.precision == Precision::Float ? 1e-6 : 1e-13);
    ConvergenceMonitor monitor(s.stopping, s.tolerance, noiseFloor);
    if (pressure && !s.restart) kernel->setAtRest(restingDensity(geometry, input, s, lattice.get(), kernel->nodeCount(), drho));
    if (s.restart) {
        kernel->setState(s.restart->state);
        out.steps = s.restart->steps;
        monitor.add(s.restart->latticePermeability);
    }
    std::optional<SampleProbe> sample;
    setUpSample(geometry, input, s, lattice.get(), length, sample, out);
    const Measure measuring{s, drho, length, static_cast<double>(geometry.wholeCellCount()), nu, sample};
    const long firstStep = out.steps;
    const double stepSeconds = stepToSteadyState(*kernel, measuring, interval, monitor, start, out);
    if (s.keepState && !out.restart) out.restart = RestartState{kernel->state(), out.steps, out.latticePermeability};
    out.wallTime = std::chrono::duration<double>(Clock::now() - start).count();
    out.stepSeconds = stepSeconds;
    out.exchangeSeconds = kernel->exchangeSeconds();
    out.mlups = stepSeconds > 0 ? static_cast<double>(out.fluidNodes) * (out.steps - firstStep) / stepSeconds * 1e-6 : 0;
    if (s.keepFields) { // each rank its own nodes, in cell order (ResultFiles.cpp writes them as a piece)
        kernel->fields(out.velocity, out.density);
        if (sample) {
            sample->keepSample(out.velocity, 3);
            sample->keepSample(out.density, 1);
        }
        out.fieldLayers = keptLayers(geometry, input);
    }
    return out;
}
} // namespace packfoam::lbm
