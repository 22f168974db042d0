// lbmPermeability on 2 MPI ranks of 1 thread against 1 rank of 2 threads, on the pore space of
// LbmBench (LbmPack.hpp: the 128^3 periodic random pack), halfway and CLI walls, next to a STREAM
// triad (McCalpin 1995) measured before each round. The two take turns for `rounds` rounds, so
// that the host's drifting bandwidth (bench/README.md) touches both alike; each run's MLUPS is
// permeability.json's (the stepping alone), its CPU seconds those of the whole program, and the
// 2-rank run's share of the stepping time spent in the halo exchange (its busier rank).
// Prints a markdown table for docs/benchmarks.md. Usage: LbmParallelBench [cells] [steps] [rounds]
#include "LbmPack.hpp"

#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Json.hpp"
#include "packfoam/core/Packing.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

using namespace packfoam;
namespace fs = std::filesystem;

namespace {

/// STREAM triad a = b + s c on 2 threads, best of 5 [GB/s].
double streamTriad()
{
    const std::size_t n = std::size_t{1} << 24;
    std::vector<double> a(n), b(n, 1.0), c(n, 2.0);
    double best = 1e300;
    for (int rep = 0; rep < 5; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for num_threads(2)
        for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0 * c[i];
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return 3.0 * 8.0 * static_cast<double>(n) / best * 1e-9;
}

/// CPU seconds (user + system) of the finished children so far.
double childCpuSeconds()
{
    rusage u{};
    getrusage(RUSAGE_CHILDREN, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct Run {
    double mlups = 0;
    double cpu = 0;
    double exchangeShare = 0; ///< largest over the ranks: exchangeSeconds / stepSeconds
};

Run runCase(const fs::path& dir, const std::string& command)
{
    const double before = childCpuSeconds();
    if (std::system((command + " > " + (dir / "log").string() + " 2>&1").c_str()) != 0) {
        std::fprintf(stderr, "failed: %s (see %s)\n", command.c_str(), (dir / "log").c_str());
        std::exit(1);
    }
    const Json j = readJson(dir / "postProcessing/lbmPermeability/permeability.json");
    double share = 0;
    for (const Json& r : j["memoryPerRank"])
        share = std::max(share, r["exchangeSeconds"].get<double>() / r["stepSeconds"].get<double>());
    return {j["mlups"].get<double>(), childCpuSeconds() - before, share};
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

} // namespace

int main(int argc, char** argv)
{
    const int cells = argc > 1 ? std::atoi(argv[1]) : 128;
    const int steps = argc > 2 ? std::atoi(argv[2]) : 200;
    const int rounds = argc > 3 ? std::atoi(argv[3]) : 3;
    const fs::path app = fs::path(argv[0]).parent_path() / "lbmPermeability";
    const fs::path dir = fs::temp_directory_path() / ("packfoam-LbmParallelBench-" + std::to_string(::getpid()));
    // The benchmark pack in a 1 mm cube, periodic on every axis, driven by a body force.
    Packing pack = bench::randomPack(6.0 / cells, 0.30, 1);
    for (Sphere& s : pack.spheres) {
        s.centre = s.centre * 1e-3;
        s.radius *= 1e-3;
    }
    pack.box.length = {1e-3, 1e-3, 1e-3};
    writePackingCsv(dir / "constant/packing.csv", pack);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
    ::setenv("OMP_PROC_BIND", "close", 1);
    ::setenv("OMP_PLACES", "cores", 1);
    std::printf("%d^3 pack, %zu spheres, %d steps a run, %d rounds; median MLUPS (range), CPU s per run, "
                "STREAM triad (2 threads) before each round\n\n",
                cells, pack.spheres.size(), steps, rounds);
    std::printf("| walls | 1 rank x 2 threads | 2 ranks x 1 thread | ratio 2x1 / 1x2 | CPU s 1x2 / 2x1 | exchange share 2x1 | triad GB/s |\n");
    std::printf("|---|---|---|---|---|---|---|\n");
    for (const char* walls : {"halfway", "cli"}) {
        writeTextFile(dir / "system/lbmDict",
                      "packing \"constant/packing.csv\"; resolution " + std::to_string(cells) +
                          "; drive bodyForce; sides periodic; flowDirection z; boundary " + walls +
                          "; precision double; tolerance 1e-30; maxSteps " + std::to_string(steps) +
                          "; checkInterval " + std::to_string(steps) + "; conduction false; writeFields false;\n");
        std::vector<double> one, two, ratio, triad, cpuOne, cpuTwo, share;
        for (int r = 0; r < rounds; ++r) {
            triad.push_back(streamTriad());
            const Run a = runCase(dir, "OMP_NUM_THREADS=2 " + app.string() + " -case " + dir.string());
            const Run b = runCase(dir, "OMP_NUM_THREADS=1 mpirun --bind-to core -np 2 " + app.string() + " -parallel -case " + dir.string());
            one.push_back(a.mlups);
            two.push_back(b.mlups);
            ratio.push_back(b.mlups / a.mlups);
            cpuOne.push_back(a.cpu);
            cpuTwo.push_back(b.cpu);
            share.push_back(100 * b.exchangeShare); // percent
        }
        const auto range = [](const std::vector<double>& v) {
            return std::to_string(*std::min_element(v.begin(), v.end())).substr(0, 5) + "-" +
                   std::to_string(*std::max_element(v.begin(), v.end())).substr(0, 5);
        };
        std::printf("| %s | %.1f (%s) | %.1f (%s) | %.3f (%s) | %.1f / %.1f | %.2f %% (%s) | %.0f (%s) |\n", walls,
                    median(one), range(one).c_str(), median(two), range(two).c_str(), median(ratio),
                    range(ratio).c_str(), median(cpuOne), median(cpuTwo), median(share), range(share).c_str(),
                    median(triad), range(triad).c_str());
    }
    fs::remove_all(dir);
    return 0;
}
