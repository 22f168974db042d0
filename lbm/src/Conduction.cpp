// The conduction solve of Conduction.hpp. Cell-centred finite volumes on the voxels: the current
// through the face of two fluid cells is phi_a - phi_b (unit conductance, sigma_fluid = 1), a face
// on the solid or a side wall carries none, a face on a Dirichlet plane has conductance 2 (the
// plane half a cell away). Writing phi = -x + psi turns the jump (or the planes' drop) into a
// right-hand side and leaves a symmetric positive semi-definite system for psi (constant null
// space of each connected pore where the flow axis is periodic; the right-hand side sums to zero
// over each, so it lies in the range and conjugate gradients from psi = 0 converge), solved with
// Eigen's ConjugateGradient on a matrix-free operator (Eigen's "matrix-free solvers" pattern) and
// a Jacobi preconditioner.
#include "packfoam/lbm/Conduction.hpp"

#include "packfoam/core/Error.hpp"

#include <Eigen/Core>
#include <Eigen/IterativeLinearSolvers>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace packfoam::lbm {
namespace {

/// The six face neighbours of every fluid cell, slot 2a + 0 towards -a and 2a + 1 towards +a.
constexpr std::int32_t closedFace = -1; ///< solid or a side wall: no current
constexpr std::int32_t planeFace = -2;  ///< a Dirichlet plane on the flow axis, half a cell away
/// Below this many fluid cells the loops run on one thread (a team's start costs more).
constexpr Eigen::Index parallelNodes = 65536;

class ConductionOperator;

} // namespace
} // namespace packfoam::lbm

namespace Eigen::internal {
template <>
struct traits<packfoam::lbm::ConductionOperator> : public traits<Eigen::SparseMatrix<double>> {};
} // namespace Eigen::internal

namespace packfoam::lbm {
namespace {

/// The finite-volume Laplacian of the pore space, (A psi)_c = sum over open faces g_f (psi_c -
/// psi_n), psi_n = 0 on a plane; a cell without an open face (isolated) is the identity row.
class ConductionOperator : public Eigen::EigenBase<ConductionOperator> {
public:
    using Scalar = double;
    using RealScalar = double;
    using StorageIndex = int;
    enum { ColsAtCompileTime = Eigen::Dynamic, MaxColsAtCompileTime = Eigen::Dynamic, IsRowMajor = false };

    explicit ConductionOperator(const std::vector<std::int32_t>& neighbours)
        : neighbours_(neighbours), nodes_(static_cast<Eigen::Index>(neighbours.size() / 6))
    {
    }

    Eigen::Index rows() const { return nodes_; }
    Eigen::Index cols() const { return nodes_; }

    template <typename Rhs>
    Eigen::Product<ConductionOperator, Rhs, Eigen::AliasFreeProduct> operator*(const Eigen::MatrixBase<Rhs>& x) const
    {
        return Eigen::Product<ConductionOperator, Rhs, Eigen::AliasFreeProduct>(*this, x.derived());
    }

    /// The diagonal's weight of node n: open fluid faces (not to itself) + 2 per plane face.
    double diagonal(Eigen::Index n) const
    {
        double d = 0;
        for (int s = 0; s < 6; ++s) {
            const std::int32_t m = neighbours_[static_cast<std::size_t>(6 * n + s)];
            if (m == planeFace) d += 2;
            else if (m >= 0 && m != n) d += 1;
        }
        return d;
    }

    /// dst += A x.
    template <typename Dest, typename Rhs>
    void addProduct(Dest& dst, const Rhs& x) const
    {
#pragma omp parallel for schedule(static) if (nodes_ >= parallelNodes)
        for (Eigen::Index n = 0; n < nodes_; ++n) {
            const double d = diagonal(n);
            if (d == 0) {
                dst(n) += x(n);
                continue;
            }
            double sum = d * x(n);
            for (int s = 0; s < 6; ++s) {
                const std::int32_t m = neighbours_[static_cast<std::size_t>(6 * n + s)];
                if (m >= 0 && m != n) sum -= x(m);
            }
            dst(n) += sum;
        }
    }

private:
    const std::vector<std::int32_t>& neighbours_;
    Eigen::Index nodes_;
};

/// Jacobi: psi's residual divided by A's diagonal (1 on the identity rows). Eigen's preconditioner
/// interface (analyzePattern, factorize, compute, solve, info).
class InverseDiagonal {
public:
    InverseDiagonal() = default;
    template <typename M>
    explicit InverseDiagonal(const M& m) { compute(m); }
    template <typename M>
    InverseDiagonal& analyzePattern(const M&) { return *this; }
    InverseDiagonal& factorize(const ConductionOperator& a)
    {
        inverse_.resize(a.rows());
#pragma omp parallel for schedule(static) if (a.rows() >= parallelNodes)
        for (Eigen::Index n = 0; n < a.rows(); ++n) {
            const double d = a.diagonal(n);
            inverse_(n) = d > 0 ? 1 / d : 1;
        }
        return *this;
    }
    InverseDiagonal& compute(const ConductionOperator& a) { return factorize(a); }
    template <typename Rhs>
    auto solve(const Eigen::MatrixBase<Rhs>& b) const { return inverse_.cwiseProduct(b.derived()); }
    Eigen::ComputationInfo info() const { return Eigen::Success; }

private:
    Eigen::VectorXd inverse_;
};

} // namespace
} // namespace packfoam::lbm

namespace Eigen::internal {
template <typename Rhs>
struct generic_product_impl<packfoam::lbm::ConductionOperator, Rhs, SparseShape, DenseShape, GemvProduct>
    : generic_product_impl_base<packfoam::lbm::ConductionOperator, Rhs,
                                generic_product_impl<packfoam::lbm::ConductionOperator, Rhs>> {
    using Scalar = typename Product<packfoam::lbm::ConductionOperator, Rhs>::Scalar;
    template <typename Dest>
    static void scaleAndAddTo(Dest& dst, const packfoam::lbm::ConductionOperator& lhs, const Rhs& rhs, const Scalar& alpha)
    {
        // Eigen's ConjugateGradient only forms tmp = A p (alpha = 1).
        eigen_assert(alpha == Scalar(1) && "scaling is not implemented");
        EIGEN_ONLY_USED_FOR_DEBUG(alpha);
        lhs.addProduct(dst, rhs);
    }
};
} // namespace Eigen::internal

namespace packfoam::lbm {

namespace {

/// The fluid cells' face neighbours (node indices, closedFace or planeFace) in cell order.
std::vector<std::int32_t> faceNeighbours(const LatticeGeometry& g, int flowAxis)
{
    const std::size_t cells = g.cellCount();
    std::vector<std::int32_t> nodeOfCell(cells, closedFace); // solid cells stay closedFace
    std::vector<std::int32_t> cellOfNode;
    cellOfNode.reserve(g.fluidCount());
    for (std::size_t c = 0; c < cells; ++c)
        if (!g.solid[c]) {
            nodeOfCell[c] = static_cast<std::int32_t>(cellOfNode.size());
            cellOfNode.push_back(static_cast<std::int32_t>(c));
        }
    const auto nodes = static_cast<std::ptrdiff_t>(cellOfNode.size());
    std::vector<std::int32_t> neighbours(6 * cellOfNode.size());
#pragma omp parallel for schedule(static) if (nodes >= parallelNodes)
    for (std::ptrdiff_t n = 0; n < nodes; ++n) {
        const auto x = g.coordinates(static_cast<std::size_t>(cellOfNode[static_cast<std::size_t>(n)]));
        for (int a = 0; a < 3; ++a)
            for (int side = 0; side < 2; ++side) {
                std::int32_t& m = neighbours[static_cast<std::size_t>(6 * n + 2 * a + side)];
                std::array<int, 3> y = x;
                y[a] += side == 0 ? -1 : 1;
                if (y[a] < 0 || y[a] >= g.cells[a]) {
                    if (!g.periodic[a]) {
                        m = a == flowAxis ? planeFace : closedFace;
                        continue;
                    }
                    y[a] = (y[a] + g.cells[a]) % g.cells[a];
                }
                m = nodeOfCell[g.index(y[0], y[1], y[2])]; // closedFace (-1) for a solid cell
            }
    }
    return neighbours;
}

} // namespace

ConductionResult solveConduction(const LatticeGeometry& geometry, const ConductionSettings& settings)
{
    const auto start = std::chrono::steady_clock::now();
    const int flow = settings.flowAxis;
    if (flow < 0 || flow > 2) throw InputError("solveConduction: flow axis " + std::to_string(flow) + " is not 0, 1 or 2.");
    const std::size_t fluid = geometry.fluidCount();
    if (fluid == 0) throw InputError("solveConduction: the lattice has no fluid cell, so no current can flow.");
    if (fluid > static_cast<std::size_t>(INT32_MAX))
        throw InputError("solveConduction: " + std::to_string(fluid) + " fluid cells exceed the 32-bit node index; crop the sample.");
    const bool periodicFlow = geometry.periodic[static_cast<std::size_t>(flow)];
    const std::vector<std::int32_t> neighbours = faceNeighbours(geometry, flow);
    const auto nodes = static_cast<Eigen::Index>(fluid);
    const auto open = [](std::int32_t m) { return m >= 0 || m == planeFace; };

    // b: moving phi = -x out of each open flow face's current (+1 through the face towards -flow,
    // -1 through the face towards +flow), planes included (conductance 2 over half a cell).
    Eigen::VectorXd b(nodes);
#pragma omp parallel for schedule(static) if (nodes >= parallelNodes)
    for (Eigen::Index n = 0; n < nodes; ++n) {
        const std::int32_t down = neighbours[static_cast<std::size_t>(6 * n + 2 * flow)];
        const std::int32_t up = neighbours[static_cast<std::size_t>(6 * n + 2 * flow + 1)];
        b(n) = (open(down) ? 1.0 : 0.0) - (open(up) ? 1.0 : 0.0);
    }

    const ConductionOperator a(neighbours);
    Eigen::ConjugateGradient<ConductionOperator, Eigen::Lower | Eigen::Upper, InverseDiagonal> cg;
    const long longest = *std::max_element(geometry.cells.begin(), geometry.cells.end());
    cg.setMaxIterations(settings.maxIterations.value_or(20 * longest + 1000));
    cg.setTolerance(settings.tolerance);
    cg.compute(a);
    const Eigen::VectorXd psi = cg.solve(b);
    b.resize(0);

    // The current along the flow through every cross-section: periodic, the L faces above each
    // layer; walled, those and the inlet plane's (L + 1 sections). All carry the same current.
    double current = 0;
#pragma omp parallel for schedule(static) if (nodes >= parallelNodes) reduction(+ : current)
    for (Eigen::Index n = 0; n < nodes; ++n) {
        const std::int32_t down = neighbours[static_cast<std::size_t>(6 * n + 2 * flow)];
        const std::int32_t up = neighbours[static_cast<std::size_t>(6 * n + 2 * flow + 1)];
        if (up >= 0) current += 1 + psi(n) - psi(up);
        else if (up == planeFace) current += 1 + 2 * psi(n);
        if (down == planeFace) current += 1 - 2 * psi(n);
    }
    const double length = geometry.cells[static_cast<std::size_t>(flow)];
    const double cross = static_cast<double>(geometry.cellCount()) / length;
    const double sections = periodicFlow ? length : length + 1;

    ConductionResult r;
    r.effectiveConductivity = current / (sections * cross);
    r.porosity = geometry.porosity();
    r.iterations = static_cast<long>(cg.iterations());
    r.relativeResidual = cg.error();
    r.converged = cg.info() == Eigen::Success;
    if (!std::isfinite(r.effectiveConductivity))
        throw NumericalError("solveConduction: the effective conductivity is not finite after " +
                             std::to_string(r.iterations) + " conjugate-gradient iterations.");
    // Below this the pore space is joined along the flow only through cell edges or corners
    // (which carry no current between face neighbours): what is left is the solve's residual.
    constexpr double conducting = 1e-8;
    if (r.effectiveConductivity > conducting) {
        r.formationFactor = 1 / r.effectiveConductivity;
        r.electricalTortuosity = std::sqrt(r.formationFactor * r.porosity);
        if (r.porosity < 1) r.archieExponent = -std::log(r.formationFactor) / std::log(r.porosity);
    } else {
        r.formationFactor = std::numeric_limits<double>::infinity();
        r.electricalTortuosity = r.formationFactor;
    }
    r.wallTime = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
}

} // namespace packfoam::lbm
