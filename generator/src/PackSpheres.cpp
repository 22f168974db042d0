// packSpheres: the pipeline from packDict to the written outputs.
#include "packfoam/generator/PackSpheres.hpp"

#include "packfoam/core/Error.hpp"

namespace packfoam {

void packSpheres(const CaseOptions&)
{
    throw Error("packSpheres: generation is not built yet");
}

} // namespace packfoam
