// Benchmarks of compactPacking (Algorithms 1-2 of Materials 2022, 15, 4733) for about 1e4,
// 1e5 and 1e6 kept spheres with uniform radii in [0.05, 0.15] mm; see bench/README.md.
#include "packfoam/generator/CompactFilter.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

using namespace packfoam;

void compactUniform(benchmark::State& state)
{
    // Edge of a cube holding about n kept spheres at the compacted fraction (~0.35).
    const double n = static_cast<double>(state.range(0));
    const double meanVolume = sphereVolume(1e-4) * 1.25; // E[r^3] of U(0.05, 0.15) mm
    const double edge = std::cbrt(n * meanVolume / 0.35);
    const Box box{{edge, edge, edge}, {false, false, false}};
    CompactFilterCoeffs c;
    c.noise = 0.05e-3;
    c.rho = 1e-7;
    const RadiusSampler sample = [](Rng& g) { return uniform(g, 0.05e-3, 0.15e-3); };
    std::size_t kept = 0, generated = 0;
    double fraction = 0;
    for (auto _ : state) {
        Rng rng(1);
        const CompactResult r = compactPacking(box, sample, 1e-4, c, rng);
        kept = r.spheres.size();
        generated = r.generated;
        fraction = r.volumeFraction;
        benchmark::DoNotOptimize(r.spheres.data());
    }
    state.counters["kept"] = static_cast<double>(kept);
    state.counters["generated"] = static_cast<double>(generated);
    state.counters["fraction"] = fraction;
    state.counters["keptPerSecond"] =
        benchmark::Counter(static_cast<double>(kept) * state.iterations(), benchmark::Counter::kIsRate);
}

BENCHMARK(compactUniform)->Arg(10000)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)
    ->Iterations(1);

} // namespace

BENCHMARK_MAIN();
