// poreNetwork: pore bodies, throats, r_min, r_max, tortuosity, kappaHat and a pore-network
// permeability of a sphere packing (CGAL regular triangulation, Eigen pressure solve).
#include "packfoam/core/AppArgs.hpp"
#include "packfoam/pores/PoreNetworkCase.hpp"

int main(int argc, char** argv)
{
    CLI::App app{"poreNetwork: the pore network of a sphere packing (regular triangulation): pore and throat\n"
                 "sizes, critical throat radius, tortuosity, the paper's kappaHat and a network permeability.\n"
                 "Reads <case>/constant/packing.csv and the optional system/poreNetworkDict; writes\n"
                 "postProcessing/poreNetwork/{network.json,permeability.json}.",
                 "poreNetwork"};
    packfoam::CaseOptions options;
    packfoam::addCaseOptions(app, options);
    return packfoam::runApp(app, argc, argv, [&] { packfoam::pores::runPoreNetwork(options); });
}
