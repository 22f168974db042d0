// packSpheres: generates a random sphere packing from <case>/system/packDict; the report carries
// the packing's pore network (pores::poreNetworkSummary: r_min, r_max, tortuosity, kappaHat).
#include "packfoam/core/AppArgs.hpp"
#include "packfoam/generator/PackSpheres.hpp"
#include "packfoam/pores/NetworkFlow.hpp"

int main(int argc, char** argv)
{
    CLI::App app{"packSpheres: random packings of spheres with a given size density, position density "
                 "and volume fraction.\nReads <case>/system/packDict; writes constant/packing.{csv,vtp}, "
                 "constant/triSurface/packing.stl and postProcessing/packSpheres/report.{json,md} (with the "
                 "pore network: poreNetwork auto | yes | no).",
                 "packSpheres"};
    packfoam::CaseOptions options;
    packfoam::addCaseOptions(app, options);
    return packfoam::runApp(app, argc, argv,
                            [&] { packfoam::packSpheres(options, packfoam::pores::poreNetworkSummary); });
}
