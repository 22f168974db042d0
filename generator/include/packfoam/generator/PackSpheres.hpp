// The packSpheres application as a library call: read packDict, generate, check, write.
#pragma once

#include "packfoam/core/AppArgs.hpp"

namespace packfoam {

/// Reads <case>/system/packDict (or -dict), generates and verifies the packing, and writes
/// every output of DESIGN.md. Nothing is written unless generation and checks succeed.
void packSpheres(const CaseOptions& options);

} // namespace packfoam
