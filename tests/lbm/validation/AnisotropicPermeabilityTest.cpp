// Validation of flowDirection all (the permeability tensor, lbm/src/Permeability.cpp and
// core/src/PermeabilityTensor.cpp) on periodic lattices whose answer is known: the simple cubic array is
// isotropic (a multiple of the identity, by its cubic symmetry); two straight rectangular ducts,
// one along x and one along y, give the duct flow rates of the exact series solution (White 2006,
// Eq. 3-48) on their own diagonal entries; parallel slits inclined in the x-y plane carry no
// flux across them (mass conservation: n^T K = 0), so K = K^T puts a principal axis along the
// slits and one, of value zero, along their normal (Bear 1972, Sec. 5.10).
#include "packfoam/core/Voxeliser.hpp"
#include "packfoam/lbm/Permeability.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

using namespace packfoam;
using namespace packfoam::lbm;

namespace {

/// Body force, periodic everywhere, staircase walls unless the packing gives cuts.
LbmSettings periodicSettings(double tolerance)
{
    LbmSettings s;
    s.allAxes = true;
    s.wallSides = false;
    s.solver.drive = Drive::BodyForce;
    s.buffer = 0;
    s.interpolation = std::nullopt;
    s.solver.tolerance = tolerance;
    s.solver.checkInterval = 100;
    s.solver.maxSteps = 400000;
    s.solver.progress = false;
    s.writeFields = false;
    s.latticeForce = 1e-6;
    return s;
}

VoxelGrid solidBox(std::array<int, 3> cells)
{
    VoxelGrid g;
    g.cells = cells;
    g.spacing = 1; // lattice units: k in cells^2
    g.solid.assign(g.cellCount(), 1);
    return g;
}

void printTensor(const char* name, const PermeabilityTensor& t)
{
    std::cout << name << ": tensor [cells^2] (column j driven along j)\n";
    for (const auto& row : t.k) std::cout << "  " << row[0] << " " << row[1] << " " << row[2] << "\n";
    std::cout << "  principal " << t.principal[0] << " " << t.principal[1] << " " << t.principal[2] << ", asymmetry "
              << t.asymmetry << "\n";
}

double dotAxis(const std::array<double, 3>& a, const std::array<double, 3>& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/// Node sum of the exact velocity of a rectangular duct, w across (along the first cross axis)
/// and h (the second), walls on the cell faces (halfway bounce-back), per unit F / nu: the
/// series of White (2006), Eq. 3-47, at the node centres.
double ductNodeSum(int w, int h)
{
    // u(y, z) nu / F with y in (-a, a) across the narrow side 2a, z in (-b, b).
    const double a = 0.5 * std::min(w, h), b = 0.5 * std::max(w, h);
    double sum = 0;
    for (int p = 0; p < w; ++p)
        for (int q = 0; q < h; ++q) {
            const double s0 = p + 0.5 - 0.5 * w, s1 = q + 0.5 - 0.5 * h;
            const double y = w <= h ? s0 : s1, z = w <= h ? s1 : s0;
            double u = 0;
            for (int i = 1; i < 200; i += 2) {
                const double c = i * std::numbers::pi / (2 * a);
                const double sign = ((i - 1) / 2) % 2 == 0 ? 1 : -1;
                // cosh(c z) / cosh(c b), written so that neither overflows (|z| < b)
                const double ratio = std::exp(c * (std::abs(z) - b)) * (1 + std::exp(-2 * c * std::abs(z))) /
                                     (1 + std::exp(-2 * c * b));
                u += sign * (1 - ratio) * std::cos(c * y) / (i * i * i);
            }
            sum += 16 * a * a / (std::numbers::pi * std::numbers::pi * std::numbers::pi) * u;
        }
    return sum;
}

} // namespace

TEST(AnisotropicPermeability, SimpleCubicArrayIsIsotropic)
{
    Packing p;
    p.box.length = {1, 1, 1};
    p.box.periodic = {true, true, true};
    p.spheres.push_back({{0.5, 0.5, 0.5}, 0.3}); // centred on a cell corner: the cube's symmetry on the lattice
    LbmSettings s = periodicSettings(1e-9);
    s.resolution = 16;
    s.interpolation = WallInterpolation::Central;
    const PermeabilityTensorResult r = computePermeabilityTensor(p, s);
    const PermeabilityTensor& t = r.tensor;
    printTensor("simple cubic array", t);
    ASSERT_TRUE(r.converged());
    const double k = t.meanDiagonal;
    ASSERT_GT(k, 0);
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(t.k[i][i] / k, 1, 1e-6) << i;
        for (int j = 0; j < 3; ++j)
            if (i != j) {
                EXPECT_LT(std::abs(t.k[i][j]) / k, 1e-8) << i << j;
            }
    }
    ASSERT_TRUE(t.anisotropy);
    EXPECT_NEAR(*t.anisotropy, 1, 1e-6);
    EXPECT_LT(t.asymmetry, 1e-8);
}

TEST(AnisotropicPermeability, DuctsAlongXAndYGiveTheirExactFlowRates)
{
    // A 10 x 5 duct along x (y in [3, 13), z in [1, 6)) and an 8 x 6 duct along y (x in [4, 12),
    // z in [9, 15)), three solid layers apart (and one across the periodic face): no flow along z.
    VoxelGrid g = solidBox({16, 16, 16});
    for (int k = 0; k < 16; ++k)
        for (int j = 0; j < 16; ++j)
            for (int i = 0; i < 16; ++i) {
                const bool ductX = j >= 3 && j < 13 && k >= 1 && k < 6;
                const bool ductY = i >= 4 && i < 12 && k >= 9 && k < 15;
                if (ductX || ductY) g.solid[g.index(i, j, k)] = 0;
            }
    const PermeabilityTensorResult r = computePermeabilityTensor(g, periodicSettings(1e-10));
    const PermeabilityTensor& t = r.tensor;
    printTensor("ducts", t);
    ASSERT_TRUE(r.converged());
    // Superficial: the duct's cross-section node sum over the box's cross-section (16 x 16).
    const double kxx = ductNodeSum(10, 5) / 256, kyy = ductNodeSum(8, 6) / 256;
    std::cout << "  exact k_xx " << kxx << ", k_yy " << kyy << "\n";
    EXPECT_NEAR(t.k[0][0] / kxx, 1, 0.01);
    EXPECT_NEAR(t.k[1][1] / kyy, 1, 0.01);
    EXPECT_FALSE(r.axes[2].percolating);
    EXPECT_EQ(t.k[2][2], 0);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (i != j) {
                EXPECT_LT(std::abs(t.k[i][j]) / kxx, 1e-8) << i << j;
            }
    // The principal axes are the coordinate axes: y (the larger duct flow), x, then z without flow.
    ASSERT_GT(kyy, kxx);
    EXPECT_NEAR(t.principal[0], t.k[1][1], 1e-12 * kxx);
    EXPECT_NEAR(t.principal[1], t.k[0][0], 1e-12 * kxx);
    EXPECT_NEAR(t.principalAxes[0][1], 1, 1e-9);
    EXPECT_NEAR(t.principalAxes[1][0], 1, 1e-9);
    EXPECT_NEAR(t.principalAxes[2][2], 1, 1e-9);
    EXPECT_FALSE(t.anisotropy) << "no flow along z: unbounded";
}

namespace {

/// Slits of normal (1, m, 0) on an n x n x 2 lattice: cell (i, j) solid where (i + m j) mod
/// period < width (width > 1 + m: no D3Q19 link jumps a plate).
PermeabilityTensorResult inclinedSlits(int m, int n, int period, int width)
{
    VoxelGrid g = solidBox({n, n, 2});
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) g.solid[g.index(i, j, k)] = (i + m * j) % period < width;
    return computePermeabilityTensor(g, periodicSettings(1e-10));
}

} // namespace

TEST(AnisotropicPermeability, SlitsAtFortyFiveDegreesHavePrincipalAxesAlongAndAcrossThem)
{
    const PermeabilityTensorResult r = inclinedSlits(1, 16, 8, 2);
    const PermeabilityTensor& t = r.tensor;
    printTensor("slits at 45 degrees", t);
    ASSERT_TRUE(r.converged());
    const double kxx = t.k[0][0];
    ASSERT_GT(kxx, 0);
    // No flux across the slits: k_xy = -k_xx; x and y mirror each other: k_yy = k_xx.
    EXPECT_NEAR(t.k[1][0] / kxx, -1, 1e-6);
    EXPECT_NEAR(t.k[0][1] / kxx, -1, 1e-6);
    EXPECT_NEAR(t.k[1][1] / kxx, 1, 1e-6);
    EXPECT_LT(t.asymmetry, 1e-6);
    const std::array<double, 3> along{std::sqrt(0.5), -std::sqrt(0.5), 0}, across{std::sqrt(0.5), std::sqrt(0.5), 0};
    // Along the slits 2 k_xx, across them 0; z, in the slits' plane too, in between or above.
    bool found = false;
    for (int n = 0; n < 3; ++n)
        if (std::abs(dotAxis(t.principalAxes[n], along)) > 1 - 1e-9) {
            found = true;
            EXPECT_NEAR(t.principal[n] / (2 * kxx), 1, 1e-6);
        }
    EXPECT_TRUE(found) << "no principal axis along the slits";
    EXPECT_NEAR(std::abs(dotAxis(t.principalAxes[2], across)), 1, 1e-9);
    EXPECT_LT(std::abs(t.principal[2]) / kxx, 1e-6);
    EXPECT_FALSE(t.anisotropy) << "no flow across the slits: unbounded";
}

TEST(AnisotropicPermeability, InclinedSlitsWithoutMirrorSymmetryGiveASymmetricTensor)
{
    // Normal (1, 2, 0)/sqrt(5), along (2, -1, 0)/sqrt(5): nothing in the lattice makes K
    // symmetric but the Stokes flow itself.
    const PermeabilityTensorResult r = inclinedSlits(2, 32, 16, 4);
    const PermeabilityTensor& t = r.tensor;
    printTensor("slits of normal (1 2 0)", t);
    ASSERT_TRUE(r.converged());
    const double scale = std::max(t.k[0][0], t.k[1][1]);
    ASSERT_GT(scale, 0);
    // No flux across: n^T K = 0, exactly (mass conservation), for each driven column.
    for (int j = 0; j < 3; ++j) EXPECT_LT(std::abs(t.k[0][j] + 2 * t.k[1][j]) / scale, 1e-6) << j;
    // Measured 4.5e-12 at tolerance 1e-10: the lattice's steady Stokes flow is reciprocal too.
    EXPECT_LT(t.asymmetry, 1e-8);
    const double norm5 = std::sqrt(5.0);
    const std::array<double, 3> along{2 / norm5, -1 / norm5, 0}, across{1 / norm5, 2 / norm5, 0};
    EXPECT_NEAR(std::abs(dotAxis(t.principalAxes[2], across)), 1, 1e-9);
    EXPECT_LT(std::abs(t.principal[2]) / scale, 1e-6);
    bool found = false;
    for (int n = 0; n < 2; ++n) found = found || std::abs(dotAxis(t.principalAxes[n], along)) > 1 - 1e-9;
    EXPECT_TRUE(found) << "no principal axis along the slits";
}
