// Cross-check of lbm/src/AaKernel.cpp against lbm/src/ReferenceKernel.cpp: the fast sparse
// AA-pattern kernel must reproduce the dense reference step for step, for every collision
// operator, mixed periodic/walled axes, solids and precision.
#include "packfoam/lbm/Kernel.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace packfoam::lbm;

namespace {

LatticeGeometry randomGeometry()
{
    auto g = LatticeGeometry::empty({9, 7, 8}, {true, false, true});
    std::mt19937 rng(7);
    std::bernoulli_distribution solid(0.25);
    for (auto& s : g.solid) s = solid(rng) ? 1 : 0;
    return g;
}

struct KernelCase {
    const char* name;
    bool trt;
    double tau;
    bool singlePrecision;
};

class KernelTest : public ::testing::TestWithParam<KernelCase> {};

} // namespace

TEST_P(KernelTest, AaMatchesReference)
{
    const KernelCase c = GetParam();
    const auto g = randomGeometry();
    CollisionParameters<double> p;
    p.omegaPlus = 1 / c.tau;
    p.omegaMinus = c.trt ? trtOmegaMinus(c.tau, 3.0 / 16) : p.omegaPlus;
    p.force = {2e-5, 1e-5, 3e-5};
    const SparseLattice lattice(g);
    auto reference = makeReferenceKernel(g, p);
    auto fast = c.singlePrecision ? makeAaKernel<float>(lattice, p) : makeAaKernel<double>(lattice, p);
    ASSERT_EQ(fast->nodeCount(), reference->nodeCount());
    std::vector<double> uRef, rhoRef, uFast, rhoFast;
    for (int round = 0; round < 3; ++round) {
        reference->advance(10);
        fast->advance(10);
        reference->fields(uRef, rhoRef);
        fast->fields(uFast, rhoFast);
        double scale = 0;
        for (double v : uRef) scale = std::max(scale, std::abs(v));
        ASSERT_GT(scale, 1e-6);
        const double tol = c.singlePrecision ? 1e-4 * scale : 1e-12 * scale;
        for (std::size_t i = 0; i < uRef.size(); ++i) ASSERT_NEAR(uFast[i], uRef[i], tol) << "component " << i;
        for (std::size_t i = 0; i < rhoRef.size(); ++i)
            ASSERT_NEAR(rhoFast[i], rhoRef[i], c.singlePrecision ? 1e-6 : 1e-13);
        const FlowMoments a = reference->moments(), b = fast->moments();
        const double total = std::abs(a.momentum[0]) + std::abs(a.momentum[1]) + std::abs(a.momentum[2]);
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(b.momentum[k], a.momentum[k], (c.singlePrecision ? 1e-4 : 1e-11) * total);
        EXPECT_TRUE(b.finite);
    }
}

INSTANTIATE_TEST_SUITE_P(Kernels, KernelTest,
                         ::testing::Values(KernelCase{"TRT_double", true, 0.8, false},
                                           KernelCase{"BGK_double", false, 1.3, false},
                                           KernelCase{"TRT_float", true, 1.0, true},
                                           KernelCase{"BGK_float", false, 0.6, true}),
                         [](const auto& param) { return std::string(param.param.name); });

TEST(AaKernel, ConservesMassWithBounceBack)
{
    const auto g = randomGeometry();
    CollisionParameters<double> p;
    p.force = {0, 0, 1e-5};
    const SparseLattice lattice(g);
    auto kernel = makeAaKernel<double>(lattice, p);
    kernel->advance(50);
    std::vector<double> u, rho;
    kernel->fields(u, rho);
    double mass = 0;
    for (double r : rho) mass += r - 1;
    EXPECT_NEAR(mass, 0, 1e-13 * static_cast<double>(rho.size()));
}

TEST(AaKernel, ReportsMemoryPerNode)
{
    const auto g = randomGeometry();
    const SparseLattice lattice(g);
    CollisionParameters<double> p;
    // At least 19 populations and 18 slots per node.
    EXPECT_GE(makeAaKernel<double>(lattice, p)->bytesPerNode(), 19 * 8 + 18 * 4);
    EXPECT_GE(makeAaKernel<float>(lattice, p)->bytesPerNode(), 19 * 4 + 18 * 4);
}
