// The packSpheres application as library calls: generate a verified packing from the
// settings of a packDict, and the whole run (read, generate, report, write).
#pragma once

#include "packfoam/core/AppArgs.hpp"
#include "packfoam/core/Dictionary.hpp"
#include "packfoam/core/Json.hpp"
#include "packfoam/core/Packing.hpp"
#include "packfoam/generator/PackSettings.hpp"

namespace packfoam {

struct GeneratedPacking {
    Packing packing;  ///< passed the exact overlap and containment checks
    Json generation;  ///< method, timings, compaction or densification figures
};

/// Generates the packing that `settings` describe: compactFilter (Algorithms 1-3) or densify,
/// then the position filter, then verifyPacking. An infeasible target is an InputError at
/// `dict`'s volumeFraction entry that states the largest feasible value.
GeneratedPacking generatePacking(const PackSettings& settings, const Dictionary& dict);

/// Reads <case>/system/packDict (or -dict), generates and verifies the packing, and writes
/// every output of DESIGN.md. Nothing is written unless generation and checks succeed.
void packSpheres(const CaseOptions& options);

} // namespace packfoam
