// The packing report: proves that a packing follows its size law, its position density
// and its volume fraction (report.json + report.md in postProcessing/packSpheres).
#pragma once

#include "packfoam/core/Json.hpp"
#include "packfoam/core/Packing.hpp"
#include "packfoam/generator/PackSettings.hpp"

#include <string>

namespace packfoam {

/// Statistics of `packing` against the laws of `settings`: realised volume fraction, slab
/// profiles along each axis (exact spherical-cap volumes), sizes by number and by volume
/// (χ² in 10 bins and Kolmogorov–Smirnov), positions against each axis' target marginal
/// (moments, Kolmogorov–Smirnov, Shapiro–Wilk for a normal target), contacts and the mean
/// coordination number. `generation` (method, timings, compaction figures) is copied in.
Json packingReport(const Packing& packing, const PackSettings& settings, const Json& generation);

/// report.md: the same figures as tables for a reader.
std::string reportMarkdown(const Json& report);

} // namespace packfoam
