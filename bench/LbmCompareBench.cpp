// Times a candidate AA kernel against lbm/src/AaKernel.cpp in one process. The candidate is a
// second copy of a kernel source compiled next to the project's (CMake cache variable
// PACKFOAM_CANDIDATE_KERNEL, default: the project's own kernel, which measures the host's noise).
// This host's memory bandwidth drifts by up to 2x within minutes, so timings of separate runs
// cannot be compared; the two kernels here take turns every `steps` steps and each round's
// ratio is of two timings a few milliseconds apart. Prints, per precision and wall type, both
// kernels' best MLUPS, the median and range of the per-round ratios (candidate / project), and
// the largest difference between their states after the same steps (0 if the candidate
// changes only speed) and both kernels' bytes per node; before the table, the CLI lattice's cut
// links by how they are closed. Usage: LbmCompareBench [rounds] [steps] [cells]; threads from
// OMP_NUM_THREADS. A candidate with its own, changed copy of lbm/src/aa/ beside it must rename
// that copy's namespace (packfoam::lbm::aa): two different classes of one name in one program
// are undefined behaviour (the linker keeps one of them for both kernels).
#include "LbmPack.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace packfoam::lbm {
/// The candidate kernel's factory (the project's makeAaKernel, renamed when it was compiled).
template <class R>
std::unique_ptr<Kernel> makeCandidateKernel(const SparseLattice& lattice, CollisionModel collision,
                                            const CollisionSettings& settings, bool fuse);
} // namespace packfoam::lbm

using namespace packfoam;
using namespace packfoam::lbm;
using Clock = std::chrono::steady_clock;

namespace {

double mlups(Kernel& k, int steps)
{
    const auto t0 = Clock::now();
    k.advance(steps);
    const double s = std::chrono::duration<double>(Clock::now() - t0).count();
    return static_cast<double>(k.nodeCount()) * steps / s * 1e-6;
}

double maxDifference(const Kernel& a, const Kernel& b)
{
    const std::vector<double> sa = a.state(), sb = b.state();
    double d = 0;
    for (std::size_t i = 0; i < sa.size(); ++i) d = std::max(d, std::abs(sa[i] - sb[i]));
    return d;
}

} // namespace

int main(int argc, char** argv)
{
    const int rounds = argc > 1 ? std::atoi(argv[1]) : 10;
    const int steps = argc > 2 ? std::atoi(argv[2]) : 4;
    const int cells = argc > 3 ? std::atoi(argv[3]) : 128;
    if (rounds < 1 || steps < 2 || cells < 8) {
        std::fprintf(stderr, "usage: LbmCompareBench [rounds >= 1] [steps >= 2] [cells >= 8]\n");
        return 1;
    }
    const bench::LbmPack b(cells);
    std::printf("pack: %d^3 cells, %zu fluid nodes; %d rounds of %d steps\n", cells, b.lattice.nodeCount(), rounds,
                steps);
    // The CLI lattice's cut links by how the kernel closes them (LinkTables).
    std::size_t plain = 0, relaxed = 0, extrapolated = 0, halfway = 0;
    for (const auto& l : b.cutLattice.specialLinks()) {
        if (l.link.kind == BoundaryLink::Kind::Central) ++(l.link.delta < cliRelaxedBelow ? relaxed : plain);
        else if (l.link.kind == BoundaryLink::Kind::Extrapolated) ++extrapolated;
        else if (l.link.kind == BoundaryLink::Kind::Bouzidi && !l.link.upstreamFluid) ++halfway;
    }
    const double nodes = static_cast<double>(b.cutLattice.nodeCount());
    std::printf("CLI walls: %zu plain CLI links (%.3f a node), %zu under-relaxed (%.3f), %zu extrapolated (%.3f), "
                "%zu halfway where x - c_q is solid (%.3f)\n\n",
                plain, static_cast<double>(plain) / nodes, relaxed, static_cast<double>(relaxed) / nodes, extrapolated,
                static_cast<double>(extrapolated) / nodes, halfway, static_cast<double>(halfway) / nodes);
    std::printf("| precision | walls | project MLUPS best | candidate MLUPS best | ratio median | ratio range | "
                "max state difference | bytes/node project, candidate |\n|---|---|---|---|---|---|---|---|\n");
    for (int cli = 0; cli < 2; ++cli)
        for (int single = 0; single < 2; ++single) {
            const SparseLattice& l = b.walls(cli);
            auto project = single ? makeAaKernel<float>(l, b.collision, b.settings) : makeAaKernel<double>(l, b.collision, b.settings);
            auto candidate =
                single ? makeCandidateKernel<float>(l, b.collision, b.settings, true) : makeCandidateKernel<double>(l, b.collision, b.settings, true);
            project->advance(2); // first touch, thread start-up
            candidate->advance(2);
            double bestProject = 0, bestCandidate = 0;
            std::vector<double> ratio;
            for (int r = 0; r < rounds; ++r) {
                // Each goes first in every other round: the second of two runs was measured 1-5 % faster.
                double a = 0, c = 0;
                if (r % 2 == 0) {
                    a = mlups(*project, steps);
                    c = mlups(*candidate, steps);
                } else {
                    c = mlups(*candidate, steps);
                    a = mlups(*project, steps);
                }
                bestProject = std::max(bestProject, a);
                bestCandidate = std::max(bestCandidate, c);
                ratio.push_back(c / a);
            }
            std::sort(ratio.begin(), ratio.end());
            std::printf("| %s | %s | %.1f | %.1f | %.3f | %.3f-%.3f | %.2e | %.1f, %.1f |\n", single ? "float" : "double",
                        cli ? "CLI" : "halfway", bestProject, bestCandidate, ratio[ratio.size() / 2], ratio.front(),
                        ratio.back(), maxDifference(*project, *candidate), project->bytesPerNode(), candidate->bytesPerNode());
        }
    return 0;
}
