// Speed of the D3Q19 AA-pattern kernel (lbm/src/AaKernel.cpp) on a 128^3 random pack, float and
// double, 1 and 2 threads, halfway walls and CLI interpolated walls (Ginzburg & d'Humieres 2003),
// next to a STREAM triad (McCalpin 1995) measured in the same run.
// Prints a markdown table for docs/benchmarks.md ("## LBM"). Usage: LbmBench [cells] [steps]
#include "LbmPack.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace packfoam;
using namespace packfoam::lbm;
using Clock = std::chrono::steady_clock;

namespace {

/// STREAM triad a = b + s c, best of 5, bytes = 3 * 8 per element [GB/s].
double streamTriad(int threads)
{
    const std::size_t n = std::size_t{1} << 24;
    std::vector<double> a(n), b(n), c(n);
#pragma omp parallel for num_threads(threads)
    for (std::size_t i = 0; i < n; ++i) {
        a[i] = 0;
        b[i] = 1;
        c[i] = 2;
    }
    double best = 1e300;
    for (int rep = 0; rep < 5; ++rep) {
        const auto t0 = Clock::now();
#pragma omp parallel for num_threads(threads)
        for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
        best = std::min(best, std::chrono::duration<double>(Clock::now() - t0).count());
    }
    if (a[n / 2] != 7.0) std::printf("triad check failed\n");
    return 3.0 * 8.0 * static_cast<double>(n) / best * 1e-9;
}

/// Fluid-node MLUPS, best and median of `reps` timings of `steps` steps.
std::pair<double, double> kernelMlups(const std::unique_ptr<Kernel>& k, int steps, int reps)
{
    k->advance(2);
    std::vector<double> m;
    for (int rep = 0; rep < reps; ++rep) {
        const auto t0 = Clock::now();
        k->advance(steps);
        const double s = std::chrono::duration<double>(Clock::now() - t0).count();
        m.push_back(static_cast<double>(k->nodeCount()) * steps / s * 1e-6);
    }
    std::sort(m.begin(), m.end());
    return {m.back(), m[m.size() / 2]};
}

} // namespace

int main(int argc, char** argv)
{
    const int cells = argc > 1 ? std::atoi(argv[1]) : 128;
    const int steps = argc > 2 ? std::atoi(argv[2]) : 20;
    const bench::LbmPack b(cells);
    std::printf("pack: %zu spheres, %d^3 cells, porosity %.3f, %zu fluid nodes\n\n", b.pack.spheres.size(), cells,
                b.geometry.porosity(), b.lattice.nodeCount());
    std::printf("%zu wall cuts (%.2f per fluid node)\n\n", b.cutGeometry.wallCuts.size(),
                static_cast<double>(b.cutGeometry.wallCuts.size()) / static_cast<double>(b.lattice.nodeCount()));
    std::printf("| threads | STREAM triad GB/s | precision | walls | MLUPS best | MLUPS median | bytes/node | "
                "effective GB/s (19*2*value) | fraction of triad |\n|---|---|---|---|---|---|---|---|---|\n");
    for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        const double triad = streamTriad(threads);
        for (int cli = 0; cli < 2; ++cli)
            for (int single = 0; single < 2; ++single) {
                const SparseLattice& l = b.walls(cli);
                auto k = single ? makeAaKernel<float>(l, b.parameters) : makeAaKernel<double>(l, b.parameters);
                const auto [best, median] = kernelMlups(k, steps, 5);
                const double bytes = single ? 4 : 8;
                const double effective = best * 1e6 * 19 * 2 * bytes * 1e-9;
                std::printf("| %d | %.1f | %s | %s | %.1f | %.1f | %.0f | %.1f | %.2f |\n", threads, triad,
                            single ? "float" : "double", cli ? "CLI" : "halfway", best, median, k->bytesPerNode(),
                            effective, effective / triad);
            }
    }
    return 0;
}
